// What changed between two result sets (reports/change.hpp): a synthetic pair with a known
// effect is found, a null pair is found changed at about the interval's 5% rate, one seed
// cannot tell; a band that PASSed in A and FAILs in B sets the exit status.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/seed_statistics.hpp"
#include "reports/change.hpp"
#include "tests/reports/band_fixture.hpp"

namespace spa::reports {
namespace {

using analysis::MetricRow;

// u_mf of the original bed, seeds first_seed, first_seed + 1, ...
std::vector<MetricRow> umf_rows(const std::vector<double>& u, int first_seed = 1) {
  std::vector<MetricRow> rows;
  for (std::size_t k = 0; k < u.size(); ++k)
    rows.push_back({.scenario = "group_d_dry", .m = 1, .seed = first_seed + static_cast<int>(k), .name = "u_mf", .units = "m/s",
                    .value = u[k]});
  return rows;
}

TEST(Change, AKnownEffectIsFoundAndANullOneAtTheIntervalsRate) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> u(0.65, 0.01);
  const int trials = 1000;
  int false_changes = 0, found = 0;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> a{u(rng), u(rng), u(rng)}, same{u(rng), u(rng), u(rng)};
    const std::vector<double> moved{u(rng) + 0.04, u(rng) + 0.04, u(rng) + 0.04};
    // Other seeds on B's side: unpaired, Welch's.
    false_changes += metric_changes(umf_rows(a), umf_rows(same, 4)).front().change == Change::changed;
    found += metric_changes(umf_rows(a), umf_rows(moved, 4)).front().change == Change::changed;
  }
  // Welch's interval with its degrees of freedom rounded down errs wide: at most 5% and not
  // far below it (measured: 2.3%); an effect of 4 seed sd, 3 seeds a side, is found in most
  // (measured: 84%; the detectable change at 80% power is (2.78 + 0.84) · 0.0082 = 3 sd).
  EXPECT_LE(false_changes, 0.05 * trials);
  EXPECT_GE(false_changes, 0.01 * trials);
  EXPECT_GE(found, 0.75 * trials);
}

// The same seeds on both sides pour the same beds: a model change that moves every bed by
// the same 0.01 m/s is found from the pairs, where the seeds' own scatter (0.02) would hide
// it from an unpaired test; a null pair is found changed at Student's 5% rate.
TEST(Change, TheSameSeedsArePairedSeedBySeed) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> bed(0.65, 0.02), model(0.0, 0.002);
  int found = 0, unpaired_found = 0, false_changes = 0;
  const int trials = 1000;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> a{bed(rng), bed(rng), bed(rng)};
    std::vector<double> b = a, same = a;
    for (double& x : b) x += 0.01 + model(rng);
    for (double& x : same) x += model(rng);
    const QuantityChange c = metric_changes(umf_rows(a), umf_rows(b)).front();
    EXPECT_TRUE(c.paired);
    found += c.change == Change::changed;
    unpaired_found += metric_changes(umf_rows(a), umf_rows(b, 4)).front().change == Change::changed;
    false_changes += metric_changes(umf_rows(a), umf_rows(same)).front().change == Change::changed;
  }
  EXPECT_GT(found, 0.95 * trials);
  EXPECT_LT(unpaired_found, 0.30 * trials);
  EXPECT_LE(false_changes, 0.065 * trials);
  EXPECT_NE(change_text(metric_changes(umf_rows({1.0, 2.0}), umf_rows({1.5, 2.0})).front()).find("(paired by seed)"),
            std::string::npos);
}

TEST(Change, ByHandAndWhenOneSeedCannotTell) {
  const QuantityChange c = metric_changes(umf_rows({1.0, 2.0, 3.0}), umf_rows({4.0, 5.0, 6.0}, 4)).front();
  EXPECT_FALSE(c.paired);
  EXPECT_NEAR(c.diff, 3.0, 1e-12);
  const double half = analysis::t_quantile_975(4) * std::sqrt(2.0 / 3.0);
  EXPECT_NEAR(c.high - c.diff, half, 1e-12);
  EXPECT_EQ(c.change, Change::changed);
  EXPECT_NEAR(c.detectable, (analysis::t_quantile_975(4) + 0.8416) * std::sqrt(2.0 / 3.0), 1e-9);
  const QuantityChange none = metric_changes(umf_rows({1.0, 2.0, 3.0}), umf_rows({1.5, 2.5, 2.0}, 4)).front();
  EXPECT_EQ(none.change, Change::not_detected);
  EXPECT_NE(change_text(none).find("no change detected (smallest change these seeds would detect: ±"), std::string::npos)
      << change_text(none);
  const QuantityChange one = metric_changes(umf_rows({1.0}), umf_rows({1.5, 2.5, 2.0}, 4)).front();
  EXPECT_EQ(one.change, Change::cannot_tell);
  EXPECT_NE(change_text(one).find("cannot tell: fewer than 2 seeds with a value on a side (A 1, B 3)"), std::string::npos)
      << change_text(one);
  // A metric only one set has: cannot tell, never dropped.
  std::vector<MetricRow> other = umf_rows({1.0, 2.0});
  for (MetricRow& r : other) r.name = "eps_mf";
  EXPECT_EQ(metric_changes(umf_rows({1.0, 2.0}), other).size(), 2u);
}

Verdict verdict(Status s, std::vector<double> samples) {
  Verdict v;
  v.band = testing::interval(-0.1, 0.1);
  v.m = 3;
  v.status = s;
  v.samples = samples;
  for (std::size_t k = 0; k < samples.size(); ++k) v.seeds.push_back(static_cast<int>(k) + 1);
  return v;
}

TEST(Change, ABandThatLosesItsPassSetsTheExitStatus) {
  const std::vector<Verdict> a{verdict(Status::pass, {0.01, 0.02, 0.03}), verdict(Status::pass, {0.0, 0.01, 0.02})};
  std::vector<Verdict> b{verdict(Status::pass, {0.01, 0.03, 0.02}), verdict(Status::fail, {0.2, 0.21, 0.22})};
  std::vector<BandChange> c = band_changes(a, b);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FALSE(c[0].lost_pass);
  EXPECT_EQ(c[0].value.change, Change::not_detected);
  EXPECT_TRUE(c[1].lost_pass);
  EXPECT_EQ(c[1].value.change, Change::changed);
  EXPECT_NEAR(c[1].value.diff, 0.2, 1e-12);
  EXPECT_EQ(compare_exit_status(c), 1);
  b[1].status = Status::inconclusive;
  EXPECT_EQ(compare_exit_status(band_changes(a, b)), 0) << "PASS to INCONCLUSIVE is not a lost PASS";
  b[1].arm = SpaMode::naive;
  b[1].status = Status::fail;
  std::vector<Verdict> a_control = a;
  a_control[1].arm = SpaMode::naive;
  EXPECT_EQ(compare_exit_status(band_changes(a_control, b)), 0) << "a control's verdicts never gate";

  // Values measured on every seed at once: their intervals, as independent estimates.
  Verdict pa = verdict(Status::pass, {}), pb = verdict(Status::pass, {});
  pa.across_seeds = pb.across_seeds = true;
  pa.value = 0.02, pa.ci_low = 0.0, pa.ci_high = 0.04;
  pb.value = 0.05, pb.ci_low = 0.02, pb.ci_high = 0.08;
  const QuantityChange pooled = band_changes({pa}, {pb}).front().value;
  EXPECT_NEAR(pooled.diff, 0.03, 1e-12);
  EXPECT_NEAR(pooled.high - pooled.diff, std::hypot(0.02, 0.03), 1e-12);
  EXPECT_EQ(pooled.change, Change::not_detected);
  pb.ci_low = pb.ci_high = std::nan("");  // a p-value
  EXPECT_EQ(band_changes({pa}, {pb}).front().value.change, Change::cannot_tell);
}

}  // namespace
}  // namespace spa::reports
