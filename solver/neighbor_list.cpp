#include "neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "params.hpp"

namespace spa {

NeighborList::NeighborList(double width, double height) : width_(width), height_(height), skin_(0.0), range_(0.0) {
  require_in("box width W", width, "m", positive());
  require_in("box height H", height, "m", positive());
}

void NeighborList::set_cutoff(double skin, double range) {
  require_in("neighbour skin", skin, "m", positive());
  require_in("interaction range beyond contact", range, "m", non_negative());
  skin_ = skin;
  range_ = range;
}

NeighborList::Grid NeighborList::grid_for(const Particles& p) const {
  if (skin_ <= 0.0) throw std::logic_error("NeighborList: set_cutoff must be called before building");
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  const double cutoff = 2.0 * r_max + range_ + skin_;
  Grid g{};
  g.nx = std::max(1, static_cast<int>(width_ / cutoff));
  g.ny = std::max(1, static_cast<int>(height_ / cutoff));
  g.cell_w = width_ / g.nx;
  g.cell_h = height_ / g.ny;
  return g;
}

int NeighborList::cell_of(const Grid& g, double x, double y) {
  const int cx = std::clamp(static_cast<int>(std::floor(x / g.cell_w)), 0, g.nx - 1);
  const int cy = std::clamp(static_cast<int>(std::floor(y / g.cell_h)), 0, g.ny - 1);
  return cy * g.nx + cx;
}

std::vector<std::int32_t> NeighborList::cells_of(const Grid& g, const Particles& p) {
  std::vector<std::int32_t> cell(p.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i) cell[i] = cell_of(g, p.x[i], p.y[i]);
  return cell;
}

std::vector<std::int32_t> NeighborList::cell_order(const Particles& p) const {
  const Grid g = grid_for(p);
  const std::size_t n = p.size();
  const std::vector<std::int32_t> cell = cells_of(g, p);
  std::vector<std::int32_t> start(static_cast<std::size_t>(g.nx) * g.ny + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[static_cast<std::size_t>(cell[i]) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::int32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[static_cast<std::size_t>(start[static_cast<std::size_t>(cell[i])]++)] = static_cast<std::int32_t>(i);
  return order;
}

void NeighborList::build(const Particles& p) {
  const Grid g = grid_for(p);
  const std::size_t n = p.size();
  const std::size_t n_cells = static_cast<std::size_t>(g.nx) * g.ny;

  // Bin (stable): cell_members[cell_begin[c] .. cell_begin[c+1]) ascending in particle index.
  const std::vector<std::int32_t> cell = cells_of(g, p);
  std::vector<std::int32_t> cell_begin(n_cells + 1, 0), cell_members(n);
  for (std::size_t i = 0; i < n; ++i) ++cell_begin[static_cast<std::size_t>(cell[i]) + 1];
  for (std::size_t c = 1; c <= n_cells; ++c) cell_begin[c] += cell_begin[c - 1];
  {
    std::vector<std::int32_t> fill(cell_begin.begin(), cell_begin.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_members[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[i])]++)] = static_cast<std::int32_t>(i);
  }

  // Candidates of i: every j > i in the nine cells around i, within the cutoff. Scanning
  // all nine cells (not a forward half) keeps the list complete whatever the storage
  // order; in cell order the rows come out ascending in j.
  auto scan = [&](std::size_t i, auto&& visit) {
    const int cx = cell[i] % g.nx, cy = cell[i] / g.nx;
    for (int ny = std::max(cy - 1, 0); ny <= std::min(cy + 1, g.ny - 1); ++ny)
      for (int nx = std::max(cx - 1, 0); nx <= std::min(cx + 1, g.nx - 1); ++nx) {
        const std::size_t nc = static_cast<std::size_t>(ny * g.nx + nx);
        for (std::int32_t k = cell_begin[nc]; k < cell_begin[nc + 1]; ++k) {
          const auto j = static_cast<std::size_t>(cell_members[static_cast<std::size_t>(k)]);
          if (j <= i) continue;
          const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
          const double cut = p.radius[i] + p.radius[j] + range_ + skin_;
          if (dx * dx + dy * dy < cut * cut) visit(static_cast<std::int32_t>(j));
        }
      }
  };

  row_start_.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t count = 0;
    scan(i, [&](std::int32_t) { ++count; });
    row_start_[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
  neighbors_.resize(static_cast<std::size_t>(row_start_[n]));
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t at = static_cast<std::size_t>(row_start_[i]);
    scan(i, [&](std::int32_t j) { neighbors_[at++] = j; });
  }

  x_ref_ = p.x;
  y_ref_ = p.y;
  build_indices(n);
  ++builds_;
}

void NeighborList::build_indices(std::size_t n) {
  first_.resize(neighbors_.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (auto p = row_start_[i]; p < row_start_[i + 1]; ++p) first_[static_cast<std::size_t>(p)] = static_cast<std::int32_t>(i);
  // Pair p = (i, j) crosses blocks when j's block is not i's.
  std::vector<std::int32_t> crossing;
  for (std::size_t p = 0; p < neighbors_.size(); ++p)
    if (static_cast<std::size_t>(neighbors_[p]) / kBlock != static_cast<std::size_t>(first_[p]) / kBlock)
      crossing.push_back(static_cast<std::int32_t>(p));
  reverse_start_.assign(n + 1, 0);
  for (std::int32_t p : crossing) ++reverse_start_[static_cast<std::size_t>(neighbors_[static_cast<std::size_t>(p)]) + 1];
  for (std::size_t i = 0; i < n; ++i) reverse_start_[i + 1] += reverse_start_[i];
  reverse_pairs_.resize(crossing.size());
  std::vector<std::int32_t> fill(reverse_start_.begin(), reverse_start_.end() - 1);
  for (std::int32_t p : crossing)
    reverse_pairs_[static_cast<std::size_t>(fill[static_cast<std::size_t>(neighbors_[static_cast<std::size_t>(p)])]++)] = p;
}

bool NeighborList::needs_rebuild(const Particles& p) const {
  const std::size_t n = p.size();
  if (x_ref_.size() != n) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const double *x = p.x.data(), *y = p.y.data(), *x_ref = x_ref_.data(), *y_ref = y_ref_.data();
  double max2 = 0.0;
#pragma omp parallel for simd schedule(static) reduction(max : max2)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - x_ref[i], dy = y[i] - y_ref[i];
    max2 = std::max(max2, dx * dx + dy * dy);
  }
  return max2 > limit2;
}

void NeighborList::restore(std::vector<double> x_ref, std::vector<double> y_ref, std::vector<std::int32_t> row_start,
                           std::vector<std::int32_t> neighbors) {
  const std::size_t n = x_ref.size();
  x_ref_ = std::move(x_ref);
  y_ref_ = std::move(y_ref);
  row_start_ = std::move(row_start);
  neighbors_ = std::move(neighbors);
  build_indices(n);
}

}  // namespace spa
