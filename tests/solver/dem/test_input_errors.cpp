// Bad input stops before any step with an error that names the parameter, its value and
// the allowed range.

#include <gtest/gtest.h>

#include <string>

#include "fixtures.hpp"
#include "solver/params.hpp"

namespace spa::test {
namespace {

// Runs f, expects ParameterError, and checks that the message contains every fragment.
template <class F>
void expect_parameter_error(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    for (const auto& frag : fragments) EXPECT_NE(msg.find(frag), std::string::npos) << "'" << frag << "' not in: " << msg;
  }
}

DemConfig good_config() { return config_for(0.9, 0.3, 0.05); }

TEST(InputErrors, RestitutionOutsideZeroOne) {
  for (double e : {0.0, -0.2, 1.5}) {
    DemConfig c = good_config();
    c.material.e = e;
    expect_parameter_error([&] { DemSystem s(c); }, {"e (restitution coefficient)", "(0, 1]"});
  }
}

TEST(InputErrors, NegativeFriction) {
  DemConfig c = good_config();
  c.material.mu = -0.1;
  expect_parameter_error([&] { DemSystem s(c); }, {"mu (friction coefficient)", "-0.1", "[0, inf)"});
}

TEST(InputErrors, NonPositiveStiffnessAndStep) {
  DemConfig c = good_config();
  c.material.k_n = -800;
  expect_parameter_error([&] { DemSystem s(c); }, {"k_n", "-800", "N/m"});
  c = good_config();
  c.dt = 0.0;
  expect_parameter_error([&] { DemSystem s(c); }, {"dt (time step)", "(0, inf)"});
}

TEST(InputErrors, NegativeDiameterOrMass) {
  DemSystem s(good_config());
  expect_parameter_error([&] { s.add_particle({.x = 0.05, .y = 0.05, .d = -kD, .mass = kMass()}); },
                         {"d (diameter)", "-0.003", "(0, inf)"});
  expect_parameter_error([&] { s.add_particle({.x = 0.05, .y = 0.05, .d = kD, .mass = -1e-5}); },
                         {"mass", "-1e-05", "kg"});
}

TEST(InputErrors, ParticleOutsideTheBox) {
  DemSystem s(good_config());
  expect_parameter_error([&] { s.add_particle({.x = 0.2, .y = 0.05, .d = kD, .mass = kMass()}); },
                         {"x (centre)", "0.2", "[0, 0.1]"});
  expect_parameter_error([&] { s.add_particle({.x = 0.05, .y = -0.01, .d = kD, .mass = kMass()}); },
                         {"y (centre)", "-0.01"});
}

TEST(InputErrors, TimeStepAboveTheContactTimeLimit) {
  DemConfig c = good_config();
  c.dt *= 0.11 / 0.05;  // 0.11 t_c, above the 0.1 limit
  DemSystem s(c);
  s.add_particle({.x = 0.05, .y = 0.05, .d = kD, .mass = kMass()});
  expect_parameter_error([&] { s.step(); }, {"dt (time step)", "stable limit", "t_c"});
  c.dt = 0.09 / 0.05 * good_config().dt;  // below the limit: fine
  DemSystem ok(c);
  ok.add_particle({.x = 0.05, .y = 0.05, .d = kD, .mass = kMass()});
  EXPECT_NO_THROW(ok.step());
}

TEST(BlowUp, RunawayOverlapStopsTheRunWithADiagnosis) {
  // A spring far too soft for the impact: the overlap grows past a quarter radius (the
  // particles move less than the skin per step, so they meet rather than tunnel).
  DemConfig c = good_config();
  c.material.k_n = 1.0;
  c.dt = 0.05 * HookeContact(c.material).contact_time(0.5 * kMass());
  c.width = c.height = 10.0;
  DemSystem s(c);
  s.add_particle({.x = 5.0 - kD, .y = 5.0, .d = kD, .mass = kMass(), .vx = 0.5});
  s.add_particle({.x = 5.0 + kD, .y = 5.0, .d = kD, .mass = kMass(), .vx = -0.5});
  try {
    s.run(100000);
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spa::test
