// The regression tier: a few numbers of tiny runs, stored with their provenance, so that a
// silent change of physics (a contact law, the gas solver, the coupling, the pour, the
// cohesion) fails a named test instead of drifting through the nightly unnoticed.
//
// Provenance: the `smoke` preset at m = 3, seed 1, run by `spa-validate run … --preset smoke`
// at the commit after 44421ef (2026-12-22: the bed's surface from its area-fraction profile,
// in place of the mean of column tops, which a splashed particle lifted: bed heights 0.2-1.0%
// lower, nothing else); before that, the commit after e760771 (2026-12-22: the pour ends when the bed is at rest by its
// kinetic energy, and the run continues the poured bed with its velocities and tangential
// springs instead of rebuilding it from positions: dP and H_L move in the 4th digit); before
// that, the commit after 682c099 (2026-12-22: the coupling averages voidage and drag over the
// scenarios' bandwidth, 15 d, in place of the gas cell alone; on the smoke beds, 7 cells
// wide, that is a wide kernel: dP at the top of the dry ramp fell 15%, 1201 to 1016 Pa,
// and the dry bed's height at t = 0.05 s 2%); before that, the commit after d91ec9f
// (2026-12-17: the pour feeds its falling lattice into the DEM
// row by row, the same pour to round-off, which a 300-particle bed turns into another
// realization of its packing: Group D's smoke bed went from area fraction 0.889, nearly
// crystalline, to 0.842, 2.6% taller, so dP at the top of the ramp fell 10% (Group A's:
// 0.852 to 0.854); before that,
// the commit after 2fa931e: the gas pressure solved by multigrid-preconditioned
// CG to 1e-10 in place of a direct LDLT, and the particles spread onto the grid row by row:
// round-off only, which the bubbling beds amplify to 0.4% (D) and 0.8% (A) in dP and 1e-4
// in H_L by t = 0.05 s, while the wet plug keeps every printed digit; before that, 7f5acb1:
// the pour's times in units of t_g = sqrt(d'/g); 6d7675e: the 7 d mesh) on the
// development machine (x86-64, GCC 12, -march=native,
// Release), last row of each run's timeseries.csv (t = 0.05 s: u0 back at 0 after the
// smoke protocol), and for the dry bed also its third row (t = 0.02 s, at the top of the
// ramp to 1.2 m/s). The
// values are printed with 10 significant digits, so the tolerance is 1e-8 relative: far
// below any physical change, above the last printed digit. When a change of physics is
// intended, rerun the smoke preset, replace the numbers and say why in the commit.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "analysis/run_record.hpp"
#include "studies/runner.hpp"

namespace spa::studies {
namespace {

namespace fs = std::filesystem;

struct Stored {
  std::size_t row;
  double t, dP, H_L, bed_height;  // s, Pa, m, m
};

void expect_regression(const std::string& scenario, const std::vector<Stored>& stored) {
  const fs::path out = fs::temp_directory_path() / ("spa_regression_" + scenario + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  RunRequest q;
  q.scenario_file = SPA_SOURCE_DIR "/studies/scenarios/" + scenario + ".ini";
  q.preset_file = SPA_SOURCE_DIR "/studies/presets/smoke.ini";
  q.spa = SpaScaling{.m = 3};
  q.out_dir = out.string();
  const RunReport r = run_scenario(q);
  ASSERT_EQ(r.status, RunStatus::completed);
  const std::vector<analysis::TimeseriesRow> rows = analysis::read_timeseries(r.dir + "/timeseries.csv");
  fs::remove_all(out);
  for (const Stored& s : stored) {
    ASSERT_LT(s.row, rows.size()) << scenario;
    const analysis::TimeseriesRow& got = rows[s.row];
    const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-8 * std::abs(b); };
    EXPECT_PRED2(near, got.t, s.t) << scenario << " row " << s.row << ": t";
    EXPECT_PRED2(near, got.dP, s.dP) << scenario << " row " << s.row << ": dP";
    EXPECT_PRED2(near, got.H_L, s.H_L) << scenario << " row " << s.row << ": H_L";
    EXPECT_PRED2(near, got.bed_height, s.bed_height) << scenario << " row " << s.row << ": bed height";
  }
}

TEST(Regression, GroupDDrySmokeAtM3) {
  expect_regression("group_d_dry", {{2, 0.02008704084, 1016.264993, 0.0131660839, 0.052977838}, {5, 0.05007875158, 5.057554078, 0.01405933227, 0.05365685562}});
}

TEST(Regression, GroupDWetSmokeAtM3) {
  expect_regression("group_d_wet", {{5, 0.05007875158, 5.119845816, 0.01402040284, 0.05387336562}});
}

TEST(Regression, GroupABubblingSmokeAtM3) {
  expect_regression("group_a_bubbling", {{5, 0.05006134603, 17.9674591, 0.001921890222, 0.005862481814}});
}

}  // namespace
}  // namespace spa::studies
