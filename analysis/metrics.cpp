#include "metrics.hpp"

#include <limits>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "solver/params.hpp"

namespace spa::analysis {
namespace {

[[noreturn]] void fail(const std::string& what) { throw ParameterError(what); }

void require_sample(std::string_view fn, std::string_view name, std::span<const double> x) {
  if (x.empty()) fail(std::string(fn) + ": sample '" + std::string(name) + "' is empty");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) {
      std::ostringstream s;
      s << fn << ": sample '" << name << "' has a non-finite value " << x[i] << " at index " << i;
      fail(s.str());
    }
}

void require_series(std::string_view name, std::span<const double> t, std::span<const double> v) {
  std::ostringstream s;
  s << "mean relative error: the " << name << " series ";
  if (t.empty()) fail(s.str() + "is empty");
  if (t.size() != v.size()) {
    s << t.size() << " times but " << v.size() << " values";
    fail(s.str());
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(v[i])) {
      s << "non-finite time or value at index " << i;
      fail(s.str());
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      s << "times are not strictly increasing at index " << i << " (" << t[i - 1] << " s, then "
        << t[i] << " s)";
      fail(s.str());
    }
  }
}

std::vector<double> sorted(std::span<const double> x) {
  std::vector<double> v(x.begin(), x.end());
  std::sort(v.begin(), v.end());
  return v;
}

// Walks the merged distinct values of two sorted samples; after each value x_k calls
// f(x_k, x_{k+1} or x_k at the end, F_a(x_k), F_b(x_k)). Between x_k and x_{k+1} both
// step functions are constant, which is what makes W1 and KS exact.
template <class F>
void walk_steps(const std::vector<double>& a, const std::vector<double>& b, F&& f) {
  std::size_t i = 0, j = 0;
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  while (i < a.size() || j < b.size()) {
    const double x = (j >= b.size() || (i < a.size() && a[i] <= b[j])) ? a[i] : b[j];
    while (i < a.size() && a[i] == x) ++i;
    while (j < b.size() && b[j] == x) ++j;
    double next = x;
    if (i < a.size() && j < b.size()) next = std::min(a[i], b[j]);
    else if (i < a.size()) next = a[i];
    else if (j < b.size()) next = b[j];
    f(x, next, static_cast<double>(i) / na, static_cast<double>(j) / nb);
  }
}

}  // namespace

double relative_error(double a, double ref) {
  if (!std::isfinite(a) || !std::isfinite(ref)) {
    std::ostringstream s;
    s << "relative error: a value is not finite (value " << a << ", reference " << ref << ")";
    fail(s.str());
  }
  if (ref == 0.0) fail("relative error: the reference value is 0, so a relative error is undefined");
  return (a - ref) / ref;
}

double mean_relative_error(std::span<const double> t_a, std::span<const double> a,
                           std::span<const double> t_ref, std::span<const double> ref) {
  require_series("compared", t_a, a);
  require_series("reference", t_ref, ref);
  const double lo = std::max(t_a.front(), t_ref.front());
  const double hi = std::min(t_a.back(), t_ref.back());
  double sum = 0.0;
  std::size_t n = 0, k = 0;  // k: interval [t_a[k], t_a[k+1]] holding the current time
  for (std::size_t i = 0; i < t_ref.size(); ++i) {
    const double t = t_ref[i];
    if (t < lo || t > hi) continue;
    while (k + 1 < t_a.size() && t_a[k + 1] < t) ++k;
    double v = a[k];
    if (k + 1 < t_a.size()) {
      const double w = (t - t_a[k]) / (t_a[k + 1] - t_a[k]);
      v = a[k] + w * (a[k + 1] - a[k]);
    }
    if (ref[i] == 0.0) {
      std::ostringstream s;
      s << "mean relative error: the reference is 0 at t = " << t << " s (index " << i
        << "), so a relative error is undefined";
      fail(s.str());
    }
    sum += std::abs(v - ref[i]) / std::abs(ref[i]);
    ++n;
  }
  if (n == 0) {
    std::ostringstream s;
    s << "mean relative error: no reference sample lies in the common time range [" << lo << ", "
      << hi << "] s";
    fail(s.str());
  }
  return sum / static_cast<double>(n);
}

double wasserstein1(std::span<const double> a, std::span<const double> b) {
  require_sample("wasserstein1", "a", a);
  require_sample("wasserstein1", "b", b);
  double w = 0.0;
  walk_steps(sorted(a), sorted(b),
             [&](double x, double next, double fa, double fb) { w += std::abs(fa - fb) * (next - x); });
  return w;
}

double ks_statistic(std::span<const double> a, std::span<const double> b) {
  require_sample("ks_statistic", "a", a);
  require_sample("ks_statistic", "b", b);
  double d = 0.0;
  walk_steps(sorted(a), sorted(b),
             [&](double, double, double fa, double fb) { d = std::max(d, std::abs(fa - fb)); });
  return d;
}

double kolmogorov_q(double lambda) {
  if (lambda < 0.2) return 1.0;  // the series converges slowly there, and Q is 1 to 1e-6
  double sum = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * lambda * lambda);
    sum += (k % 2 ? 2.0 : -2.0) * term;
    if (term < 1e-12) break;
  }
  return std::clamp(sum, 0.0, 1.0);
}

double ks_p_value(std::span<const double> a, std::span<const double> b) {
  const double n = static_cast<double>(a.size()) * static_cast<double>(b.size()) / static_cast<double>(a.size() + b.size());
  return ks_p_value(ks_statistic(a, b), n);
}

double ks_p_value(double D, double n_e) {
  const double root = std::sqrt(n_e);
  return kolmogorov_q((root + 0.12 + 0.11 / root) * D);
}

double count_ratio(std::size_t n_a, std::size_t n_b) {
  if (n_b == 0) fail("count ratio: the reference count is 0");
  return static_cast<double>(n_a) / static_cast<double>(n_b);
}

SampleComparison compare_samples(std::span<const double> test, std::span<const double> ref) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (ref.empty()) return {nan, nan, nan};
  if (test.empty()) return {0.0, nan, nan};
  return {count_ratio(test.size(), ref.size()), wasserstein1(test, ref), ks_statistic(test, ref)};
}

}  // namespace spa::analysis
