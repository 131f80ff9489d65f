// A sphere launched sliding (ω0 = 0) on the bottom wall: friction decelerates it and spins
// it up until the contact point is at rest; angular momentum about the contact point is
// conserved, so with I = 2/5 M r² it then rolls at v = 5/7 v0 (and ω r = −v).

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace spa::test {
namespace {

TEST(SlidingThenRolling, RollsAtFiveSeventhsOfLaunchSpeed) {
  const double mu = 0.3, v0 = 0.5, g = 9.81;
  const DemConfig cfg = config_for(0.9, mu, 0.05, 1.0, 0.1, -g);
  DemSystem s(cfg);
  const double r = 0.5 * kD;
  const double sag = kMass() * g / cfg.material.k_n;  // static overlap with the floor
  s.add_particle({.x = 0.05, .y = r - sag, .d = kD, .mass = kMass(), .vx = v0});

  // Sliding lasts 2 v0 / (7 μ g) ≈ 0.05 s; run four times that.
  const double t_roll = 2.0 * v0 / (7.0 * mu * g);
  bool slid = false;
  while (s.time() < 4.0 * t_roll) {
    s.step();
    if (s.time() < 0.5 * t_roll)
      slid = slid || std::abs(s.particles().vx[0] + s.particles().omega[0] * r) > 0.5 * v0;
  }
  const Particles& p = s.particles();
  EXPECT_TRUE(slid) << "the sphere should slide at first";
  EXPECT_NEAR(p.vx[0], 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(-p.omega[0] * r, p.vx[0], 0.01 * p.vx[0]) << "rolling without slip";
}

TEST(SlidingThenRolling, FrictionlessFloorNeverSpinsTheSphere) {
  const DemConfig cfg = config_for(0.9, 0.0, 0.05, 1.0, 0.1, -9.81);
  DemSystem s(cfg);
  const double r = 0.5 * kD;
  s.add_particle({.x = 0.05, .y = r - kMass() * 9.81 / cfg.material.k_n, .d = kD, .mass = kMass(), .vx = 0.5});
  s.run(2000);
  EXPECT_DOUBLE_EQ(s.particles().omega[0], 0.0);
  EXPECT_NEAR(s.particles().vx[0], 0.5, 1e-12);
}

}  // namespace
}  // namespace spa::test
