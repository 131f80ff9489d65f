// Binary head-on collision: the linear spring–dashpot's analytic restitution and contact
// duration. With η_n from e (hooke.hpp), the rebound speed ratio is e and the contact
// lasts t_c = π / sqrt(k/m_eff − (η/2m_eff)²) (from touch to separation at δ = 0).

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace spa::test {
namespace {

CollisionResult collide(double e, double dt_over_tc) {
  return head_on(config_for(e, 0.3, dt_over_tc), {.d = kD, .mass = kMass()}, 0.5);
}

class HeadOn : public ::testing::TestWithParam<double> {};

TEST_P(HeadOn, RestitutionWithinOnePercent) {
  const double e = GetParam();
  const CollisionResult r = collide(e, 0.02);
  EXPECT_NEAR(r.restitution, e, 0.01 * e);
}

TEST_P(HeadOn, ContactDurationWithinTwoPercentOfAnalytic) {
  const double e = GetParam();
  const HookeContact law(config_for(e, 0.3, 0.02).material);
  const double t_c = law.contact_time(0.5 * kMass());
  const CollisionResult r = collide(e, 0.02);
  EXPECT_NEAR(r.duration, t_c, 0.02 * t_c);
}

INSTANTIATE_TEST_SUITE_P(Restitution, HeadOn, ::testing::Values(0.5, 0.9, 1.0));

TEST(HeadOn, WallRestitutionUsesTheParticleMass) {
  // Against a wall the partner mass is infinite, m_eff = M: same e, t_c longer by sqrt(2).
  const double e = 0.7;
  const DemConfig cfg = config_for(e, 0.3, 0.02);
  DemSystem s(cfg);
  const double v0 = 0.4;
  s.add_particle({.x = 0.5 * kD + 0.1 * kD, .y = 0.05, .d = kD, .mass = kMass(), .vx = -v0});
  for (int k = 0; k < 2000; ++k) s.step();
  EXPECT_NEAR(s.particles().vx[0] / v0, e, 0.01 * e);
}

}  // namespace
}  // namespace spa::test
