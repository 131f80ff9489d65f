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

  cv::Mat labels;
  const int n = cv::connectedComponents(mask, labels, options.connectivity, CV_32S);

  // Per label: freeboard or a distributor jet (not a bubble either way), its cells, and the
  // sums of the centroid's weights ε − ε_bcl.
  struct Region {
    bool freeboard = false;
    int cells = 0;
    double w = 0.0, wi = 0.0, wj = 0.0;
  };
  std::vector<Region> regions(static_cast<std::size_t>(n));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int l = labels.at<int>(j, i);
      if (l == 0) continue;
      Region& r = regions[static_cast<std::size_t>(l)];
      if (j == 0 || j == ny - 1 || freeboard.at<unsigned char>(j, i)) r.freeboard = true;
      const double w = eps.at(i, j) - eps_bcl;  // > 0 in every cell of a bubble
      ++r.cells, r.w += w, r.wi += w * i, r.wj += w * j;
    }

  std::vector<Bubble> out;
  const double cell_area = eps.dx * eps.dy;
  for (int l = 1; l < n; ++l) {  // label 0 is the dense background
    const Region& r = regions[static_cast<std::size_t>(l)];
    if (r.freeboard || r.cells < options.min_cells) continue;
    Bubble b;
    b.cells = r.cells;
    b.area = r.cells * cell_area;
    b.D_b = std::sqrt(4.0 * b.area / std::numbers::pi);
    b.x = eps.x0 + r.wi / r.w * eps.dx;
    b.y = eps.y0 + r.wj / r.w * eps.dy;
    out.push_back(b);
  }
  return out;
}

double sample_bin_width(std::vector<double> x) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const auto quantile = [&](double q) {
    const double at = q * static_cast<double>(x.size() - 1);
    const auto lo = static_cast<std::size_t>(at);
    const double frac = at - static_cast<double>(lo);
    return lo + 1 < x.size() ? x[lo] + frac * (x[lo + 1] - x[lo]) : x[lo];
  };
  const double iqr = quantile(0.75) - quantile(0.25);
  if (x.size() < 4 || iqr <= 0.0) return 0.1 * (x.back() - x.front());
  return 2.0 * iqr / std::cbrt(static_cast<double>(x.size()));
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

namespace {

void check_track_input(const std::vector<std::vector<Bubble>>& snapshots, const std::vector<double>& times,
                       const TrackOptions& options) {
  if (times.size() != snapshots.size())
    throw ParameterError("bubble tracking: " + std::to_string(snapshots.size()) + " snapshots but " +
                         std::to_string(times.size()) + " times");
  for (std::size_t s = 0; s < times.size(); ++s) {
    require_in("t", times[s], "s", finite());
    if (s > 0 && !(times[s] > times[s - 1]))
      throw ParameterError("track: times must be strictly increasing, but t[" + std::to_string(s) +
                           "] = " + std::to_string(times[s]) + " s follows " + std::to_string(times[s - 1]) + " s");
  }
  require_in("max_distance", options.max_distance, "D_b", positive());
  require_in("max_gap", options.max_gap, "snapshots", Interval{0.0, kInf, true, false});
}

struct Active {
  int id;
  Bubble b;       // last seen
  double t;       // when, s
  double vx, vy;  // m/s; zero (predict "stays put") for a track seen once
  int missed;     // snapshots missed since
};

// Least-squares slope of y(t) and its standard error, over one track's rows.
void fit_rise_velocity(std::vector<TrackedBubble*>& rows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = rows.size();
  double u = nan, se = nan;
  if (n >= kMinTrackSnapshots) {
    double t_mean = 0.0, y_mean = 0.0;
    for (const TrackedBubble* r : rows) t_mean += r->t, y_mean += r->y;
    t_mean /= static_cast<double>(n), y_mean /= static_cast<double>(n);
    double sxx = 0.0, sxy = 0.0;
    for (const TrackedBubble* r : rows) sxx += (r->t - t_mean) * (r->t - t_mean), sxy += (r->t - t_mean) * (r->y - y_mean);
    u = sxy / sxx;
    double ss = 0.0;
    for (const TrackedBubble* r : rows) {
      const double e = r->y - y_mean - u * (r->t - t_mean);
      ss += e * e;
    }
    se = std::sqrt(ss / static_cast<double>(n - 2) / sxx);
  }
  for (TrackedBubble* r : rows) r->u_b = u, r->u_b_se = se;
}

}  // namespace

std::vector<TrackedBubble> track(const std::vector<std::vector<Bubble>>& snapshots, const std::vector<double>& times,
                                 const TrackOptions& options) {
  check_track_input(snapshots, times, options);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Active> active;
  std::vector<TrackedBubble> rows;
  int next_id = 0;

  for (std::size_t s = 0; s < snapshots.size(); ++s) {
    const std::vector<Bubble>& cand = snapshots[s];
    const std::size_t na = active.size();
    // Who is in whose gate: a pair continues only if each counts the other alone.
    std::vector<int> gated_tracks(cand.size(), 0), gated_cands(na, 0);
    std::vector<std::size_t> partner(na, 0);
    for (std::size_t a = 0; a < na; ++a) {
      const Active& tr = active[a];
      const double dt = times[s] - tr.t;
      const double px = tr.b.x + tr.vx * dt, py = tr.b.y + tr.vy * dt;
      for (std::size_t c = 0; c < cand.size(); ++c)
        if (std::hypot(cand[c].x - px, cand[c].y - py) <= options.max_distance * tr.b.D_b) {
          ++gated_tracks[c], ++gated_cands[a];
          partner[a] = c;
        }
    }
    std::vector<Active> next;
    std::vector<char> continued(cand.size(), 0);
    const std::size_t first_row = rows.size();
    for (std::size_t a = 0; a < na; ++a) {
      Active tr = active[a];
      if (gated_cands[a] == 0) {  // nothing in the gate: a gap, or the end
        if (++tr.missed <= options.max_gap) next.push_back(tr);
        continue;
      }
      const std::size_t c = partner[a];
      if (gated_cands[a] > 1 || gated_tracks[c] > 1) continue;  // a split or a merge ends it
      const Bubble& b = cand[c];
      const double dt = times[s] - tr.t;
      const double vx = (b.x - tr.b.x) / dt, vy = (b.y - tr.b.y) / dt;
      next.push_back({tr.id, b, times[s], vx, vy, 0});
      rows.push_back({s, times[s], tr.id, b.x, b.y, b.area, b.D_b, nan, nan, vy});
      continued[c] = 1;
    }
    for (std::size_t c = 0; c < cand.size(); ++c) {
      if (continued[c]) continue;
      next.push_back({next_id, cand[c], times[s], 0.0, 0.0, 0});
      rows.push_back({s, times[s], next_id, cand[c].x, cand[c].y, cand[c].area, cand[c].D_b, nan, nan, nan});
      ++next_id;
    }
    std::sort(rows.begin() + static_cast<std::ptrdiff_t>(first_row), rows.end(),
              [](const TrackedBubble& p, const TrackedBubble& q) { return p.track < q.track; });
    active = std::move(next);
  }

  std::vector<std::vector<TrackedBubble*>> by_track(static_cast<std::size_t>(next_id));
  for (TrackedBubble& r : rows) by_track[static_cast<std::size_t>(r.track)].push_back(&r);
  for (auto& t : by_track) fit_rise_velocity(t);
  return rows;
}

std::vector<BubbleTrack> tracks_of(const std::vector<TrackedBubble>& rows) {
  std::vector<BubbleTrack> out;
  for (const TrackedBubble& r : rows) {
    const auto k = static_cast<std::size_t>(r.track);
    if (k >= out.size()) out.resize(k + 1);
    BubbleTrack& t = out[k];
    if (t.snapshots++ == 0) t.track = r.track, t.t_first = r.t, t.u_b = r.u_b, t.u_b_se = r.u_b_se;
    t.t_last = r.t;
    t.D_b += r.D_b;
  }
  for (BubbleTrack& t : out) t.D_b /= static_cast<double>(t.snapshots);
  return out;
}

std::vector<double> rise_velocities(const BubbleLevel& level) {
  std::vector<double> u;
  for (const BubbleTrack& t : level.tracks)
    if (std::isfinite(t.u_b)) u.push_back(t.u_b);
  return u;
}

std::vector<BubbleLevel> analyse_snapshots(const std::vector<ScalarField>& fields, const std::vector<double>& times,
                                           const std::vector<double>& eps_bcl, double bin_width, double max_D_b,
                                           const BubbleOptions& options) {
  std::vector<BubbleLevel> out;
  for (double level : eps_bcl) {
    std::vector<std::vector<Bubble>> snapshots;
    for (const ScalarField& f : fields) snapshots.push_back(find_bubbles(f, level, options));
    BubbleLevel l{.eps_bcl = level, .bubbles = track(snapshots, times), .tracks = {}, .histogram = {}};
    l.tracks = tracks_of(l.bubbles);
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
  std::string out = "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b,u_b_se,u_b_step\n";
  for (const BubbleLevel& l : levels) {
    int id = 0;
    std::size_t last_snapshot = 0;
    for (const TrackedBubble& b : l.bubbles) {
      if (b.snapshot != last_snapshot) id = 0, last_snapshot = b.snapshot;
      out += std::to_string(b.snapshot) + ',' + csv_number(b.t) + ',' + csv_number(l.eps_bcl) + ',' +
             std::to_string(id++) + ',' + std::to_string(b.track) + ',' + csv_number(b.x) + ',' + csv_number(b.y) +
             ',' + csv_number(b.area) + ',' + csv_number(b.D_b) + ',' + csv_number(b.u_b) + ',' + csv_number(b.u_b_se) +
             ',' + csv_number(b.u_b_step) + '\n';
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
