// The cohesion laws as pure functions, against hand-computed values, and the registry.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "solver/cohesion/cohesion_model.hpp"
#include "solver/cohesion/liquid_bridge_mikami.hpp"
#include "solver/cohesion/van_der_waals.hpp"
#include "solver/params.hpp"

namespace spa::cohesion {
namespace {

// Every registered law needs tests here; Registry.EveryModelIsCovered fails otherwise.
const std::set<std::string_view> kTested = {"none", "liquid_bridge_mikami", "van_der_waals"};

TEST(LiquidBridgeMikami, DimensionlessForceAtContactIs1748) {
  // ln 0.01 = −4.605170; B = 0.0082 · 4.605170 + 0.48 = 0.517762; C = −0.0018 · 4.605170
  // + 0.078 = 0.069711; F̂ = e^0.517762 + 0.069711 = 1.678318 + 0.069711 = 1.748029.
  EXPECT_NEAR(LiquidBridgeMikami::force_hat(0.01, 0.0, 0.0), 1.748029, 1e-3 * 1.748);
}

TEST(LiquidBridgeMikami, ForceAgainstGapFollowsTheRegression) {
  // A = −1.1 · 0.01^−0.53 = −1.1 · e^(0.53 · 4.605170) = −1.1 · 11.48150 = −12.62965.
  // ĥ = 0.1: e^(−1.262965 + 0.517762) + 0.069711 = e^−0.745203 + 0.069711 = 0.544349.
  EXPECT_NEAR(LiquidBridgeMikami::force_hat(0.01, 0.0, 0.1), 0.544349, 2e-5);
  // θ = 0.5 rad: B = (0.148 · 4.605170 − 0.96) · 0.25 + 0.517762 = 0.448153.
  EXPECT_NEAR(LiquidBridgeMikami::force_hat(0.01, 0.5, 0.0), std::exp(0.448153) + 0.069711, 1e-5);
  // Dimensional: F = π γ r F̂ with ĥ = h/r, r = 0.5 mm, γ = 0.073 N/m, h = 0.05 mm.
  const CohesionParams p{.V_hat = 0.01, .gamma = 0.073, .theta = 0.0};
  EXPECT_NEAR(LiquidBridgeMikami(p).force(0.5e-3, 0.05e-3), std::numbers::pi * 0.073 * 0.5e-3 * 0.544349, 2e-5 * 1.2e-4);
}

TEST(LiquidBridgeMikami, NothingBeyondRupture) {
  // ĥ_c = (1 + 0.5 θ) V̂^(1/3) = 0.01^(1/3) = 0.215443 at θ = 0.
  const CohesionParams p{};
  const double r = 0.5e-3;
  const LiquidBridgeMikami law(p);
  EXPECT_NEAR(law.range(r), 0.215443 * r, 1e-9);
  EXPECT_GT(law.force(r, 0.2154 * r), 0.0);
  EXPECT_EQ(law.force(r, 0.2155 * r), 0.0);
  EXPECT_DOUBLE_EQ(law.contact_force_per_radius() * r, law.force(r, 0.0));
}

TEST(VanDerWaals, HamakerSphereSphereWithFloorAndCutOff) {
  const VanDerWaals law({.hamaker = 1e-19, .h_min = 4e-10, .h_max_over_r = 0.1});
  const double r = 0.5e-3;
  EXPECT_NEAR(law.force(r, 1e-8), 1e-19 * r / (12.0 * 1e-16), 1e-18);  // 4.1667e-7 N
  EXPECT_DOUBLE_EQ(law.force(r, 0.0), law.force(r, 4e-10)) << "capped at h_min";
  EXPECT_EQ(law.force(r, 0.11 * r), 0.0);
  EXPECT_DOUBLE_EQ(law.range(r), 0.1 * r);
  EXPECT_DOUBLE_EQ(law.contact_force_per_radius() * r, law.force(r, 0.0));
}

TEST(Registry, NoneIsFirstAndHasNoForce) {
  const CohesionModel& none = cohesion_models().front();
  EXPECT_EQ(none.name, "none");
  EXPECT_EQ(none.make(CohesionParams{})->force(1e-3, 0.0), 0.0);
  EXPECT_EQ(none.make(CohesionParams{})->range(1e-3), 0.0);
}

TEST(Registry, UnknownNameListsTheKnownOnes) {
  try {
    find_cohesion_model("liquid_bridge");
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    for (const CohesionModel& m : cohesion_models()) EXPECT_NE(msg.find(m.name), std::string::npos) << msg;
  }
}

TEST(Registry, ParametersOutOfRangeNameTheKey) {
  CohesionParams p;
  p.V_hat = 0.5;
  try {
    find_cohesion_model("liquid_bridge_mikami").validate(p);
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("V_hat"), std::string::npos) << e.what();
  }
}

TEST(Registry, EveryModelIsCovered) {
  std::set<std::string_view> names;
  for (const CohesionModel& m : cohesion_models()) {
    EXPECT_TRUE(names.insert(m.name).second) << "duplicate " << m.name;
    EXPECT_TRUE(kTested.count(m.name)) << m.name << " has no tests in test_cohesion.cpp";
  }
}

}  // namespace
}  // namespace spa::cohesion
