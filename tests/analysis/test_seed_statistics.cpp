// Statistics across seeds (analysis/seed_statistics.hpp): hand values of Welch's interval and
// of the power estimate; on synthetic seeds with a known truth, that the intervals cover it
// at about their stated rate, that the clustered KS test holds its 5% level where bubbles of
// one seed are correlated (the naive pooled test does not) and still finds a real difference;
// the bootstrap reproduces.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/metrics.hpp"
#include "analysis/seed_statistics.hpp"

namespace spa::analysis {
namespace {

TEST(SeedStatistics, StudentQuantiles) {
  EXPECT_DOUBLE_EQ(t_quantile_975(1), 12.706);
  EXPECT_DOUBLE_EQ(t_quantile_975(10), 2.228);
  EXPECT_NEAR(t_quantile_975(60), 2.000, 0.002);
  EXPECT_NEAR(t_quantile_975(100000), 1.960, 0.001);
  EXPECT_TRUE(std::isnan(t_quantile_975(0)));
}

TEST(SeedStatistics, UnpairedRelativeByHand) {
  // x̄ = 1.1, ȳ = 1.0, s_x² = s_y² = 0.01: var r = (0.01/3 + 1.21 · 0.01/3) / 1 = 0.007367;
  // equal parts' weights a = 0.003333, b = 0.004033: dof = (a + b)² / ((a² + b²) / 2) = 3.96 -> 3.
  const std::optional<SeedEstimate> e = unpaired_relative({1.0, 1.1, 1.2}, {0.9, 1.0, 1.1});
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->value, 0.1, 1e-12);
  EXPECT_NEAR(e->dof, 3.96, 0.01);
  const double half = t_quantile_975(3) * std::sqrt(0.01 / 3 + 1.21 * 0.01 / 3);
  EXPECT_NEAR(e->low, 0.1 - half, 1e-9);
  EXPECT_NEAR(e->high, 0.1 + half, 1e-9);
  EXPECT_FALSE(unpaired_relative({1.0}, {1.0, 1.1})) << "one seed a side has no spread";
  const std::optional<SeedEstimate> d = unpaired_difference({3.0, 4.0, 5.0}, {1.0, 2.0, 3.0});
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->value, 2.0, 1e-12);
  EXPECT_NEAR(d->dof, 4.0, 1e-12);
  EXPECT_NEAR(d->high - d->value, t_quantile_975(4) * std::sqrt(2.0 / 3.0), 1e-12);
}

// 2000 synthetic studies of 3 seeds a side with no effect: the 95% interval of the relative
// error covers 0 in 93-99% of them (Welch's floor of the degrees of freedom errs wide).
TEST(SeedStatistics, UnpairedIntervalCoversTheTruth) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> u(1.0, 0.05);
  int covered = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> x{u(rng), u(rng), u(rng)}, y{u(rng), u(rng), u(rng)};
    const SeedEstimate e = *unpaired_relative(x, y);
    covered += e.low <= 0.0 && 0.0 <= e.high;
  }
  EXPECT_GE(covered, 0.93 * trials);
  EXPECT_LE(covered, 0.99 * trials);
}

// Seeds whose bubbles share a seed-level offset (a bed's own mean size), 60 bubbles a seed.
SeedSamples clustered_seeds(std::mt19937_64& rng, int seeds, double shift) {
  std::normal_distribution<double> bed(0.0, 0.3), bubble(0.0, 1.0);
  SeedSamples out(seeds);
  for (std::vector<double>& s : out) {
    const double offset = bed(rng);
    for (int k = 0; k < 60; ++k) s.push_back(shift + offset + bubble(rng));
  }
  return out;
}

std::vector<double> pooled(const SeedSamples& s) {
  std::vector<double> out;
  for (const auto& v : s) out.insert(out.end(), v.begin(), v.end());
  return out;
}

// With an intraclass correlation of 0.08 and 60 bubbles a seed (design effect about 5.8), the
// pooled KS test rejects a true "same distribution" in far more than 5% of 400 studies; the
// clustered one stays near its level (below 10%: DEFF estimated from 3 seeds a side is
// noisy) and still rejects a shift of one bubble sd in most of them (the seeds' offsets, sd
// 0.3, leave 3 seeds a side a power of about 3 in 4 there).
TEST(SeedStatistics, ClusteredKsHoldsItsLevelWhereNaiveKsDoesNot) {
  std::mt19937_64 rng(11);
  int naive = 0, clustered = 0, found = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    const SeedSamples a = clustered_seeds(rng, 3, 0.0), b = clustered_seeds(rng, 3, 0.0);
    naive += ks_p_value(pooled(a), pooled(b)) < 0.05;
    const ClusteredKs c = *clustered_ks_p(a, b);
    clustered += c.p < 0.05;
    EXPECT_GE(c.design_effect, 1.0);
    found += clustered_ks_p(a, clustered_seeds(rng, 3, 1.0))->p < 0.05;
  }
  EXPECT_GT(naive, 0.25 * trials) << "the pooled test treats 360 correlated bubbles as independent";
  EXPECT_LT(clustered, 0.10 * trials);
  EXPECT_GT(found, 0.65 * trials) << "measured: 75% (seed 11)";
  EXPECT_FALSE(clustered_ks_p({{1.0, 2.0}}, {{1.0}, {2.0}})) << "one seed: no spread of seeds";
}

// A bubble seen in several snapshots is one bubble: the caller's cap on n_e (the tracks')
// binds where the seeds' spread does not show the repetition, and the p-value grows with it.
TEST(SeedStatistics, TheTracksCapTheEffectiveSize) {
  std::mt19937_64 rng(5);
  const SeedSamples a = clustered_seeds(rng, 3, 0.0), b = clustered_seeds(rng, 3, 0.5);
  const ClusteredKs free = *clustered_ks_p(a, b), capped = *clustered_ks_p(a, b, 20.0);
  EXPECT_DOUBLE_EQ(capped.n_e_eff, std::min(20.0, free.n_e_eff));
  EXPECT_EQ(capped.D, free.D);
  if (free.n_e_eff > 20.0) EXPECT_GT(capped.p, free.p);
}

TEST(SeedStatistics, DesignEffectIsOneForIndependentSeedsAndTheSeedSizeForIdenticalBubbles) {
  // Every bubble of a seed alike, the seeds apart: each seed is one draw, DEFF = its size.
  const SeedSamples alike{{1.0, 1.0, 1.0, 1.0}, {2.0, 2.0, 2.0, 2.0}}, alike_too{{1.5, 1.5, 1.5, 1.5}, {3.0, 3.0, 3.0, 3.0}};
  EXPECT_NEAR(clustered_ks_p(alike, alike_too)->design_effect, 4.0, 1e-12);
  // No spread between seeds beyond the bubbles': DEFF = 1.
  const SeedSamples mixed{{1.0, 2.0, 3.0, 4.0}, {4.0, 3.0, 2.0, 1.0}};
  EXPECT_NEAR(clustered_ks_p(mixed, mixed)->design_effect, 1.0, 1e-12);
}

TEST(SeedStatistics, BootstrapOverSeedsReproducesAndBracketsTheStatistic) {
  std::mt19937_64 rng(3);
  const std::vector<SeedSamples> arms{clustered_seeds(rng, 4, 0.0)};
  const auto mean = [](const ArmDraw& d) {
    double s = 0.0;
    std::size_t n = 0;
    for (const std::vector<double>* v : d[0]) s += std::accumulate(v->begin(), v->end(), 0.0), n += v->size();
    return s / static_cast<double>(n);
  };
  const SeedEstimate a = seed_bootstrap(arms, mean), b = seed_bootstrap(arms, mean);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LE(a.low, a.value);
  EXPECT_GE(a.high, a.value);
  EXPECT_GT(a.high - a.low, 0.1) << "the seeds' offsets (sd 0.3) set the width, not the 240 bubbles (sd 0.065)";
  const SeedEstimate none = seed_bootstrap(arms, [](const ArmDraw&) { return std::nan(""); });
  EXPECT_TRUE(std::isnan(none.low));
}

TEST(SeedStatistics, SeedsToDecideByHand) {
  // Half-width 0.05 at 3 seeds, 0.05 from the edge: 4 seeds bring it to 0.0433 (no t), or
  // with Student's t 0.05 · sqrt(3/4) · 3.182/4.303 = 0.032.
  EXPECT_EQ(seeds_to_decide(0.05, 0.0, 0.1, 0.1, 3, false), 4);
  EXPECT_EQ(seeds_to_decide(0.05, 0.0, 0.1, 0.1, 3, true), 4);
  // Half-width 0.11, 0.05 away: 0.11 sqrt(3/n) < 0.05 needs n > 14.5 without t.
  EXPECT_EQ(seeds_to_decide(0.05, -0.06, 0.16, 0.1, 3, false), 15);
  EXPECT_EQ(seeds_to_decide(0.1, 0.0, 0.2, 0.1, 3, false), std::nullopt) << "on the edge";
  EXPECT_EQ(seeds_to_decide(0.05, 0.0, 0.08, 0.1, 3, false), 0) << "the interval is on one side already";
  EXPECT_EQ(seeds_to_decide(0.05, -10.0, 10.0, 0.1, 3, false, 50), std::nullopt) << "beyond the cap";
}

}  // namespace
}  // namespace spa::analysis
