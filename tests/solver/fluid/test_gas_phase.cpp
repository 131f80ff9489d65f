// The gas phase alone, against analytic flows: an empty column with free-slip walls carries
// uniform plug flow with no pressure drop beyond the gas's own weight; with no-slip walls
// the flow develops into plane Poiseuille flow; at steady state outflow equals inflow.

#include <gtest/gtest.h>

#include <cmath>

#include "solver/fluid/gas_phase.hpp"
#include "solver/params.hpp"

namespace spa {
namespace {

GasConfig column(SideWall walls, double u0) {
  GasConfig c;
  c.width = 0.02;
  c.height = 0.1;
  c.nx = 20;
  c.ny = 50;
  c.walls = walls;
  c.inlet = {{{0.0, u0}}};
  return c;
}

TEST(GasPhase, FreeSlipColumnCarriesPlugFlowWithoutPressureDrop) {
  const double u0 = 0.05;
  GasPhase gas(column(SideWall::free_slip, u0));
  for (int k = 0; k < 200; ++k) gas.step(5e-3, {});
  for (double v : gas.v()) EXPECT_NEAR(v, u0, 1e-9);
  for (double u : gas.u()) EXPECT_NEAR(u, 0.0, 1e-9);
  EXPECT_NEAR(gas.pressure_drop(0.1), 0.0, 1e-8) << "Pa, with the gas's hydrostatic head removed";
  // The raw pressure is the gas's hydrostatic head: ρ_f |g| (H − y) at the lowest centres.
  EXPECT_NEAR(gas.p()[gas.cell(0, 0)], 1.15 * 9.81 * (0.1 - 0.001), 1e-8);
}

TEST(GasPhase, NoSlipColumnDevelopsPlanePoiseuilleFlow) {
  // Re = U W / ν = 13: the entrance length 0.05 Re W ≈ 13 mm is well below the probe
  // height of 80 mm. The slowest viscous mode decays in (W/π)²/ν ≈ 2.7 s; run 15 s.
  const double u0 = 0.01, w = 0.02;
  const GasConfig c = column(SideWall::no_slip, u0);
  GasPhase gas(c);
  for (int k = 0; k < 1500; ++k) gas.step(1e-2, {});
  const int j = 40;  // y-face at 80 mm
  double worst = 0.0;
  for (int i = 0; i < gas.nx(); ++i) {
    const double x = (i + 0.5) * w / gas.nx();
    const double s = 2.0 * x / w - 1.0;
    const double exact = 1.5 * u0 * (1.0 - s * s);
    worst = std::max(worst, std::abs(gas.v()[gas.yface(i, j)] - exact));
  }
  EXPECT_LT(worst, 0.02 * 1.5 * u0) << "largest deviation from the parabola, relative to its peak";
  EXPECT_NEAR(gas.outflow(), gas.inflow(), 1e-8 * gas.inflow()) << "mass conservation at steady state";
  // Past the entrance the pressure falls at the plane-Poiseuille rate G = 12 μ U / W². The
  // discrete rate is lower by 1 + 2/N² (N = 20 cells across: 0.50%): the wall's mirrored
  // ghost (v = −v_0) adds G dx² / (8 μ) to the profile, and its mean over the cell centres
  // G dx² / (24 μ), against W² / 12 for the parabola. Measured from 40 to 90 mm: 5e-5 above
  // the discrete rate (from 30 mm: 3.8e-4, the entrance's excess not yet gone); 5e-4 fails a
  // 0.1% change of the viscosity or of the wall term.
  const double exact = 12.0 * c.mu_f * u0 / (w * w), discrete = exact / (1.0 + 2.0 / (c.nx * c.nx));
  const double gradient = (gas.pressure_drop(0.09) - gas.pressure_drop(0.04)) / 0.05;
  EXPECT_NEAR(gradient, discrete, 5e-4 * discrete) << "Pa/m; analytic " << exact;
}

TEST(GasPhase, OverfilledCellIsAnErrorNamingTheCell) {
  GasPhase gas(column(SideWall::no_slip, 0.01));
  std::vector<double> eps(static_cast<std::size_t>(gas.nx() * gas.ny()), 0.5);
  eps[gas.cell(3, 7)] = -0.1;
  try {
    gas.set_voidage(eps);
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("(3, 7)"), std::string::npos) << e.what();
  }
}

TEST(GasPhase, TooLargeAStepIsRefused) {
  GasPhase gas(column(SideWall::no_slip, 1.0));
  gas.step(1e-4, {});
  EXPECT_THROW(gas.step(1.0, {}), SimulationError);
}

TEST(InletTable, InterpolatesLinearlyAndHoldsBeyondTheEnds) {
  const InletTable t{{{0.0, 0.0}, {0.26, 1.2}, {3.23, 1.2}, {5.23, 0.0}}};
  EXPECT_DOUBLE_EQ(t.at(-1.0), 0.0);
  EXPECT_NEAR(t.at(0.13), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(t.at(2.0), 1.2);
  EXPECT_NEAR(t.at(4.23), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(t.at(9.0), 0.0);
  EXPECT_THROW((InletTable{{{1.0, 0.1}, {0.5, 0.2}}}.validate()), ParameterError);
}

}  // namespace
}  // namespace spa
