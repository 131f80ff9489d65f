// The contact law as a pure function, against hand-computed values.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/contact/hooke.hpp"

namespace spa {
namespace {

TEST(Hooke, DampingRatioInvertsTheRestitutionFormula) {
  for (double e : {0.1, 0.5, 0.9, 0.99}) {
    const double z = HookeContact::damping_ratio(e);
    EXPECT_NEAR(std::exp(-std::numbers::pi * z / std::sqrt(1 - z * z)), e, 1e-12);
  }
  EXPECT_EQ(HookeContact::damping_ratio(1.0), 0.0);
  // e = 0.9: ζ = 0.1053605 / sqrt(9.8696044 + 0.0111008) = 0.0335184 (by hand).
  EXPECT_NEAR(HookeContact::damping_ratio(0.9), 0.0335184, 1e-7);
}

TEST(Hooke, ContactTimeOfTheUndampedSpringIsHalfAPeriod) {
  const HookeContact law(ContactMaterial{.k_n = 800.0, .e = 1.0});
  const double m_eff = 1e-4;
  EXPECT_NEAR(law.contact_time(m_eff), std::numbers::pi * std::sqrt(m_eff / 800.0), 1e-15);
}

TEST(Hooke, NormalForceIsSpringPlusDashpot) {
  const HookeContact law(ContactMaterial{.k_n = 800.0, .e = 0.5});
  const double m_eff = 2e-5;
  const ContactForce f = law.force({.overlap = 1e-5, .overlap_rate = 0.1, .slip = 0.0}, law.eta(m_eff), 0.0, 1e-6);
  EXPECT_NEAR(f.normal, 800.0 * 1e-5 + law.eta(m_eff) * 0.1, 1e-15);
  EXPECT_EQ(f.tangential, 0.0);
}

TEST(Hooke, TangentialSpringAccumulatesSlipUntilCoulomb) {
  const HookeContact law(ContactMaterial{.k_n = 800.0, .kt_over_kn = 0.5, .e = 1.0, .mu = 0.3});
  const ContactKinematics c{.overlap = 1e-4, .overlap_rate = 0.0, .slip = 0.01};
  // Sticking: ξ = v_t dt, F_t = -k_t ξ.
  ContactForce f = law.force(c, 0.0, 0.0, 1e-4);
  EXPECT_NEAR(f.history, 1e-6, 1e-18);
  EXPECT_NEAR(f.tangential, -400.0 * 1e-6, 1e-15);
  // Far beyond the limit: |F_t| = μ F_n, and the spring holds exactly that force.
  f = law.force(c, 0.0, 1.0, 1e-4);
  EXPECT_NEAR(f.tangential, -0.3 * 800.0 * 1e-4, 1e-15);
  EXPECT_NEAR(f.history, 0.3 * 800.0 * 1e-4 / 400.0, 1e-15);
}

}  // namespace
}  // namespace spa
