// The stepped defluidization's hold rule (analysis/holds.hpp) on signals whose answer is
// known: a bed relaxing exponentially is unsteady until its drift over the last half falls
// below the rule, a bubbling bed's scatter hides no drift, a hold's dP is the mean of its
// steady half only; and holds.csv reads back what was written.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "analysis/holds.hpp"
#include "analysis/run_record.hpp"
#include "solver/params.hpp"

namespace spa::analysis {
namespace {

constexpr double kWeight = 100.0;  // Pa: the rule's floor is max_drift of it, 0.5 Pa by default
constexpr double kDt = 1e-3;       // s between samples

// dP(t) sampled every kDt over [0, length] at one u0.
template <class F>
std::vector<UmfSample> hold(double length, F dP) {
  std::vector<UmfSample> s;
  for (int k = 0; k * kDt <= length + 1e-12; ++k) s.push_back({k * kDt, 0.5, dP(k * kDt)});
  return s;
}

TEST(Holds, ARelaxingBedIsSteadyOnceItsLastHalfDriftsLessThanTheRule) {
  // dP = 50 + 20 exp(-t / tau), no scatter. Over the last half of a hold of length L the
  // signal falls by 20 (exp(-L/2tau) - exp(-L/tau)): 4.8 Pa at L = tau, 0.13 Pa at 10 tau.
  const double tau = 0.05;
  const auto relax = [&](double t) { return 50.0 + 20.0 * std::exp(-t / tau); };
  const HoldRule rule{};
  const Hold early = summarize_hold(hold(tau, relax), 0.0, kWeight, rule);
  EXPECT_FALSE(early.steady);
  EXPECT_NEAR(early.drift, 20.0 * (std::exp(-0.5) - std::exp(-1.0)), 0.15 * 4.8) << "the fitted line's drift";
  const Hold late = summarize_hold(hold(10 * tau, relax), 0.0, kWeight, rule);
  EXPECT_TRUE(late.steady) << "drift " << late.drift << " Pa";
  EXPECT_NEAR(late.dP, 50.0, 0.1) << "the mean of the settled half";
  EXPECT_NEAR(late.t_steady, 5 * tau, 1e-12);
  EXPECT_EQ(late.n, 251u) << "samples from 5 tau to 10 tau";
}

TEST(Holds, ScatterHidesNoDriftAndADriftAboveBothLimitsIsUnsteady) {
  // A bubbling bed: a +-3 Pa square wave of period 20 ms (rms 3 Pa) about 80 Pa.
  const auto bubbling = [](double t) { return 80.0 + (std::fmod(t, 0.02) < 0.01 ? 3.0 : -3.0); };
  const HoldRule rule{};
  const Hold flat = summarize_hold(hold(0.4, bubbling), 0.0, kWeight, rule);
  EXPECT_TRUE(flat.steady);
  EXPECT_NEAR(flat.dP, 80.0, 0.1);
  EXPECT_NEAR(flat.dP_rms, 3.0, 0.05);
  // The same with a trend of 2 Pa over the steady half (10 Pa/s over 0.2 s): inside the
  // scatter, steady; of 8 Pa: outside the scatter and the 0.5 Pa floor, unsteady.
  const Hold within = summarize_hold(hold(0.4, [&](double t) { return bubbling(t) + 10.0 * t; }), 0.0, kWeight, rule);
  EXPECT_TRUE(within.steady) << "drift " << within.drift << " Pa, rms " << within.dP_rms << " Pa";
  const Hold beyond = summarize_hold(hold(0.4, [&](double t) { return bubbling(t) + 40.0 * t; }), 0.0, kWeight, rule);
  EXPECT_FALSE(beyond.steady) << "drift " << beyond.drift << " Pa, rms " << beyond.dP_rms << " Pa";
  EXPECT_NEAR(beyond.drift, 8.0, 1.0) << "the square wave's phase biases the fitted slope a little";
}

TEST(Holds, TheDPOfAHoldIsTheMeanOfItsSteadyHalfOnly) {
  // The bed takes back its weight in the first half (dP 60 Pa), then reads 40 Pa.
  const Hold h = summarize_hold(hold(0.2, [](double t) { return t < 0.09 ? 60.0 : 40.0; }), 0.0, kWeight, HoldRule{});
  EXPECT_DOUBLE_EQ(h.dP, 40.0);
  EXPECT_TRUE(h.steady);
}

TEST(Holds, AHoldEndsSteadyAfterTOrAtItsLimit) {
  const HoldRule rule{.hold = 0.1, .hold_limit = 3.0};
  const auto ends = [&](double length, bool steady) {
    return hold_ends({.t_start = 1.0, .t_end = 1.0 + length, .steady = steady}, rule);
  };
  EXPECT_FALSE(ends(0.05, true)) << "steady, but shorter than T";
  EXPECT_TRUE(ends(0.1, true));
  EXPECT_FALSE(ends(0.29, false));
  EXPECT_TRUE(ends(0.3, false)) << "at 3 T it ends, flagged unsteady";
}

TEST(Holds, BadSamplesAndRulesAreRefused) {
  const HoldRule rule{};
  EXPECT_THROW(summarize_hold({}, 0.0, kWeight, rule), ParameterError);
  std::vector<UmfSample> mixed = hold(0.01, [](double) { return 1.0; });
  mixed.back().u0 = 0.4;
  EXPECT_THROW(summarize_hold(mixed, 0.0, kWeight, rule), ParameterError);
  std::vector<UmfSample> backwards = hold(0.01, [](double) { return 1.0; });
  std::swap(backwards.front(), backwards.back());
  EXPECT_THROW(summarize_hold(backwards, 0.0, kWeight, rule), ParameterError);
  EXPECT_THROW((HoldRule{.hold = 0.0}.validate()), ParameterError);
  EXPECT_THROW((HoldRule{.hold_limit = 0.5}.validate()), ParameterError);
  EXPECT_THROW((HoldRule{.max_drift = 0.0}.validate()), ParameterError);
}

TEST(Holds, HoldsCsvReadsBackAndGivesOnePointPerHoldByU0) {
  const std::vector<Hold> holds{
      {.u0 = 0.9, .t_start = 1.0, .t_end = 1.2, .t_steady = 1.1, .n = 100, .dP = 95.5, .dP_rms = 3.25, .drift = 0.5, .steady = true},
      {.u0 = 0.5, .t_start = 1.2, .t_end = 1.6, .t_steady = 1.4, .n = 200, .dP = 51.0, .dP_rms = 0.01, .drift = 0.75, .steady = false}};
  const std::filesystem::path f = std::filesystem::temp_directory_path() / ("spa_holds_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(f) << holds_csv(holds);
  const std::vector<Hold> back = read_holds(f.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].u0, 0.5);
  EXPECT_EQ(back[1].n, 200u);
  EXPECT_EQ(back[1].dP, 51.0);
  EXPECT_FALSE(back[1].steady);
  EXPECT_TRUE(back[0].steady);
  EXPECT_EQ(back[0].t_steady, 1.1);
  const std::vector<UmfSample> pts = hold_points(back);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].u0, 0.5) << "sorted by u0";
  EXPECT_EQ(pts[0].dP, 51.0);
  EXPECT_EQ(pts[1].t, 1.2) << "each at the end of its hold";
  std::ofstream(f) << "u0,dP\n0.5,1\n";
  EXPECT_THROW(read_holds(f.string()), std::runtime_error) << "no t_start column";
  std::ofstream(f) << holds_csv({});
  EXPECT_THROW(read_holds(f.string()), ParameterError) << "no holds";
  std::filesystem::remove(f);
}

}  // namespace
}  // namespace spa::analysis
