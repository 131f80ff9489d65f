#include "umf.hpp"

#include "csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "solver/params.hpp"

namespace spa::analysis {
namespace {

[[noreturn]] void fail(const std::string& what) { throw ParameterError(what); }

void check_values(std::span<const UmfSample> s, std::string_view fn) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const UmfSample& p = s[i];
    if (!std::isfinite(p.t) || !std::isfinite(p.u0) || !std::isfinite(p.dP)) {
      std::ostringstream m;
      m << fn << ": sample " << i << " is not finite (t = " << p.t << " s, u0 = " << p.u0
        << " m/s, dP = " << p.dP << " Pa)";
      fail(m.str());
    }
    if (p.u0 < 0.0) {
      std::ostringstream m;
      m << fn << ": sample " << i << " has u0 = " << p.u0 << " m/s < 0";
      fail(m.str());
    }
  }
}

void sort_by_u0(std::vector<UmfSample>& v) {
  std::stable_sort(v.begin(), v.end(), [](const UmfSample& x, const UmfSample& y) { return x.u0 < y.u0; });
}

struct Split {
  double ssr = std::numeric_limits<double>::infinity();
  std::size_t k = 0;  // points [0, k) fixed bed, [k, n) plateau
  double A = 0.0, B = 0.0;  // Ergun coefficients in x = u0 / u_scale
  double P = 0.0, ssr_fixed = 0.0, ssr_plateau = 0.0;
};

// Least squares dP = A x + B x² over pts[0, k), x = u0 / s. Scaling by s = max u0 keeps the
// normal equations well conditioned for u0 ~ 1e-3 m/s (Σu⁴ ~ 1e-12 otherwise).
std::optional<std::pair<double, double>> ergun_fit(const std::vector<UmfSample>& pts, std::size_t k,
                                                   double s, bool inertial) {
  double s2 = 0, s3 = 0, s4 = 0, sy1 = 0, sy2 = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double x = pts[i].u0 / s, y = pts[i].dP;
    s2 += x * x;
    s3 += x * x * x;
    s4 += x * x * x * x;
    sy1 += x * y;
    sy2 += x * x * y;
  }
  if (!inertial) {
    if (!(s2 > 0.0)) return std::nullopt;
    return std::pair{sy1 / s2, 0.0};
  }
  const double det = s2 * s4 - s3 * s3;
  // Relative test: det vanishes when the x are not at least two distinct non-zero values.
  if (!(det > 1e-12 * s2 * s4)) return std::nullopt;
  return std::pair{(sy1 * s4 - sy2 * s3) / det, (s2 * sy2 - s3 * sy1) / det};
}

// The points sorted by u0, once they are shown to be enough for m on each branch and to
// span a positive u0 range.
std::vector<UmfSample> fit_points(std::span<const UmfSample> points, std::size_t m) {
  if (m < 2) fail("u_mf fit: at least 2 points per branch are needed (min_branch_points)");
  check_values(points, "u_mf fit");
  std::vector<UmfSample> pts(points.begin(), points.end());
  sort_by_u0(pts);
  const std::size_t n = pts.size();
  if (n < 2 * m) {
    std::ostringstream s;
    s << "u_mf fit: " << n << " points (after branch selection and binning), at least " << 2 * m
      << " needed (" << m << " on the fixed bed and " << m << " on the plateau)";
    fail(s.str());
  }
  const double umin = pts.front().u0, umax = pts.back().u0;
  if (!(umax > 0.0) || !(umax > umin)) {
    std::ostringstream s;
    s << "u_mf fit: u0 spans [" << umin << ", " << umax
      << "] m/s; a pressure-drop curve needs a positive u0 range";
    fail(s.str());
  }
  return pts;
}

// The split of the sorted points with the least total squared residual, at least m points
// on each side; the plateau is their mean, or `known_plateau` when given.
Split best_split(const std::vector<UmfSample>& pts, std::size_t m, bool inertial,
                 std::optional<double> known_plateau = std::nullopt) {
  const std::size_t n = pts.size();
  const double umax = pts.back().u0;
  Split best;
  for (std::size_t k = m; k + m <= n; ++k) {
    const auto ab = ergun_fit(pts, k, umax, inertial);
    if (!ab) continue;
    double P = 0.0;
    for (std::size_t i = k; i < n; ++i) P += pts[i].dP;
    P = known_plateau.value_or(P / static_cast<double>(n - k));
    double sf = 0.0, sp = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      const double x = pts[i].u0 / umax;
      const double r = pts[i].dP - (ab->first * x + ab->second * x * x);
      sf += r * r;
    }
    for (std::size_t i = k; i < n; ++i) sp += (pts[i].dP - P) * (pts[i].dP - P);
    if (sf + sp < best.ssr) best = {sf + sp, k, ab->first, ab->second, P, sf, sp};
  }
  if (!std::isfinite(best.ssr))
    fail("u_mf fit: no split leaves at least two distinct non-zero u0 on the fixed-bed branch");
  return best;
}

// Least-squares line dP = slope u0 + intercept over pts; slope 0 (and the mean as the
// intercept) when all the points share one u0.
FixedBedLine least_squares_line(std::span<const UmfSample> pts) {
  const auto count = static_cast<double>(pts.size());
  double mu = 0.0, my = 0.0;
  for (const UmfSample& p : pts) mu += p.u0, my += p.dP;
  mu /= count;
  my /= count;
  double suu = 0.0, suy = 0.0;
  for (const UmfSample& p : pts) {
    suu += (p.u0 - mu) * (p.u0 - mu);
    suy += (p.u0 - mu) * (p.dP - my);
  }
  const double slope = suu > 0.0 ? suy / suu : 0.0;
  return {slope, my - slope * mu, pts.size()};
}

// Least-squares slope of dP over pts[k, end), for the plateau check.
double plateau_slope(const std::vector<UmfSample>& pts, std::size_t k) {
  return least_squares_line(std::span(pts).subspan(k)).slope;
}

// The split's fits in physical units (it holds A, B in x = u0 / max u0); u_mf still 0.
UmfFit split_fit(const Split& best, const std::vector<UmfSample>& pts) {
  const double umax = pts.back().u0;
  UmfFit f;
  f.a = best.A / umax;
  f.b = best.B / (umax * umax);
  f.plateau_dP = best.P;
  f.n_fixed_bed = best.k;
  f.n_plateau = pts.size() - best.k;
  f.rms_fixed_bed = std::sqrt(best.ssr_fixed / static_cast<double>(f.n_fixed_bed));
  f.rms_plateau = std::sqrt(best.ssr_plateau / static_cast<double>(f.n_plateau));
  f.plateau_slope = plateau_slope(pts, best.k);
  return f;
}

// u_mf where the fixed-bed fit meets the plateau, after checking that the split really is a
// rising fixed bed and a flat plateau that meet below umax.
double checked_umf(const UmfFit& f, double umax, double max_plateau_slope_ratio) {
  std::ostringstream why;
  why << "u_mf fit: no plateau: the best split has " << f.n_fixed_bed << " fixed-bed points (dP = "
      << f.a << " u0 + " << f.b << " u0^2 Pa) and " << f.n_plateau << " plateau points (dP = "
      << f.plateau_dP << " Pa, slope " << f.plateau_slope << " Pa s/m); ";
  const double disc = f.a * f.a + 4.0 * f.b * f.plateau_dP;
  const double denom = f.a + std::sqrt(std::max(disc, 0.0));
  if (!(f.plateau_dP > 0.0) || disc < 0.0 || !(denom > 0.0)) {
    why << "the fixed-bed fit never reaches the plateau at positive u0";
    fail(why.str());
  }
  const double u_mf = 2.0 * f.plateau_dP / denom;
  if (!(u_mf < umax)) {
    why << "the intersection u_mf = " << u_mf << " m/s is not below the largest u0 = " << umax
        << " m/s";
    fail(why.str());
  }
  // Ergun's viscous term is a permeability: a bed's dP rises with u0 from the origin. A
  // fixed-bed fit with a <= 0 is not a fixed bed (a wet plug falling onto the distributor
  // at dP near its weight, then 0, fits dP = -41,000 u0 + 2.9e6 u0² on three points).
  if (!(f.a > 0.0)) {
    why << "the fixed-bed fit has no positive viscous term (a = " << f.a << " Pa s/m): these points are not a packed bed";
    fail(why.str());
  }
  const double fixed_slope = f.a + 2.0 * f.b * u_mf;
  if (!(fixed_slope > 0.0)) {
    why << "the fixed-bed fit does not rise at u_mf = " << u_mf << " m/s";
    fail(why.str());
  }
  if (std::abs(f.plateau_slope) > max_plateau_slope_ratio * fixed_slope) {
    why << "the plateau slope is " << std::abs(f.plateau_slope) / fixed_slope
        << " of the fixed-bed slope " << fixed_slope << " Pa s/m at u_mf = " << u_mf
        << " m/s (allowed " << max_plateau_slope_ratio << ")";
    fail(why.str());
  }
  return u_mf;
}

}  // namespace

std::vector<UmfSample> defluidization_branch(std::span<const UmfSample> run) {
  check_values(run, "defluidization branch");
  for (std::size_t i = 1; i < run.size(); ++i)
    if (run[i].t < run[i - 1].t) {
      std::ostringstream m;
      m << "defluidization branch: samples are not in time order at sample " << i << " (t = "
        << run[i - 1].t << " s, then " << run[i].t << " s)";
      fail(m.str());
    }
  std::vector<UmfSample> out;
  if (run.empty()) return out;
  const auto imax = static_cast<std::size_t>(
      std::max_element(run.begin(), run.end(), [](auto& x, auto& y) { return x.u0 < y.u0; }) - run.begin());
  const double umax = run[imax].u0;
  const bool decreases = std::any_of(run.begin() + static_cast<std::ptrdiff_t>(imax), run.end(),
                                     [&](const UmfSample& p) { return p.u0 < umax; });
  out.assign(decreases ? run.begin() + static_cast<std::ptrdiff_t>(imax) : run.begin(), run.end());
  sort_by_u0(out);
  return out;
}

std::vector<UmfSample> bin_by_u0(std::span<const UmfSample> samples, std::size_t n_bins) {
  if (n_bins == 0) fail("bin_by_u0: n_bins = 0");
  if (samples.empty()) return {};
  auto [lo_it, hi_it] = std::minmax_element(samples.begin(), samples.end(),
                                            [](auto& x, auto& y) { return x.u0 < y.u0; });
  const double lo = lo_it->u0, hi = hi_it->u0;
  // All at one u0: one bin. Otherwise bin j holds [lo + j w, lo + (j + 1) w), the last one
  // closed so that hi falls in it.
  const double w = hi > lo ? (hi - lo) / static_cast<double>(n_bins) : 1.0;
  std::vector<UmfSample> sum(n_bins);
  std::vector<std::size_t> count(n_bins, 0);
  for (const UmfSample& p : samples) {
    const auto j = std::min(n_bins - 1, static_cast<std::size_t>((p.u0 - lo) / w));
    sum[j].t += p.t;
    sum[j].u0 += p.u0;
    sum[j].dP += p.dP;
    ++count[j];
  }
  std::vector<UmfSample> out;
  for (std::size_t j = 0; j < n_bins; ++j) {
    if (count[j] == 0) continue;
    const double n = static_cast<double>(count[j]);
    out.push_back({sum[j].t / n, sum[j].u0 / n, sum[j].dP / n});
  }
  return out;
}

UmfFit fit_umf(std::span<const UmfSample> run, const UmfOptions& opt, std::optional<double> dP_weight) {
  std::vector<UmfSample> branch = defluidization_branch(run);
  if (branch.size() > opt.max_points) branch = bin_by_u0(branch, opt.max_points);
  return dP_weight ? fit_umf_weight_line(branch, *dP_weight, opt) : fit_umf_curve(branch, opt);
}

UmfFit fit_umf_curve(std::span<const UmfSample> points, const UmfOptions& opt) {
  const std::vector<UmfSample> pts = fit_points(points, opt.min_branch_points);
  UmfFit f = split_fit(best_split(pts, opt.min_branch_points, opt.inertial_term), pts);
  f.u_mf = checked_umf(f, pts.back().u0, opt.max_plateau_slope_ratio);
  return f;
}

UmfFit fit_umf_weight_line(std::span<const UmfSample> points, double dP_weight, const UmfOptions& opt) {
  if (!(dP_weight > 0.0) || !std::isfinite(dP_weight)) {
    std::ostringstream s;
    s << "u_mf by the weight line: the bed's weight per area is " << dP_weight << " Pa; it must be positive";
    fail(s.str());
  }
  const std::vector<UmfSample> pts = fit_points(points, opt.min_branch_points);
  UmfFit f = split_fit(best_split(pts, opt.min_branch_points, opt.inertial_term, dP_weight), pts);
  f.u_mf = checked_umf(f, pts.back().u0, opt.max_plateau_slope_ratio);
  return f;
}

FixedBedLine fixed_bed_line(std::span<const UmfSample> branch, double u_max) {
  check_values(branch, "fixed-bed line");
  std::vector<UmfSample> pts;
  for (const UmfSample& p : branch)
    if (p.u0 > 0.0 && p.u0 <= u_max) pts.push_back(p);
  const auto distinct = [&] {
    for (const UmfSample& p : pts)
      if (p.u0 != pts.front().u0) return true;
    return false;
  };
  if (pts.size() < 3 || !distinct()) {
    std::ostringstream s;
    s << "fixed-bed line: " << pts.size() << " point(s) with 0 < u0 <= " << u_max
      << " m/s; a line needs at least three, at two or more u0";
    fail(s.str());
  }
  return least_squares_line(pts);
}

std::vector<UmfSample> read_umf_csv(const std::string& path) {
  const CsvColumns c = read_csv_columns(path, {"u0", "dP"}, {"t"});
  std::vector<UmfSample> out(c.rows);
  for (std::size_t k = 0; k < c.rows; ++k)
    out[k] = {c.has("t") ? c.values.at("t")[k] : static_cast<double>(k), c.values.at("u0")[k], c.values.at("dP")[k]};
  return out;
}

}  // namespace spa::analysis
