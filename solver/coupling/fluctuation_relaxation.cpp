#include "fluctuation_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../params.hpp"

namespace spa {

void MobilityConfig::validate() const {
  require_in("mobility rate", rate, "1/s", finite());
  require_in("mobility start", from, "s", non_negative());
  require_in("mobility noise", noise, "m/s", non_negative());
  if (noise > 0.0 && !(rate > 0.0))
    throw ParameterError("mobility noise " + std::to_string(noise) +
                         " m/s needs a positive mobility rate: the kicks settle at the noise only against a relaxation");
}

FluctuationRelaxation::FluctuationRelaxation(double rate, double width, double height, int nx, int ny, double noise, double dt)
    : rate_(rate), kick_(noise > 0.0 ? noise * std::sqrt(2.0 * rate / dt) : 0.0), dx_(width / nx), dy_(height / ny), nx_(nx), ny_(ny) {}

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Two independent standard normals for particle `id` at DEM step `step` (Box–Muller on two
// 53-bit uniforms in (0, 1]).
std::pair<double, double> normals(std::int32_t id, std::int64_t step) {
  const std::uint64_t key = splitmix64(static_cast<std::uint64_t>(step) * 0x100000001b3ULL ^ static_cast<std::uint64_t>(id));
  const double u1 = (static_cast<double>(splitmix64(key) >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(splitmix64(key ^ 0x5bd1e995ULL) >> 11) * 0x1.0p-53;
  const double radius = std::sqrt(-2.0 * std::log(u1)), angle = 2.0 * std::numbers::pi * u2;
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

}  // namespace

// The cell sums run in index order on one thread: a fixed order, so the same bits at any
// thread count, and O(N) beside the contact forces' O(N · neighbours).
void FluctuationRelaxation::add_to(const Particles& p, Forces& f) {
  const std::size_t n = p.size(), cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  for (auto* a : {&mass_, &mvx_, &mvy_}) a->assign(cells, 0.0);
  cell_.resize(n);
  if (kick_ > 0.0) {  // the kicks' arrays only where there are kicks
    max_.assign(cells, 0.0), may_.assign(cells, 0.0);
    ax_.resize(n), ay_.resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = std::clamp(static_cast<int>(std::floor(p.x[i] / dx_)), 0, nx_ - 1);
    const int cj = std::clamp(static_cast<int>(std::floor(p.y[i] / dy_)), 0, ny_ - 1);
    const int c = cj * nx_ + ci;
    cell_[i] = c;
    mass_[c] += p.mass[i];
    mvx_[c] += p.mass[i] * p.vx[i];
    mvy_[c] += p.mass[i] * p.vy[i];
    if (kick_ > 0.0) {
      const auto [xi, eta] = normals(p.id[i], step_);
      ax_[i] = kick_ * xi;
      ay_[i] = kick_ * eta;
      max_[c] += p.mass[i] * ax_[i];
      may_[c] += p.mass[i] * ay_[i];
    }
  }
  ++step_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(cell_[i]);
    f.fx[i] -= rate_ * p.mass[i] * (p.vx[i] - mvx_[c] / mass_[c]);
    f.fy[i] -= rate_ * p.mass[i] * (p.vy[i] - mvy_[c] / mass_[c]);
    if (kick_ > 0.0) {
      f.fx[i] += p.mass[i] * (ax_[i] - max_[c] / mass_[c]);
      f.fy[i] += p.mass[i] * (ay_[i] - may_[c] / mass_[c]);
    }
  }
}

}  // namespace spa
