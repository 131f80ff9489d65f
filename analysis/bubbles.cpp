#include "bubbles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "solver/params.hpp"

namespace spa::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_field(const ScalarField& f) {
  if (f.nx < 1 || f.ny < 1 || f.values.size() != static_cast<std::size_t>(f.nx) * f.ny)
    throw ParameterError("voidage field '" + f.name + "' is " + std::to_string(f.nx) + " x " + std::to_string(f.ny) +
                         " but holds " + std::to_string(f.values.size()) + " values");
  require_in("dx", f.dx, "m", positive());
  require_in("dy", f.dy, "m", positive());
}

}  // namespace

std::vector<Bubble> find_bubbles(const ScalarField& eps, double eps_bcl, const BubbleOptions& options) {
  check_field(eps);
  require_in("eps_bcl", eps_bcl, "-", Interval{0.0, 1.0, false, false});
  require_in("freeboard_eps", options.freeboard_eps, "-", open_closed(0.0, 1.0));
  require_in("min_cells", options.min_cells, "cells", Interval{1.0, kInf, true, false});
  if (options.connectivity != 4 && options.connectivity != 8)
    throw ParameterError("connectivity = " + std::to_string(options.connectivity) + " must be 4 or 8");

  const int nx = eps.nx, ny = eps.ny;
  // Row j of the image is height j of the field (y upward); the image is never shown, so
  // no flip is needed.
  cv::Mat mask(ny, nx, CV_8U, cv::Scalar(0));
  cv::Mat freeboard(ny, nx, CV_8U, cv::Scalar(0));
  for (int i = 0; i < nx; ++i) {
    bool above_surface = true;  // scanning down from the top while ε stays ≥ freeboard_eps
    for (int j = ny - 1; j >= 0; --j) {
      const double e = eps.at(i, j);
      if (std::isnan(e))
        throw ParameterError("voidage field '" + eps.name + "' is NaN at cell (" + std::to_string(i) + ", " +
                             std::to_string(j) + ")");
      above_surface = above_surface && e >= options.freeboard_eps;
      if (above_surface) freeboard.at<unsigned char>(j, i) = 1;
      if (e > eps_bcl || above_surface) mask.at<unsigned char>(j, i) = 1;
    }
  }

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, options.connectivity, CV_32S);

  std::vector<char> is_freeboard(static_cast<std::size_t>(n), 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int l = labels.at<int>(j, i);
      if (l > 0 && (j == ny - 1 || freeboard.at<unsigned char>(j, i))) is_freeboard[static_cast<std::size_t>(l)] = 1;
    }

  std::vector<Bubble> out;
  const double cell_area = eps.dx * eps.dy;
  for (int l = 1; l < n; ++l) {  // label 0 is the dense background
    const int cells = stats.at<int>(l, cv::CC_STAT_AREA);
    if (is_freeboard[static_cast<std::size_t>(l)] || cells < options.min_cells) continue;
    Bubble b;
    b.cells = cells;
    b.area = cells * cell_area;
    b.D_b = std::sqrt(4.0 * b.area / std::numbers::pi);
    b.x = eps.x0 + centroids.at<double>(l, 0) * eps.dx;
    b.y = eps.y0 + centroids.at<double>(l, 1) * eps.dy;
    out.push_back(b);
  }
  return out;
}

Histogram histogram(const std::vector<double>& D_b, double bin_width, double max) {
  require_in("bin_width", bin_width, "m", positive());
  require_in("max", max, "m", positive());
  // The tolerance keeps max = 0.2, w = 0.01 at 20 bins despite 0.2/0.01 = 20.000000000000004.
  const auto nbins = static_cast<std::size_t>(std::max(1.0, std::ceil(max / bin_width * (1.0 - 1e-12))));
  Histogram h;
  h.counts.assign(nbins, 0);
  h.edges.resize(nbins + 1);
  for (std::size_t k = 0; k <= nbins; ++k) h.edges[k] = static_cast<double>(k) * bin_width;
  for (double d : D_b) {
    require_in("D_b", d, "m", Interval{0.0, kInf, true, false});
    const double k = std::floor(d / bin_width);
    if (k >= static_cast<double>(nbins))
      ++h.overflow;
    else
      ++h.counts[static_cast<std::size_t>(k)];
  }
  return h;
}

std::vector<TrackedBubble> track(const std::vector<std::vector<Bubble>>& snapshots, const std::vector<double>& times,
                                 const TrackOptions& options) {
  if (times.size() != snapshots.size())
    throw ParameterError("track: " + std::to_string(snapshots.size()) + " snapshots but " +
                         std::to_string(times.size()) + " times");
  for (std::size_t s = 0; s < times.size(); ++s) {
    require_in("t", times[s], "s", finite());
    if (s > 0 && !(times[s] > times[s - 1]))
      throw ParameterError("track: times must be strictly increasing, but t[" + std::to_string(s) +
                           "] = " + std::to_string(times[s]) + " s follows " + std::to_string(times[s - 1]) + " s");
  }
  require_in("max_distance", options.max_distance, "D_b", positive());
  require_in("area_weight", options.area_weight, "-", non_negative());

  struct Active {
    int id;
    Bubble b;
    double vx, vy;  // m/s; zero (predict "stays put") for a track seen once
  };
  std::vector<Active> active;
  std::vector<TrackedBubble> rows;
  int next_id = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  auto row = [&](std::size_t s, int id, const Bubble& b, double u_b) {
    rows.push_back({s, times[s], id, b.x, b.y, b.area, b.D_b, u_b});
  };

  for (std::size_t s = 0; s < snapshots.size(); ++s) {
    const std::vector<Bubble>& cand = snapshots[s];
    std::vector<Active> next;
    std::vector<char> taken(cand.size(), 0);
    const std::size_t first_row = rows.size();
    if (s > 0) {
      const double dt = times[s] - times[s - 1];
      struct Pair {
        double cost;
        std::size_t a, c;
      };
      std::vector<Pair> pairs;
      for (std::size_t a = 0; a < active.size(); ++a) {
        const Active& tr = active[a];
        const double px = tr.b.x + tr.vx * dt, py = tr.b.y + tr.vy * dt;
        for (std::size_t c = 0; c < cand.size(); ++c) {
          const double miss = std::hypot(cand[c].x - px, cand[c].y - py);
          if (!(miss <= options.max_distance * tr.b.D_b)) continue;
          const double a_max = std::max(cand[c].area, tr.b.area);
          const double d_area = a_max > 0.0 ? std::abs(cand[c].area - tr.b.area) / a_max : 0.0;
          pairs.push_back({miss / tr.b.D_b + options.area_weight * d_area, a, c});
        }
      }
      std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& p, const Pair& q) { return p.cost < q.cost; });
      std::vector<char> used(active.size(), 0);
      for (const Pair& p : pairs) {
        if (used[p.a] || taken[p.c]) continue;
        used[p.a] = taken[p.c] = 1;
        const Active& tr = active[p.a];
        const Bubble& b = cand[p.c];
        const double vx = (b.x - tr.b.x) / dt, vy = (b.y - tr.b.y) / dt;
        next.push_back({tr.id, b, vx, vy});
        row(s, tr.id, b, vy);
      }
    }
    for (std::size_t c = 0; c < cand.size(); ++c) {
      if (taken[c]) continue;
      next.push_back({next_id, cand[c], 0.0, 0.0});
      row(s, next_id, cand[c], nan);
      ++next_id;
    }
    std::sort(rows.begin() + static_cast<std::ptrdiff_t>(first_row), rows.end(),
              [](const TrackedBubble& p, const TrackedBubble& q) { return p.track < q.track; });
    active = std::move(next);
  }
  return rows;
}

std::vector<BubbleLevel> analyse_snapshots(const std::vector<ScalarField>& fields, const std::vector<double>& times,
                                           const std::vector<double>& eps_bcl, double bin_width, double max_D_b,
                                           const BubbleOptions& options) {
  std::vector<BubbleLevel> out;
  for (double level : eps_bcl) {
    std::vector<std::vector<Bubble>> snapshots;
    for (const ScalarField& f : fields) snapshots.push_back(find_bubbles(f, level, options));
    BubbleLevel l{.eps_bcl = level, .bubbles = track(snapshots, times), .histogram = {}};
    std::vector<double> diameters;
    for (const TrackedBubble& b : l.bubbles) diameters.push_back(b.D_b);
    l.histogram = histogram(diameters, bin_width, max_D_b);
    out.push_back(std::move(l));
  }
  return out;
}

namespace {

// Shortest text that reads back to the same double; empty for NaN (a missing value).
std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string bubbles_csv(const std::vector<BubbleLevel>& levels) {
  std::string out = "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b\n";
  for (const BubbleLevel& l : levels) {
    int id = 0;
    std::size_t last_snapshot = 0;
    for (const TrackedBubble& b : l.bubbles) {
      if (b.snapshot != last_snapshot) id = 0, last_snapshot = b.snapshot;
      out += std::to_string(b.snapshot) + ',' + csv_number(b.t) + ',' + csv_number(l.eps_bcl) + ',' +
             std::to_string(id++) + ',' + std::to_string(b.track) + ',' + csv_number(b.x) + ',' + csv_number(b.y) +
             ',' + csv_number(b.area) + ',' + csv_number(b.D_b) + ',' + csv_number(b.u_b) + '\n';
    }
  }
  return out;
}

std::string histogram_csv(const std::vector<BubbleLevel>& levels) {
  std::string out = "eps_bcl,D_b_lo,D_b_hi,count\n";
  for (const BubbleLevel& l : levels) {
    const Histogram& h = l.histogram;
    for (std::size_t k = 0; k < h.counts.size(); ++k)
      out += csv_number(l.eps_bcl) + ',' + csv_number(h.edges[k]) + ',' + csv_number(h.edges[k + 1]) + ',' +
             std::to_string(h.counts[k]) + '\n';
    out += csv_number(l.eps_bcl) + ',' + csv_number(h.edges.back()) + ",inf," + std::to_string(h.overflow) + '\n';
  }
  return out;
}

}  // namespace spa::analysis
