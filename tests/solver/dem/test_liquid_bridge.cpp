// Liquid bridges in the DEM: formed at contact, acting beyond contact until rupture, gone
// after; a wet pile holds a face a dry one cannot; and every cohesion law, through the SPA
// layer, sees the original radius and m³.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "fixtures.hpp"
#include "solver/cohesion/liquid_bridge_mikami.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::test {
namespace {

constexpr double kD1 = 1e-3, kRho1 = 2650.0;  // the paper's Group D original particle

DemConfig wet_config(const std::string& model, double width = 0.02, double height = 0.02, double gy = 0.0,
                     double dt_over_tc = 0.02) {
  DemConfig c;
  c.width = width;
  c.height = height;
  c.gy = gy;
  c.cohesion.model = model;
  c.dt = dt_over_tc * HookeContact(c.material).contact_time(0.5 * sphere_mass(kRho1, kD1));
  return c;
}

double bridge_at_contact() {
  return cohesion::LiquidBridgeMikami(cohesion::CohesionParams{}).force(0.5 * kD1, 0.0);
}

TEST(LiquidBridge, TouchingWetParticlesPullIntoTheBridgesOverlap) {
  // At rest and just touching: the bridge forms and pulls them into the overlap where the
  // spring balances it, δ = F_coh(0)/k_n; dry, they stay where they are.
  for (const char* model : {"liquid_bridge_mikami", "none"}) {
    DemSystem s(wet_config(model));
    s.add_particle({.x = 0.01 - 0.5 * kD1 + 1e-9, .y = 0.01, .d = kD1, .mass = sphere_mass(kRho1, kD1)});
    s.add_particle({.x = 0.01 + 0.5 * kD1 - 1e-9, .y = 0.01, .d = kD1, .mass = sphere_mass(kRho1, kD1)});
    s.run(20000);
    const double overlap = kD1 - std::abs(s.particles().x[1] - s.particles().x[0]);
    if (std::string(model) == "none")
      EXPECT_LE(overlap, 2e-9) << "dry particles never pull into each other";
    else
      EXPECT_NEAR(overlap, bridge_at_contact() / s.config().material.k_n, 0.02 * bridge_at_contact() / s.config().material.k_n);
  }
}

TEST(LiquidBridge, PartingParticlesFeelTheBridgeUntilRuptureAndNothingAfter) {
  DemSystem s(wet_config("liquid_bridge_mikami"));
  const double v0 = 0.3;  // separating speed of each, m/s: fast enough to escape the bridge
  s.add_particle({.x = 0.01 - 0.5 * kD1 + 1e-9, .y = 0.01, .d = kD1, .mass = sphere_mass(kRho1, kD1), .vx = -v0});
  s.add_particle({.x = 0.01 + 0.5 * kD1 - 1e-9, .y = 0.01, .d = kD1, .mass = sphere_mass(kRho1, kD1), .vx = v0});
  const double r = 0.5 * kD1, h_c = cohesion::LiquidBridgeMikami(cohesion::CohesionParams{}).range(r);
  double gap_at_rupture = -1.0, v_before = 0.0;
  for (int k = 0; k < 40000 && gap_at_rupture < 0.0; ++k) {
    const double v = s.particles().vx[1] - s.particles().vx[0];
    s.step();
    const double gap = std::abs(s.particles().x[1] - s.particles().x[0]) - kD1;
    const double dv = s.particles().vx[1] - s.particles().vx[0] - v;
    if (gap > 0.0 && dv == 0.0) gap_at_rupture = gap;  // no force any more
    v_before = v;
  }
  EXPECT_DOUBLE_EQ(s.neighbor_list().range(), h_c) << "the neighbour list reaches as far as the bridge";
  ASSERT_GT(gap_at_rupture, 0.0) << "the bridge never ruptured";
  EXPECT_NEAR(gap_at_rupture, h_c, 0.02 * h_c) << "rupture at ĥ_c = V̂^(1/3)";
  EXPECT_LT(v_before, 2.0 * v0) << "the bridge slowed the parting";
  const double v_after = s.particles().vx[1] - s.particles().vx[0];
  s.run(2000);
  EXPECT_EQ(s.particles().vx[1] - s.particles().vx[0], v_after) << "nothing acts after rupture";
}

TEST(LiquidBridge, WetPileKeepsAFaceThatADryPileCannot) {
  // A 12 x 24 column of 1 mm particles (not yet touching) released on the floor: dry, it
  // slumps across the floor; wet (Bond number F_coh/Mg ≈ 15) it only settles into a mound.
  // Measured: the middle 90% spread over 90 mm dry and 21 mm wet after 0.2 s.
  auto spread = [](const char* model) {
    DemSystem s(wet_config(model, 0.1, 0.05, -9.81, 0.05));
    for (int row = 0; row < 24; ++row)
      for (int c = 0; c < 12; ++c)
        s.add_particle({.x = 0.05 + (c - 6 + 0.5 * (row % 2)) * 1.001e-3, .y = 0.5e-3 + row * 0.867e-3, .d = kD1,
                        .mass = sphere_mass(kRho1, kD1)});
    while (s.time() < 0.2) s.step();
    // Width holding the middle 90% of the particles (robust to a few thrown clear).
    std::vector<double> x = s.particles().x;
    std::sort(x.begin(), x.end());
    return x[x.size() * 95 / 100] - x[x.size() * 5 / 100];
  };
  const double dry = spread("none"), wet = spread("liquid_bridge_mikami");
  EXPECT_GT(dry, 3.0 * 11e-3) << "the dry column slumps: spread " << dry << ", wet " << wet;
  EXPECT_LT(wet, 0.4 * dry) << "the wet column keeps a steeper face: spread " << wet << ", dry " << dry;
}

// Every cohesion law seen through the SPA layer: a pair of representative particles at
// m = 3 just touching feels m³ times the law at the original radius, or m² under the
// pair rule that keeps the bed's adhesion stress (spa/scaling.hpp's BridgeStress).
TEST(LiquidBridge, EveryCohesionLawSeesTheOriginalRadiusAndMCubedOrMSquaredByThePairRule) {
  for (const cohesion::CohesionModel& law : cohesion::cohesion_models())
    for (const auto& [rule, factor] : {std::pair{BridgeStress::m3, 27.0}, std::pair{BridgeStress::m2, 9.0}}) {
      const SpaScaling spa{.m = 3};
      DemConfig c = wet_config(std::string(law.name), 0.05, 0.05);
      c.cohesion = spa.cohesion(std::string(law.name), cohesion::CohesionParams{}, BridgeGap::representative,
                                BridgeStress::m3, rule);
      c.material = spa.contact(c.material);
      DemSystem s(c);
      const double d_rep = 3 * kD1, overlap = 1e-12;
      ParticleSpec a = spa.particle(0.025 - 0.5 * d_rep + 0.5 * overlap, 0.025, kD1, kRho1);
      ParticleSpec b = spa.particle(0.025 + 0.5 * d_rep - 0.5 * overlap, 0.025, kD1, kRho1);
      s.add_particle(a);
      s.add_particle(b);
      s.prepare();  // forces at rest: spring and bridge only
      const std::size_t left = s.particles().x[0] < s.particles().x[1] ? 0 : 1;
      const double pull = s.forces().fx[left] + c.material.k_n * overlap;  // remove the spring's push
      const double expected = factor * law.make(c.cohesion.params)->force(0.5 * kD1, 0.0);
      // Tolerance: round-off of the spring term k' δ (δ = 1e-12 m from positions of 0.025 m).
      EXPECT_NEAR(pull, expected, 1e-9 * expected + 1e-5 * c.material.k_n * overlap)
          << law.name << (rule == BridgeStress::m2 ? " m2" : " m3");
    }
}

// The bridge-gap switch (spa/scaling.hpp's BridgeGap), on a representative pair at m = 3
// parting from contact: `representative` ruptures at the original's absolute gap ĥ_c r,
// `scaled` at m times that (the original's strain, ĥ_c r'), and the neighbour list reaches
// as far as the bridge does in each.
TEST(LiquidBridge, TheBridgeGapSwitchSetsWhereARepresentativeBridgeRuptures) {
  const int m = 3;
  const SpaScaling spa{.m = m};
  const double r = 0.5 * kD1, h_c = cohesion::LiquidBridgeMikami(cohesion::CohesionParams{}).range(r);
  for (const auto& [gap, expected] : {std::pair{BridgeGap::representative, h_c}, std::pair{BridgeGap::scaled, m * h_c}}) {
    DemConfig c = wet_config("liquid_bridge_mikami", 0.06, 0.02);
    c.cohesion = spa.cohesion("liquid_bridge_mikami", cohesion::CohesionParams{}, gap);
    c.material = spa.contact(c.material);
    DemSystem s(c);
    const double d_rep = m * kD1, v0 = 0.3;  // each, m/s: above either capture velocity
    ParticleSpec a = spa.particle(0.03 - 0.5 * d_rep + 1e-9, 0.01, kD1, kRho1);
    ParticleSpec b = spa.particle(0.03 + 0.5 * d_rep - 1e-9, 0.01, kD1, kRho1);
    a.vx = -v0;
    b.vx = v0;
    s.add_particle(a);
    s.add_particle(b);
    double gap_at_rupture = -1.0;
    for (int k = 0; k < 40000 && gap_at_rupture < 0.0; ++k) {
      const double v = s.particles().vx[1] - s.particles().vx[0];
      s.step();
      const double g = std::abs(s.particles().x[1] - s.particles().x[0]) - d_rep;
      if (g > 0.0 && s.particles().vx[1] - s.particles().vx[0] == v) gap_at_rupture = g;
    }
    const char* name = gap == BridgeGap::scaled ? "scaled" : "representative";
    EXPECT_NEAR(s.neighbor_list().range(), expected, 1e-12 * expected) << name;
    ASSERT_GT(gap_at_rupture, 0.0) << name << ": the bridge never ruptured";
    EXPECT_NEAR(gap_at_rupture, expected, 0.02 * expected) << name;
  }
}

// Wet walls (DemConfig cohesion.walls): a particle touching a wall is pulled into the
// overlap where the spring balances the wall bridge, F_wall(0) = the law at 2r with the
// wall's parameters (2.03 times the pair's at V̂ = 0.01: the sphere–plane capillary force of
// about twice the sphere–sphere one); leaving, it feels the bridge until it ruptures at the
// pair's rupture gap (the same liquid volume). Dry walls hold nothing.
TEST(LiquidBridge, AWetWallPullsAParticleInAndHoldsItUntilTheBridgeRuptures) {
  const double r = 0.5 * kD1;
  const cohesion::CohesionModel& mikami = cohesion::find_cohesion_model("liquid_bridge_mikami");
  const auto wall_law = mikami.make(mikami.wall_params(cohesion::CohesionParams{}));
  const double f_wall = wall_law->force(2.0 * r, 0.0);
  EXPECT_NEAR(f_wall / bridge_at_contact(), 2.03, 0.01);
  EXPECT_NEAR(wall_law->range(2.0 * r), cohesion::LiquidBridgeMikami(cohesion::CohesionParams{}).range(r), 1e-15);
  for (bool walls : {true, false}) {
    DemConfig c = wet_config("liquid_bridge_mikami");
    c.cohesion.walls = walls;
    DemSystem s(c);
    s.add_particle({.x = r - 1e-9, .y = 0.01, .d = kD1, .mass = sphere_mass(kRho1, kD1)});
    s.run(20000);
    const double overlap = r - s.particles().x[0];
    if (!walls) {
      EXPECT_LE(overlap, 2e-9) << "a dry wall does not pull";
      continue;
    }
    EXPECT_NEAR(overlap, f_wall / c.material.k_n, 0.02 * f_wall / c.material.k_n);
  }
  DemConfig c = wet_config("liquid_bridge_mikami");
  c.cohesion.walls = true;
  DemSystem s(c);
  s.add_particle({.x = r - 1e-9, .y = 0.01, .d = kD1, .mass = sphere_mass(kRho1, kD1), .vx = 0.3});
  double gap_at_rupture = -1.0;
  for (int k = 0; k < 40000 && gap_at_rupture < 0.0; ++k) {
    const double v = s.particles().vx[0];
    s.step();
    const double gap = s.particles().x[0] - r;
    if (gap > 0.0 && s.particles().vx[0] == v) gap_at_rupture = gap;
  }
  const double h_c = wall_law->range(2.0 * r);
  ASSERT_GT(gap_at_rupture, 0.0) << "the wall bridge never ruptured";
  EXPECT_NEAR(gap_at_rupture, h_c, 0.02 * h_c);
  EXPECT_LT(s.particles().vx[0], 0.3) << "the bridge slowed the particle";
}

// The wall rule (spa/scaling.hpp's BridgeStress) on a representative at m = 3 just touching
// a wet wall: pulled by m³ the wall law at the original radius under m3, by m² under m2,
// which keeps the wall's adhesion stress (A / d'² contacts, m² fewer than originals) equal
// to the original's. A naive bed keeps its own law whatever the rule.
TEST(LiquidBridge, AWetWallPullsARepresentativeByMCubedOrMSquaredAsTheRuleSays) {
  const int m = 3;
  const cohesion::CohesionModel& mikami = cohesion::find_cohesion_model("liquid_bridge_mikami");
  const double f_wall = mikami.make(mikami.wall_params(cohesion::CohesionParams{}))->force(kD1, 0.0);
  for (const auto& [mode, rule, factor] : {std::tuple{SpaMode::spa, BridgeStress::m3, 27.0},
                                           std::tuple{SpaMode::spa, BridgeStress::m2, 9.0},
                                           std::tuple{SpaMode::naive, BridgeStress::m2, 1.0}}) {
    const SpaScaling spa{.m = m, .mode = mode};
    DemConfig c = wet_config("liquid_bridge_mikami", 0.05, 0.05);
    c.cohesion = spa.cohesion("liquid_bridge_mikami", cohesion::CohesionParams{}, BridgeGap::representative, rule);
    c.cohesion.walls = true;
    c.material = spa.contact(c.material);
    DemSystem s(c);
    const double overlap = 1e-12, r_rep = 0.5 * m * kD1;
    s.add_particle(spa.particle(r_rep - overlap, 0.025, kD1, kRho1));
    s.prepare();
    const double pull = -s.forces().fx[0] + c.material.k_n * overlap;  // the wall's spring pushes +x
    // naive: the law at the big particle's own radius, 2 r' against the wall.
    const double expected =
        mode == SpaMode::naive ? mikami.make(mikami.wall_params(cohesion::CohesionParams{}))->force(2.0 * r_rep, 0.0)
                               : factor * f_wall;
    EXPECT_NEAR(pull, expected, 1e-9 * expected + 1e-5 * c.material.k_n * overlap)
        << mode_name(mode) << " " << (rule == BridgeStress::m2 ? "m2" : "m3");
  }
  EXPECT_EQ(parse_bridge_stress("m2", "test"), BridgeStress::m2);
  EXPECT_THROW(parse_bridge_stress("m4", "test"), ParameterError);
}

TEST(LiquidBridge, ABridgeGapIsNamedFromItsTable) {
  EXPECT_EQ(parse_bridge_gap("scaled", "x"), BridgeGap::scaled);
  EXPECT_EQ(parse_bridge_gap("representative", "x"), BridgeGap::representative);
  try {
    parse_bridge_gap("h/m", "test.ini:4: cohesion.gap");
    FAIL() << "an unknown gap was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("test.ini:4: cohesion.gap: unknown bridge gap 'h/m'; known: representative, scaled"),
              std::string::npos)
        << e.what();
  }
  const SpaScaling naive{.m = 3, .mode = SpaMode::naive};
  EXPECT_EQ(naive.cohesion("liquid_bridge_mikami", {}, BridgeGap::scaled).gap_ratio, 1.0)
      << "a naive bed has no original pair to be similar to";
}

}  // namespace
}  // namespace spa::test
