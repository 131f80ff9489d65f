// The external-force interface (drag and pressure gradient plug in here): a constant force
// on a free particle gives x = x0 + F t² / 2M exactly under velocity Verlet, and a force
// keyed by particle id follows its particle through the spatial re-sorting; a particle
// added to a running system with its current force goes on exactly as if it had been there.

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

// Linear drag −M v/τ, as the pour's settling drag: a force that depends on the state.
class Drag final : public ExternalForce {
 public:
  explicit Drag(double tau) : tau_(tau) {}
  void add_to(const Particles& p, Forces& f) override {
    for (std::size_t i = 0; i < p.size(); ++i) {
      f.fx[i] -= p.mass[i] * p.vx[i] / tau_;
      f.fy[i] -= p.mass[i] * p.vy[i] / tau_;
    }
  }

 private:
  double tau_;
};

// Particle 1 falls onto particle 0, which rests on the floor. Added in flight to a system
// that held only particle 0, with the state and force it has in the system that held both
// from the start, it follows the same trajectory to the bit, through the collision.
TEST(ExternalForce, AParticleAddedInFlightGoesOnAsIfItHadBeenThere) {
  const DemConfig cfg = config_for(0.9, 0.3, 0.05, 0.05, 0.1, -9.81);
  Drag drag(0.05);
  const ParticleSpec resting{.x = 0.025, .y = 0.5 * kD, .d = kD, .mass = kMass()};
  DemSystem both(cfg), one(cfg);
  both.add_particle(resting);
  both.add_particle({.x = 0.0251, .y = 0.05, .d = kD, .mass = kMass()});
  one.add_particle(resting);
  for (DemSystem* s : {&both, &one}) s->add_external_force(drag);
  EXPECT_THROW(one.add_moving_particle(resting, 0.0, 0.0), std::logic_error) << "only once it has stepped";
  const std::int64_t flight = 300, rest = 8000;
  both.run(flight);
  one.run(flight);
  const Particles& b = both.particles();
  const std::size_t k = b.id[0] == 1 ? 0 : 1;
  ASSERT_GT(b.y[k] - b.y[1 - k], kD) << "no contact yet";
  one.add_moving_particle({.x = b.x[k], .y = b.y[k], .d = kD, .mass = kMass(), .vx = b.vx[k], .vy = b.vy[k]},
                          both.forces().fx[k], both.forces().fy[k]);
  bool touched = false;
  for (std::int64_t n = 0; n < rest; ++n) {
    both.step();
    one.step();
    touched = touched || both.contact_count() > 0;
  }
  ASSERT_TRUE(touched) << "the test must go through the collision";
  const Particles& o = one.particles();
  ASSERT_EQ(o.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(o.id[i], b.id[i]);
    EXPECT_EQ(o.x[i], b.x[i]) << i;
    EXPECT_EQ(o.y[i], b.y[i]) << i;
    EXPECT_EQ(o.vy[i], b.vy[i]) << i;
    EXPECT_EQ(o.omega[i], b.omega[i]) << i;
  }
}

}  // namespace
}  // namespace spa::test
