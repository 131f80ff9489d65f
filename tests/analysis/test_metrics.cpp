// Comparison metrics against hand-computed distances: W1 and KS from the step functions
// drawn by hand, the mean relative error of a series against 1.1× itself on another grid.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/metrics.hpp"
#include "solver/params.hpp"

namespace spa::analysis {
namespace {

using V = std::vector<double>;

TEST(RelativeError, HandValues) {
  EXPECT_NEAR(relative_error(1.1, 1.0), 0.1, 1e-15);
  EXPECT_NEAR(relative_error(-3.0, -4.0), -0.25, 1e-15);  // (−3 + 4)/(−4)
  EXPECT_THROW(relative_error(1.0, 0.0), ParameterError);
  EXPECT_THROW(relative_error(NAN, 1.0), ParameterError);
}

// Issue 32: the errors a user reads name the quantity, not the function.
TEST(RelativeError, ErrorsSayWhatIsWrongWithoutInternalNames) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string zero = message([] { relative_error(1.0, 0.0); });
  EXPECT_EQ(zero.find("relative error: the reference value is 0"), 0u) << zero;
  const std::string series = message([] { mean_relative_error(V{0.0, 1.0}, V{1.0, 1.0}, V{5.0, 6.0}, V{1.0, 1.0}); });
  EXPECT_EQ(series.find("mean relative error: no reference sample"), 0u) << series;
  const std::string empty = message([] { mean_relative_error(V{}, V{}, V{0.0}, V{1.0}); });
  EXPECT_EQ(empty.find("mean relative error: the compared series is empty"), 0u) << empty;
}

TEST(Wasserstein1, TwoPointSamples) {
  // F_a = 1/2 on [0,1), F_b = 1/2 on [1,2): |F_a − F_b| = 1/2 over a length 2.
  EXPECT_NEAR(wasserstein1(V{0, 1}, V{1, 2}), 1.0, 1e-15);
  // F_a = 1 from 0, F_b = 1/2 on [0,2): 1/2 · 2.
  EXPECT_NEAR(wasserstein1(V{0}, V{0, 2}), 1.0, 1e-15);
}

TEST(Wasserstein1, SelfIsZeroAndShiftIsTheShift) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> d(-4.0, 0.4);  // bubble-diameter-like, m
  V a(500);
  for (auto& x : a) x = d(rng);
  EXPECT_EQ(wasserstein1(a, a), 0.0);
  EXPECT_EQ(ks_statistic(a, a), 0.0);
  const double c = 0.003;
  V b = a;
  for (auto& x : b) x += c;
  EXPECT_NEAR(wasserstein1(a, b), c, 1e-12);
  EXPECT_NEAR(wasserstein1(b, a), c, 1e-12);
  const double big = 1.0;  // larger than the spread of a: disjoint supports
  V far = a;
  for (auto& x : far) x += big;
  EXPECT_NEAR(wasserstein1(a, far), big, 1e-12);
  EXPECT_DOUBLE_EQ(ks_statistic(a, far), 1.0);
}

TEST(Wasserstein1, EqualSizesMatchSortedPairing) {
  // For n = m, W1 = (1/n) Σ |a_(i) − b_(i)| with both samples sorted.
  std::mt19937 rng(11);
  std::normal_distribution<double> d(0.3, 0.1);
  V a(200), b(200);
  for (auto& x : a) x = d(rng);
  for (auto& x : b) x = 1.2 * d(rng);
  V sa = a, sb = b;
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  double expected = 0.0;
  for (std::size_t i = 0; i < sa.size(); ++i) expected += std::abs(sa[i] - sb[i]);
  expected /= static_cast<double>(sa.size());
  EXPECT_NEAR(wasserstein1(a, b), expected, 1e-12);
}

TEST(KsStatistic, HandValues) {
  // After 2: F_a = 1/2, F_b = 0; after 3: 3/4 vs 1/4; after 4: 1 vs 1/2.
  EXPECT_DOUBLE_EQ(ks_statistic(V{1, 2, 3, 4}, V{3, 4, 5, 6}), 0.5);
  EXPECT_DOUBLE_EQ(ks_statistic(V{4, 3, 2, 1}, V{6, 5, 4, 3}), 0.5);  // order does not matter
  // Ties across samples: a = {1,1,2}, b = {1,2,2}; after 1: 2/3 vs 1/3.
  EXPECT_NEAR(ks_statistic(V{1, 1, 2}, V{1, 2, 2}), 1.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(ks_statistic(V{0, 1}, V{2, 3}), 1.0);
}

TEST(SampleMetrics, EmptyOrNanInputIsAnError) {
  EXPECT_THROW(wasserstein1(V{}, V{1}), ParameterError);
  EXPECT_THROW(wasserstein1(V{1}, V{}), ParameterError);
  EXPECT_THROW(ks_statistic(V{}, V{1}), ParameterError);
  EXPECT_THROW(wasserstein1(V{1, NAN}, V{1}), ParameterError);
  try {
    ks_statistic(V{1}, V{});
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

// The Kolmogorov distribution's tabulated critical values: Q(1.2238) = 0.10, Q(1.3581) =
// 0.05, Q(1.6276) = 0.01 (e.g. Smirnov 1948's table).
TEST(KsTest, KolmogorovDistributionAtItsCriticalValues) {
  EXPECT_NEAR(kolmogorov_q(1.2238), 0.10, 2e-4);
  EXPECT_NEAR(kolmogorov_q(1.3581), 0.05, 2e-4);
  EXPECT_NEAR(kolmogorov_q(1.6276), 0.01, 2e-4);
  EXPECT_DOUBLE_EQ(kolmogorov_q(0.0), 1.0);
  EXPECT_LT(kolmogorov_q(3.0), 1e-6);
}

// Samples from one distribution are not rejected; a shift of half the spread with 200 values
// each is; identical samples give p = 1.
TEST(KsTest, RejectsAShiftAndNotTheSameDistribution) {
  std::vector<double> a, b, shifted;
  for (int k = 0; k < 200; ++k) {
    a.push_back((k + 0.25) / 200.0);  // two interleaved grids on [0, 1]
    b.push_back((k + 0.75) / 200.0);
    shifted.push_back((k + 0.5) / 200.0 + 0.15);
  }
  EXPECT_GT(ks_p_value(a, b), 0.99);
  EXPECT_DOUBLE_EQ(ks_p_value(a, a), 1.0);
  EXPECT_LT(ks_p_value(a, shifted), 0.05);
  // The shift is 0.15125 = 30.25 grid steps, so D = 31/200 = 0.155; with n_e = 100,
  // λ = (10 + 0.12 + 0.011) 0.155 = 1.5703.
  EXPECT_DOUBLE_EQ(ks_statistic(a, shifted), 0.155);
  EXPECT_NEAR(ks_p_value(a, shifted), kolmogorov_q(1.5703), 1e-4);
}

TEST(CountRatio, Values) {
  EXPECT_DOUBLE_EQ(count_ratio(30, 40), 0.75);
  EXPECT_DOUBLE_EQ(count_ratio(0, 4), 0.0);
  EXPECT_THROW(count_ratio(3, 0), ParameterError);
}

TEST(MeanRelativeError, SameGrid) {
  V t{0, 1, 2, 3}, r{1, 2, 4, 8}, a;
  for (double x : r) a.push_back(1.1 * x);
  EXPECT_NEAR(mean_relative_error(t, a, t, r), 0.1, 1e-14);
}

TEST(MeanRelativeError, InterpolatesOntoTheReferenceGridInTheOverlap) {
  // Reference r(t) = 2 + 3t at t = 0, 0.1, …, 2 s; test a(t) = 1.1 r(t) on an offset,
  // coarser grid covering [0.05, 1.45] s. a is linear, so interpolating it is exact and
  // every reference sample in the overlap has |a − r|/|r| = 0.1. The reference samples
  // outside the overlap carry a wrong value that must be ignored.
  V t_r, r;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i;
    t_r.push_back(t);
    r.push_back(t > 1.45 || t < 0.05 ? 1e6 : 2.0 + 3.0 * t);
  }
  V t_a, a;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.05 + 0.07 * i;
    t_a.push_back(t);
    a.push_back(1.1 * (2.0 + 3.0 * t));
  }
  EXPECT_NEAR(mean_relative_error(t_a, a, t_r, r), 0.1, 1e-12);
}

TEST(MeanRelativeError, InterpolationBetweenSamplesByHand) {
  // a = 0 at 0 s, 2 at 2 s; reference 1 at 1 s and 0.5 at 2 s:
  //   t = 1: a = 1, |1 − 1|/1 = 0;  t = 2: |2 − 0.5|/0.5 = 3;  mean = 1.5.
  EXPECT_NEAR(mean_relative_error(V{0, 2}, V{0, 2}, V{1, 2}, V{1, 0.5}), 1.5, 1e-15);
}

TEST(MeanRelativeError, Errors) {
  EXPECT_THROW(mean_relative_error(V{}, V{}, V{0}, V{1}), ParameterError);
  EXPECT_THROW(mean_relative_error(V{0, 1}, V{1}, V{0}, V{1}), ParameterError);       // length
  EXPECT_THROW(mean_relative_error(V{0, 0}, V{1, 1}, V{0}, V{1}), ParameterError);    // not increasing
  EXPECT_THROW(mean_relative_error(V{0, 1}, V{1, 1}, V{2, 3}, V{1, 1}), ParameterError);  // no overlap
  EXPECT_THROW(mean_relative_error(V{0, 1}, V{1, 1}, V{0, 1}, V{1, 0}), ParameterError);  // ref = 0
}

}  // namespace
}  // namespace spa::analysis
