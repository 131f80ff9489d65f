// The mobility experiment's force (solver/coupling/fluctuation_relaxation.hpp): it sums to
// zero in every gas cell, pulls toward the cell's mass-weighted mean, and alone makes a
// fluctuation go as exp(-r t) for either sign of r; its kicks hold free particles at the
// set fluctuation from rest or from above, momentum kept; in a coupled bed it starts at its
// time and a checkpointed run continues through it bitwise, kicks included.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "fixtures.hpp"
#include "solver/coupling/cfd_dem.hpp"
#include "solver/params.hpp"

namespace spa::test {
namespace {

TEST(Mobility, TheForcePullsTowardTheCellsMeanAndSumsToZeroInEveryCell) {
  // A 2 x 1 grid over 0.1 x 0.05 m: masses 1 and 3 kg at +-1 m/s in the left cell (mean
  // -0.5 m/s), one particle alone in the right one.
  Particles p;
  p.push_back({.x = 0.01, .y = 0.02, .d = 1e-3, .mass = 1.0, .vx = 1.0, .vy = 0.2});
  p.push_back({.x = 0.04, .y = 0.03, .d = 1e-3, .mass = 3.0, .vx = -1.0, .vy = 0.2});
  p.push_back({.x = 0.09, .y = 0.01, .d = 1e-3, .mass = 2.0, .vx = 5.0, .vy = -3.0});
  Forces f;
  f.resize(p.size());
  const double r = 40.0;
  FluctuationRelaxation(r, 0.1, 0.05, 2, 1).add_to(p, f);
  EXPECT_DOUBLE_EQ(f.fx[0], -r * 1.0 * 1.5);
  EXPECT_DOUBLE_EQ(f.fx[1], r * 3.0 * 0.5);
  EXPECT_DOUBLE_EQ(f.fx[0] + f.fx[1], 0.0);
  EXPECT_DOUBLE_EQ(f.fy[0], 0.0) << "no fluctuation in y";
  EXPECT_DOUBLE_EQ(f.fy[1], 0.0);
  EXPECT_EQ(f.fx[2], 0.0) << "a lone particle is its cell's mean";
  EXPECT_EQ(f.fy[2], 0.0);
  EXPECT_EQ(f.torque[0], 0.0);
}

// Four free particles in one cell, no gravity, no contact: the velocity about their mean
// goes as exp(-r t), to the explicit step's first-order lag (|r| dt relative over a time
// 1/|r|), and the total momentum stays.
void expect_exponential(double r) {
  const DemConfig cfg = config_for(0.9, 0.3, 0.05, 0.1, 0.1);
  DemSystem s(cfg);
  const double v[4][2] = {{1e-3, 0.0}, {-2e-3, 5e-4}, {5e-4, -1e-3}, {0.0, 2e-3}};
  const double mass[4] = {1.0, 2.0, 1.5, 0.5};
  for (int k = 0; k < 4; ++k)
    s.add_particle({.x = 0.02 + 0.02 * k, .y = 0.05, .d = kD, .mass = mass[k] * kMass(), .vx = v[k][0], .vy = v[k][1]});
  double px = 0.0, py = 0.0, m_sum = 0.0;
  for (int k = 0; k < 4; ++k) px += mass[k] * v[k][0], py += mass[k] * v[k][1], m_sum += mass[k];
  FluctuationRelaxation relax(r, 0.1, 0.1, 1, 1);
  s.add_external_force(relax);
  const auto steps = static_cast<std::int64_t>(std::round(1.0 / std::abs(r) / cfg.dt));
  s.run(steps);
  const double t = s.time(), decay = std::exp(-r * t), tol = std::abs(r) * cfg.dt;
  const Particles& p = s.particles();
  double qx = 0.0, qy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) qx += p.mass[i] * p.vx[i], qy += p.mass[i] * p.vy[i];
  EXPECT_NEAR(qx / kMass(), px, 1e-15) << "r = " << r;
  EXPECT_NEAR(qy / kMass(), py, 1e-15) << "r = " << r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int k = p.id[i];
    const double fluct_x = p.vx[i] - px / m_sum, fluct_y = p.vy[i] - py / m_sum;
    EXPECT_NEAR(fluct_x, (v[k][0] - px / m_sum) * decay, tol * std::abs(v[k][0] - px / m_sum) * decay) << "r = " << r << ", id " << k;
    EXPECT_NEAR(fluct_y, (v[k][1] - py / m_sum) * decay, tol * std::abs(v[k][1] - py / m_sum) * decay) << "r = " << r << ", id " << k;
  }
}

TEST(Mobility, AloneAFluctuationDecaysAsExpMinusRt) { expect_exponential(200.0); }
TEST(Mobility, ANegativeRateAmplifiesItAsExpPlusRt) { expect_exponential(-200.0); }

// 400 free particles of two masses in a 2 x 2 grid, no gravity, no contact, all at rest or
// all at 3σ in x: after 5/r the fluctuation about each cell's mean settles at σ per
// component, to the sampling error of 400 particles × 2 components × a few correlation
// times (about 3% in σ²) and the cell mean's share (1 − m_i / Σ_c m, 1% here); every cell's
// momentum stays what it was.
void expect_settles_at_noise(double v0) {
  const DemConfig cfg = config_for(0.9, 0.3, 0.05, 0.1, 0.1);
  DemSystem s(cfg);
  for (int k = 0; k < 400; ++k)
    s.add_particle({.x = 0.0025 + 0.005 * (k % 20), .y = 0.0025 + 0.005 * (k / 20), .d = 0.1 * kD,
                    .mass = (k % 2 ? 1.0 : 2.0) * kMass(), .vx = k % 2 ? v0 : -0.5 * v0});
  const double r = 400.0, sigma = 2e-3;
  FluctuationRelaxation kicks(r, 0.1, 0.1, 2, 2, sigma, cfg.dt);
  s.add_external_force(kicks);
  const auto cell_momentum = [&](int c) {
    double px = 0.0, py = 0.0;
    const Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (static_cast<int>(p.x[i] / 0.05) + 2 * static_cast<int>(p.y[i] / 0.05) == c) px += p.mass[i] * p.vx[i], py += p.mass[i] * p.vy[i];
    return std::pair{px, py};
  };
  const auto before = cell_momentum(0);
  s.run(static_cast<std::int64_t>(std::round(5.0 / r / cfg.dt)));
  double sum = 0.0, n = 0.0;
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) sum += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i], n += 2.0;
  EXPECT_NEAR(std::sqrt(sum / n), sigma, 0.04 * sigma) << "from v0 = " << v0;
  EXPECT_NEAR(cell_momentum(0).first, before.first, 1e-12 * kMass() * sigma) << "the kicks' cell mean is taken out";
  EXPECT_NEAR(cell_momentum(0).second, before.second, 1e-12 * kMass() * sigma);
}

TEST(Mobility, KicksHoldFreeParticlesAtTheNoiseFromRest) { expect_settles_at_noise(0.0); }
TEST(Mobility, KicksHoldFreeParticlesAtTheNoiseFromAbove) { expect_settles_at_noise(6e-3); }

// A run of `before` gas steps, checkpointed, loaded back and run `after` more.
std::unique_ptr<CfdDem> resumed_after(const DemSystem& bed, const GasConfig& gas, const CouplingConfig& cfg, int before, int after) {
  CfdDem first(bed, gas, cfg);
  for (int k = 0; k < before; ++k) first.step();
  const std::string path = (std::filesystem::temp_directory_path() / ("spa_mobility_ckpt_" + std::to_string(::getpid()))).string();
  first.save_checkpoint(path);
  std::unique_ptr<CfdDem> resumed = CfdDem::load_checkpoint(path, gas, cfg);
  std::filesystem::remove(path);
  for (int k = 0; k < after; ++k) resumed->step();
  return resumed;
}

TEST(Mobility, ACoupledBedIsUntouchedBeforeTheStartAndResumesThroughItBitwise) {
  const double d = 2e-3;
  const DemSystem bed = pour_bed(dem_config(0.06, 0.12, d, 2650.0), {.n = 400, .d = d, .rho_p = 2650.0});
  const GasConfig gas = gas_config(0.06, 0.12, 12, 24, d, 2.0);
  CfdDem plain(bed, gas, {});
  const CouplingConfig damped{.mobility = {.rate = 500.0, .from = 10.5 * plain.fluid_dt()}};
  CfdDem straight(bed, gas, damped);
  for (int k = 0; k < 10; ++k) plain.step(), straight.step();
  EXPECT_TRUE(same_state_bitwise(plain.dem().particles(), straight.dem().particles())) << "before mobility.from";
  plain.step(), straight.step();
  EXPECT_FALSE(same_state_bitwise(plain.dem().particles(), straight.dem().particles())) << "from mobility.from on";

  const std::unique_ptr<CfdDem> resumed = resumed_after(bed, gas, damped, 6, 14);
  for (int k = 0; k < 9; ++k) straight.step();
  EXPECT_TRUE(same_state_bitwise(resumed->dem().particles(), straight.dem().particles()));

  // The kicks too: they follow the DEM step count, which the checkpoint keeps.
  const CouplingConfig kicked{.mobility = {.rate = 500.0, .from = 2.5 * plain.fluid_dt(), .noise = 0.01}};
  CfdDem kicked_straight(bed, gas, kicked);
  const std::unique_ptr<CfdDem> kicked_resumed = resumed_after(bed, gas, kicked, 6, 6);
  for (int k = 0; k < 12; ++k) kicked_straight.step();
  EXPECT_TRUE(same_state_bitwise(kicked_resumed->dem().particles(), kicked_straight.dem().particles()));
  CfdDem damped_only(bed, gas, {.mobility = {.rate = 500.0, .from = 2.5 * plain.fluid_dt()}});
  for (int k = 0; k < 12; ++k) damped_only.step();
  EXPECT_FALSE(same_state_bitwise(kicked_straight.dem().particles(), damped_only.dem().particles())) << "the kicks act";
}

TEST(Mobility, ARateTooFastForTheStepIsRefused) {
  const double d = 2e-3;
  const DemSystem bed = pour_bed(dem_config(0.06, 0.12, d, 2650.0), {.n = 40, .d = d, .rho_p = 2650.0});
  const double too_fast = 0.2 / bed.config().dt;
  try {
    CfdDem s(bed, gas_config(0.06, 0.12, 12, 24, d, 2.0), {.mobility = {.rate = -too_fast}});
    FAIL() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("too fast for the DEM step"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CfdDem(bed, gas_config(0.06, 0.12, 12, 24, d, 2.0), {.mobility = {.rate = 1.0, .from = -1.0}}), ParameterError);
  EXPECT_THROW(CfdDem(bed, gas_config(0.06, 0.12, 12, 24, d, 2.0), {.mobility = {.rate = -1.0, .noise = 0.01}}), ParameterError)
      << "kicks without a relaxation to settle against";
}

}  // namespace
}  // namespace spa::test
