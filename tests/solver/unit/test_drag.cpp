// The drag laws as pure functions, against hand-computed values, their limits (fixed bed,
// single sphere, Stokes) and the registry. Air throughout: μ_f = 1.75e-5 Pa s,
// ρ_f = 1.15 kg/m^3.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <string_view>

#include "solver/drag/di_felice.hpp"
#include "solver/drag/drag_model.hpp"
#include "solver/drag/ergun_wen_yu.hpp"
#include "solver/params.hpp"

namespace spa::drag {
namespace {

constexpr double kMu = 1.75e-5;  // Pa s
constexpr double kRho = 1.15;    // kg/m^3

// Every registered law must have its own tests in this file; add its name here when you
// add them. Registry.EveryModelIsCoveredByThisFile fails for a law missing from this set.
const std::set<std::string_view> kTestedModels = {"ergun_wen_yu", "di_felice"};

DragInput air(double eps, double d_p, double slip) {
  return {.eps = eps, .d_p = d_p, .mu_f = kMu, .rho_f = kRho, .slip = slip};
}

void expect_rel(double actual, double expected, double rel) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "relative tolerance " << rel;
}

// Per-particle drag magnitude F = β V_p |u − v| / (1 − ε), N.
double particle_force(double beta, const DragInput& in) {
  const double v_p = std::numbers::pi * in.d_p * in.d_p * in.d_p / 6.0;
  return beta * v_p * in.slip / (1.0 - in.eps);
}

TEST(ErgunWenYu, ErgunBranchMatchesHandValue) {
  // ε = 0.45, d = 1 mm, w = 0.5 m/s:
  //   (1−ε)/(ε d²)          = 0.55 / (0.45 · 1e-6)          = 1.2222222e6 m^-2
  //   150 (1−ε) μ           = 150 · 0.55 · 1.75e-5         = 1.44375e-3
  //   1.75 ρ d ε w          = 1.75 · 1.15 · 1e-3 · 0.45 · 0.5 = 4.528125e-4
  //   β = 1.2222222e6 · (1.44375e-3 + 4.528125e-4) = 1.2222222e6 · 1.8965625e-3
  //     = 2318.0208 kg m^-3 s^-1
  expect_rel(ErgunWenYu::beta(air(0.45, 1e-3, 0.5)), 2318.0208, 1e-7);
}

TEST(ErgunWenYu, WenYuBranchSchillerNaumannRange) {
  // ε = 0.9, d = 1 mm, w = 0.5 m/s:
  //   Re = 0.9 · 1.15 · 0.5 · 1e-3 / 1.75e-5 = 29.571429
  //   Re^0.687 = 10.244465;  C_D = 24/29.571429 · (1 + 0.15 · 10.244465)
  //            = 0.8115942 · 2.5366697 = 2.0587464
  //   ε^-1.7 = 0.9^-1.7 = 1.1961558
  //   β = 0.75 · 2.0587464 · 1.15 · 0.5 · 0.1 · 1.1961558 / 1e-3 = 106.19882
  expect_rel(ErgunWenYu::beta(air(0.9, 1e-3, 0.5)), 106.19882, 1e-6);
}

TEST(ErgunWenYu, WenYuBranchAboveRe1000UsesConstantCd) {
  // ε = 0.9, d = 5 mm, w = 5 m/s:
  //   Re = 0.9 · 1.15 · 5 · 5e-3 / 1.75e-5 = 1478.57 > 1000, so C_D = 0.43
  //   β = 0.75 · 0.43 · 1.15 · 5 · 0.1 · 1.1961558 / 5e-3 = 44.362428
  expect_rel(ErgunWenYu::beta(air(0.9, 5e-3, 5.0)), 44.362428, 1e-6);
}

TEST(ErgunWenYu, JumpAtTheSwitchVoidage) {
  // d = 1 mm, w = 1 m/s.
  // Ergun at ε = 0.8 (reached from below; the 1e-12 shift changes β by ~1e-9 relative):
  //   (1−ε)/(ε d²) = 0.2 / 0.8e-6 = 2.5e5
  //   150 · 0.2 · 1.75e-5 = 5.25e-4;  1.75 · 1.15 · 1e-3 · 0.8 · 1 = 1.61e-3
  //   β = 2.5e5 · 2.135e-3 = 533.75
  // Wen & Yu at ε = 0.8:
  //   Re = 0.8 · 1.15 · 1 · 1e-3 / 1.75e-5 = 52.571429;  Re^0.687 = 15.210907
  //   C_D = 24/52.571429 · (1 + 0.15 · 15.210907) = 0.4565217 · 3.2816360 = 1.4981382
  //   ε^-1.7 = 0.8^-1.7 = 1.4613257
  //   β = 0.75 · 1.4981382 · 1.15 · 1 · 0.2 · 1.4613257 / 1e-3 = 377.64870
  // Ratio Ergun / Wen–Yu = 533.75 / 377.64870 = 1.41335.
  const double below = ErgunWenYu::beta(air(0.8 - 1e-12, 1e-3, 1.0));
  const double at = ErgunWenYu::beta(air(0.8, 1e-3, 1.0));
  expect_rel(below, 533.75, 1e-8);
  expect_rel(at, 377.64870, 1e-6);
  expect_rel(below / at, 1.41335, 1e-5);
}

TEST(ErgunWenYu, FixedBedReproducesErgunsCorrelation) {
  // With ε(−dp/dy) = β |u − v| in a fixed bed, −dp/dy = β w / ε must equal Ergun's
  // correlation in the superficial velocity U = ε w.
  for (double eps : {0.36, 0.45, 0.6, 0.79}) {
    for (double w : {0.0, 0.1, 1.0, 3.0}) {
      for (double d : {2e-4, 1e-3, 4e-3}) {
        const double u_sup = eps * w;
        const double e3 = eps * eps * eps;
        const double ergun = 150.0 * (1 - eps) * (1 - eps) * kMu * u_sup / (e3 * d * d) +
                             1.75 * (1 - eps) * kRho * u_sup * u_sup / (e3 * d);
        const double dpdy = ErgunWenYu::beta(air(eps, d, w)) * w / eps;
        EXPECT_NEAR(dpdy, ergun, 1e-12 * std::abs(ergun)) << "eps " << eps << " w " << w << " d " << d;
      }
    }
  }
}

TEST(ErgunWenYu, SingleSphereLimitIsSchillerNaumann) {
  // ε → 1: F = β V_p w/(1−ε) → ½ C_D ρ (π d²/4) w², C_D = 24/Re (1 + 0.15 Re^0.687), Re = ρ w d/μ.
  const double eps = 1.0 - 1e-9;
  for (double w : {0.01, 0.3, 2.0}) {
    const double d = 1e-3;
    const double re = kRho * w * d / kMu;  // 0.657, 19.7, 131.4: all below 1000
    const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    const double f_sphere = 0.5 * cd * kRho * std::numbers::pi * d * d / 4.0 * w * w;
    const DragInput in = air(eps, d, w);
    expect_rel(particle_force(ErgunWenYu::beta(in), in), f_sphere, 1e-6);
  }
}

TEST(ErgunWenYu, StokesLimitAtZeroSlip) {
  // w = 0 exactly (Re = 0): β must be finite, and F/w = β V_p/(1−ε) → 3π μ d as ε → 1.
  const double d = 1e-3;
  const DragInput in = air(1.0 - 1e-9, d, 0.0);
  const double beta = ErgunWenYu::beta(in);
  ASSERT_TRUE(std::isfinite(beta));
  ASSERT_GT(beta, 0.0);
  const double v_p = std::numbers::pi * d * d * d / 6.0;
  // 3π · 1.75e-5 · 1e-3 = 1.6493361e-7 N s/m
  expect_rel(beta * v_p / (1.0 - in.eps), 1.6493361e-7, 1e-6);
  // And at a voidage on the Wen–Yu side that is not 1: finite, positive, and continuous
  // with a tiny slip.
  const double b0 = ErgunWenYu::beta(air(0.9, d, 0.0));
  EXPECT_TRUE(std::isfinite(b0));
  expect_rel(ErgunWenYu::beta(air(0.9, d, 1e-12)), b0, 1e-6);
}

TEST(RelaxationTime, DenseBedIsErgunsViscousTermAndDiluteIsStokes) {
  const DragModel& law = find_drag_model("ergun_wen_yu");
  // Group A (Table 1 of the paper): d = 0.1 mm, rho_p = 800 kg/m^3, in a bed at eps = 0.45:
  // rho_p eps d² / (150 (1 − eps) μ_f) = 800 · 0.45 · 1e-8 / (150 · 0.55 · 1.75e-5) = 2.4935 ms.
  expect_rel(relaxation_time(law, 0.45, 1e-4, 800.0, kMu, kRho), 2.4935e-3, 1e-4);
  // Alone (eps → 1, Wen & Yu at Re = 0): Stokes' rho_p d² / (18 μ_f) = 25.397 ms.
  expect_rel(relaxation_time(law, 1.0 - 1e-9, 1e-4, 800.0, kMu, kRho), 2.5397e-2, 1e-4);
  EXPECT_THROW(relaxation_time(law, 0.45, 1e-4, 0.0, kMu, kRho), ParameterError);
  EXPECT_THROW(relaxation_time(law, 0.0, 1e-4, 800.0, kMu, kRho), ParameterError);
  EXPECT_THROW(relaxation_time(law, 1.0, 1e-4, 800.0, kMu, kRho), ParameterError);
}

TEST(StaticBedGradient, IsErgunsEquationOnTheDenseBranch) {
  const DragModel& law = find_drag_model("ergun_wen_yu");
  // Group D (d = 1 mm) at eps = 0.43, u0 = 0.5 m/s: (1 − ε) = 0.57, ε³ = 0.079507,
  //   viscous  150 · 1.75e-5 · 0.57² · 0.5 / (0.079507 · 1e-6) = 5363.44 Pa/m
  //   inertial 1.75 · 1.15 · 0.57 · 0.25 / (0.079507 · 1e-3)   = 3606.99 Pa/m
  expect_rel(static_bed_gradient(law, 0.43, 1e-3, kMu, kRho, 0.5), 5363.44 + 3606.99, 1e-5);
  EXPECT_EQ(static_bed_gradient(law, 0.43, 1e-3, kMu, kRho, 0.0), 0.0);
  EXPECT_THROW(static_bed_gradient(law, 0.43, 1e-3, kMu, kRho, -0.1), ParameterError);
}

TEST(DiFelice, MatchesHandValue) {
  // ε = 0.6, d = 1 mm, w = 0.5 m/s:
  //   Re = 0.6 · 1.15 · 0.5 · 1e-3 / 1.75e-5 = 19.714286;  √Re = 4.4400772
  //   C_D = (0.63 + 4.8/4.4400772)² = (0.63 + 1.0810623)² = 1.7110623² = 2.9277341
  //   log10 Re = 1.2947810;  1.5 − 1.2947810 = 0.2052190;  0.2052190²/2 = 0.0210574
  //   χ = 3.7 − 0.65 · exp(−0.0210574) = 3.7 − 0.65 · 0.9791628 = 3.0635442
  //   ε^(2−χ) = 0.6^(−1.0635442) = 1.7216543
  //   β = 0.75 · 2.9277341 · 1.15 · 0.5 · 0.4 · 1.7216543 / 1e-3 = 869.49420
  expect_rel(DiFelice::beta(air(0.6, 1e-3, 0.5)), 869.49420, 1e-6);
}

TEST(DiFelice, ExponentHasItsMinimumAtRe10To1point5) {
  EXPECT_NEAR(DiFelice::chi(std::pow(10.0, 1.5)), 3.05, 1e-14);
  // Far from the transition both limits are 3.7; Re = 0 is the w = 0 case.
  EXPECT_NEAR(DiFelice::chi(1e-8), 3.7, 1e-12);
  EXPECT_NEAR(DiFelice::chi(1e10), 3.7, 1e-12);
  EXPECT_EQ(DiFelice::chi(0.0), 3.7);
  // One decade from the minimum: χ = 3.7 − 0.65 e^(−1/2) = 3.7 − 0.65 · 0.6065307 = 3.3057551.
  EXPECT_NEAR(DiFelice::chi(std::pow(10.0, 0.5)), 3.3057551, 1e-7);
  EXPECT_NEAR(DiFelice::chi(std::pow(10.0, 2.5)), 3.3057551, 1e-7);
}

TEST(DiFelice, SingleSphereLimitIsDallavalle) {
  // ε → 1: F → ½ C_D ρ (π d²/4) w², C_D = (0.63 + 4.8/√Re)², Re = ρ w d/μ.
  const double eps = 1.0 - 1e-9;
  for (double w : {0.01, 0.3, 2.0}) {
    const double d = 1e-3;
    const double re = kRho * w * d / kMu;
    const double root = 0.63 + 4.8 / std::sqrt(re);
    const double f_sphere = 0.5 * root * root * kRho * std::numbers::pi * d * d / 4.0 * w * w;
    const DragInput in = air(eps, d, w);
    expect_rel(particle_force(DiFelice::beta(in), in), f_sphere, 1e-6);
  }
}

TEST(DiFelice, FiniteAtZeroSlip) {
  // w = 0: C_D w → 23.04 μ/(ε ρ d), χ → 3.7, so β = 0.75 · 23.04 μ (1−ε) ε^(2−3.7) / (ε d²).
  // ε = 0.6, d = 1 mm: 0.75 · 23.04 · 1.75e-5 · 0.4 · 0.6^-1.7 / (0.6 · 1e-6)
  //   = 1.2096e-4 / 6e-7 · 0.6^-1.7 = 201.6 · 2.3831033 = 480.43363
  const double b0 = DiFelice::beta(air(0.6, 1e-3, 0.0));
  ASSERT_TRUE(std::isfinite(b0));
  expect_rel(b0, 480.43363, 1e-6);
}

TEST(Validate, AcceptsTheAllowedRangeAndNamesTheBadKey) {
  EXPECT_NO_THROW(validate(air(1.0, 1e-3, 0.0)));
  EXPECT_NO_THROW(validate(air(0.4, 1e-3, 2.0)));
  const auto message_of = [](const DragInput& in) {
    try {
      validate(in);
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of(air(0.0, 1e-3, 1.0)).find("eps"), std::string::npos);
  EXPECT_NE(message_of(air(1.1, 1e-3, 1.0)).find("eps"), std::string::npos);
  EXPECT_NE(message_of(air(nan, 1e-3, 1.0)).find("eps"), std::string::npos);
  EXPECT_NE(message_of(air(0.5, 0.0, 1.0)).find("d_p"), std::string::npos);
  EXPECT_NE(message_of({.eps = 0.5, .d_p = 1e-3, .mu_f = -1.0, .rho_f = kRho, .slip = 1.0}).find("mu_f"),
            std::string::npos);
  EXPECT_NE(message_of({.eps = 0.5, .d_p = 1e-3, .mu_f = kMu, .rho_f = 0.0, .slip = 1.0}).find("rho_f"),
            std::string::npos);
  EXPECT_NE(message_of(air(0.5, 1e-3, -1e-3)).find("slip"), std::string::npos);
  EXPECT_NE(message_of(air(0.5, 1e-3, inf)).find("slip"), std::string::npos);
  EXPECT_NE(message_of(air(0.5, 1e-3, nan)).find("slip"), std::string::npos);
}

TEST(Registry, NamesAreUniqueAndDescribed) {
  std::set<std::string_view> seen;
  for (const DragModel& m : drag_models()) {
    EXPECT_TRUE(seen.insert(m.name).second) << "duplicate drag name " << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_FALSE(m.reference.empty()) << m.name;
    EXPECT_NE(m.beta, nullptr) << m.name;
  }
  ASSERT_FALSE(drag_models().empty());
  EXPECT_EQ(drag_models().front().name, "ergun_wen_yu");  // the default comes first
}

TEST(Registry, FindsEachModelByNameAndItsFunction) {
  EXPECT_EQ(find_drag_model("ergun_wen_yu").beta, &ErgunWenYu::beta);
  EXPECT_EQ(find_drag_model("di_felice").beta, &DiFelice::beta);
  // Through the table, the hand value of ErgunWenYu.ErgunBranchMatchesHandValue.
  expect_rel(find_drag_model("ergun_wen_yu").beta(air(0.45, 1e-3, 0.5)), 2318.0208, 1e-7);
}

TEST(Registry, UnknownNameListsEveryKnownName) {
  try {
    find_drag_model("ergun_wenyu");
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'ergun_wenyu'"), std::string::npos) << msg;
    for (const DragModel& m : drag_models()) EXPECT_NE(msg.find(m.name), std::string::npos) << msg;
  }
}

TEST(Registry, EveryModelIsCoveredByThisFile) {
  for (const DragModel& m : drag_models())
    EXPECT_TRUE(kTestedModels.contains(m.name)) << "drag model '" << m.name << "' has no tests in test_drag.cpp";
}

}  // namespace
}  // namespace spa::drag
