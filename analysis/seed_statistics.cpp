#include "seed_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "metrics.hpp"

namespace spa::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean(const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size()); }

// Sample variance (n − 1).
double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return ss / static_cast<double>(x.size() - 1);
}

// Welch's interval of a + b, the two independent estimates' variances va (from na seeds) and vb.
SeedEstimate welch(double value, double va, int na, double vb, int nb) {
  const double var = va + vb;
  const double denom = va * va / (na - 1) + vb * vb / (nb - 1);
  const double dof = denom > 0.0 ? var * var / denom : static_cast<double>(na + nb - 2);
  // Rounded down: the quantile of fewer degrees of freedom is the wider, the safe side.
  const double half = t_quantile_975(std::max(1, static_cast<int>(std::floor(dof)))) * std::sqrt(var);
  return {value, value - half, value + half, dof};
}

}  // namespace

double t_quantile_975(int dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                 2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                 2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return kNaN;
  if (dof <= 30) return table[dof - 1];
  return 1.960 + 2.4 / dof;  // within 0.1% of the exact quantile beyond 30 degrees of freedom
}

std::optional<SeedEstimate> unpaired_relative(const std::vector<double>& x, const std::vector<double>& ref) {
  if (x.size() < 2 || ref.size() < 2) return std::nullopt;
  const double mx = mean(x), my = mean(ref);
  if (my == 0.0) return std::nullopt;
  const double r = mx / my - 1.0;
  const int nx = static_cast<int>(x.size()), ny = static_cast<int>(ref.size());
  return welch(r, variance(x) / nx / (my * my), nx, (1.0 + r) * (1.0 + r) * variance(ref) / ny / (my * my), ny);
}

std::optional<SeedEstimate> unpaired_difference(const std::vector<double>& x, const std::vector<double>& ref) {
  if (x.size() < 2 || ref.size() < 2) return std::nullopt;
  const int nx = static_cast<int>(x.size()), ny = static_cast<int>(ref.size());
  return welch(mean(x) - mean(ref), variance(x) / nx, nx, variance(ref) / ny, ny);
}

namespace {

// One-way analysis of variance of the seeds of each side (the sides' means apart):
// DEFF = 1 + (n̄ − 1) ICC, ICC = (MSB − MSW) / (MSB + (n̄ − 1) MSW), clipped to [0, 1].
double design_effect(const std::vector<const SeedSamples*>& sides) {
  double ssb = 0.0, ssw = 0.0;
  int seeds = 0, values = 0, groups = 0;
  for (const SeedSamples* side : sides) {
    std::vector<double> pooled;
    for (const std::vector<double>& s : *side) pooled.insert(pooled.end(), s.begin(), s.end());
    const double m = mean(pooled);
    ++groups;
    for (const std::vector<double>& s : *side) {
      if (s.empty()) continue;
      const double ms = mean(s);
      ssb += static_cast<double>(s.size()) * (ms - m) * (ms - m);
      for (double v : s) ssw += (v - ms) * (v - ms);
      ++seeds, values += static_cast<int>(s.size());
    }
  }
  if (seeds <= groups || values <= seeds) return 1.0;
  const double msb = ssb / (seeds - groups), msw = ssw / (values - seeds);
  const double n_bar = static_cast<double>(values) / seeds;
  if (!(msw > 0.0)) return msb > 0.0 ? n_bar : 1.0;  // every seed's values alike: each seed one draw
  const double icc = std::clamp((msb - msw) / (msb + (n_bar - 1.0) * msw), 0.0, 1.0);
  return 1.0 + (n_bar - 1.0) * icc;
}

int seeds_with_values(const SeedSamples& s) {
  return static_cast<int>(std::count_if(s.begin(), s.end(), [](const std::vector<double>& v) { return !v.empty(); }));
}

std::vector<double> pool(const SeedSamples& s) {
  std::vector<double> out;
  for (const std::vector<double>& v : s) out.insert(out.end(), v.begin(), v.end());
  return out;
}

}  // namespace

std::optional<ClusteredKs> clustered_ks_p(const SeedSamples& a, const SeedSamples& b, double n_e_max) {
  if (seeds_with_values(a) < 2 || seeds_with_values(b) < 2) return std::nullopt;
  const std::vector<double> pa = pool(a), pb = pool(b);
  ClusteredKs out;
  out.D = ks_statistic(pa, pb);
  out.n_e = static_cast<double>(pa.size()) * static_cast<double>(pb.size()) / static_cast<double>(pa.size() + pb.size());
  out.design_effect = design_effect({&a, &b});
  out.n_e_eff = std::min(out.n_e / out.design_effect, n_e_max);
  out.p = ks_p_value(out.D, out.n_e_eff);
  return out;
}

SeedEstimate seed_bootstrap(const std::vector<SeedSamples>& arms, const SeedStatistic& statistic, int resamples,
                            std::uint64_t generator_seed) {
  ArmDraw draw(arms.size());
  for (std::size_t a = 0; a < arms.size(); ++a)
    for (const std::vector<double>& s : arms[a]) draw[a].push_back(&s);
  SeedEstimate out;
  out.value = statistic(draw);
  // The generator's raw output modulo the seed count, not a std distribution: the same
  // draws from every standard library, so a report reproduces on any build.
  std::mt19937_64 rng(generator_seed);
  std::vector<double> values;
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t a = 0; a < arms.size(); ++a)
      for (std::size_t k = 0; k < arms[a].size(); ++k) draw[a][k] = &arms[a][rng() % arms[a].size()];
    const double v = statistic(draw);
    if (std::isfinite(v)) values.push_back(v);
  }
  if (values.size() * 2 < static_cast<std::size_t>(resamples)) {
    out.low = out.high = kNaN;
    return out;
  }
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) { return values[static_cast<std::size_t>(std::floor(q * static_cast<double>(values.size() - 1)))]; };
  out.low = at(0.025);
  out.high = at(0.975);
  return out;
}

std::optional<int> seeds_to_decide(double value, double low, double high, double edge, int n, bool student, int cap) {
  if (!(low <= edge && edge <= high)) return 0;
  const double distance = std::abs(value - edge);
  if (!(distance > 0.0) || n < 1) return std::nullopt;
  const double half = edge > value ? high - value : value - low;
  for (int more = n + 1; more <= cap; ++more) {
    const double scale = std::sqrt(static_cast<double>(n) / more) *
                         (student && n > 1 ? t_quantile_975(more - 1) / t_quantile_975(n - 1) : 1.0);
    if (half * scale < distance) return more;
  }
  return std::nullopt;
}

}  // namespace spa::analysis
