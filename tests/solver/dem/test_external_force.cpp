// The external-force interface (drag and pressure gradient plug in here): a constant force
// on a free particle gives x = x0 + F t² / 2M exactly under velocity Verlet, and a force
// keyed by particle id follows its particle through the spatial re-sorting.

#include <gtest/gtest.h>

#include "fixtures.hpp"

namespace spa::test {
namespace {

// Pushes particle `target` (by id) with a constant force.
class PushOne final : public ExternalForce {
 public:
  PushOne(std::int32_t target, double fx, double fy) : target_(target), fx_(fx), fy_(fy) {}
  void add_to(const Particles& p, Forces& f) override {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.id[i] == target_) {
        f.fx[i] += fx_;
        f.fy[i] += fy_;
      }
  }

 private:
  std::int32_t target_;
  double fx_, fy_;
};

TEST(ExternalForce, ConstantForceGivesUniformAcceleration) {
  const DemConfig cfg = config_for(0.9, 0.3, 0.05, 1.0, 1.0);
  DemSystem s(cfg);
  // Two particles far apart; only id 1 is pushed, and they are inserted so that the
  // spatial sort swaps them.
  s.add_particle({.x = 0.9, .y = 0.9, .d = kD, .mass = kMass()});
  s.add_particle({.x = 0.1, .y = 0.1, .d = kD, .mass = kMass()});
  const double fx = 2e-6, fy = 1e-6;
  PushOne push(1, fx, fy);
  s.add_external_force(push);
  s.run(1000);
  const Particles& p = s.particles();
  const std::size_t pushed = p.id[0] == 1 ? 0 : 1, still = 1 - pushed;
  const double t = s.time();
  EXPECT_NEAR(p.x[pushed], 0.1 + 0.5 * fx / kMass() * t * t, 1e-12);
  EXPECT_NEAR(p.y[pushed], 0.1 + 0.5 * fy / kMass() * t * t, 1e-12);
  EXPECT_NEAR(p.vx[pushed], fx / kMass() * t, 1e-12);
  EXPECT_EQ(p.x[still], 0.9);
  EXPECT_EQ(p.vx[still], 0.0);

  // The first step after removal still finishes the last push (its half-kick uses the
  // force of the previous step); from then on the particle coasts.
  s.remove_external_force(push);
  s.step();
  EXPECT_NEAR(p.vx[pushed], fx / kMass() * (t + 0.5 * cfg.dt), 1e-12);
  const double v_coast = p.vx[pushed];
  s.run(10);
  EXPECT_EQ(s.particles().vx[pushed], v_coast) << "a removed force must stop acting";
}

}  // namespace
}  // namespace spa::test
