// The regression tier: a few numbers of tiny runs, stored with their provenance, so that a
// silent change of physics (a contact law, the gas solver, the coupling, the pour, the
// cohesion) fails a named test instead of drifting through the nightly unnoticed.
//
// Which numbers travel. A bubbling bed amplifies a difference in the last bit to percent
// within the run, and the pour already does: a -march=native build, which contracts a * b + c
// into FMAs and vectorizes Eigen's sums at its CPU's width, pours another packing and
// fluidizes another realization of the bed. Measured on the development machine (AMD EPYC,
// -march=znver3), the native build against a baseline x86-64 one (SPA_NATIVE=OFF): the
// Group D pour's area fraction 0.7738 against 0.7727, and at t = 0.02 s dP 1016.26 against
// 1006.14 Pa (+1.0%), H_L 0.013166 against 0.013324 m (-1.2%); Group A's H_L -0.4% at
// t = 0.05 s. So the stored numbers are the baseline x86-64 build's: SSE2 and no FMA, the
// same instructions, so the same bits, on any x86-64 CPU (with Debian 12's GCC 12, glibc 2.36
// and Eigen 3.4: glibc picks pow, exp and log variants by CPU at run time, and the three runs
// gave the same bits with its FMA variants and, under GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,
// its SSE2 ones). A build of that code path (SPA_REGRESSION_PORTABLE: SPA_NATIVE=OFF, or the
// portable twin that every SPA_NATIVE build also compiles, tests/CMakeLists.txt) reproduces
// every stored number to 1e-8; they are printed with 10 significant digits, so 1e-8 is far
// below any physical change and above the last digit. Every build, native ones included:
//   - what the inputs alone decide, to 1e-8: each row's t (the time step is set by the
//     contact time) and u0, and the bed's weight per area (meta.json's dP_weight), so that a
//     change of density, diameter, gravity, SPA's mass scaling, spring or inlet fails in any
//     build (the native and portable builds agree on them to the last bit);
//   - dP, H_L and the bed height within a band about the stored value: 6 standard deviations
//     of that value over nearby runs, the largest of six ensembles of 16 (contact.mu times
//     1 + j eps, j = 1..16, eps = 1e-12, 1e-9 and 1e-6, each in the native and the portable
//     build), rounded up to the percent. Beside each row: those sd, and how far the farthest
//     of the 96 runs and the native build's own run strays from the stored value. A band 0
//     leaves a value to the portable check alone: Group D's dP at t = 0.05 s, a bed come to
//     rest on its distributor, 5 Pa with an sd of 35-39%.
// So the portable check catches any change of the physics; a native build on an unknown CPU
// can only be held to the bands, which catch a bed that no longer fluidizes or collapses,
// not a 1% change of a drag law.
//
// Provenance: the `smoke` preset at m = 3, seed 1, run from the portable twin (baseline
// x86-64, GCC 12, Release) of the commit after 16172fb (2026-12-24, issue 30: the contact
// forces are summed in place within blocks of 1,024 particles and the dry pairs a vector at
// a time, so each particle's forces are added in another order; the same physics to
// round-off, which the beds amplify into another realization: against the numbers stored
// before, the portable build's values moved by 0.0 to 1.6 of the ensemble's sd (dP at row
// 2 -2.9%, sd 3.5%; the bed heights +0.3 to +0.7% and H_L at rows 4 and 5 -0.7 to -1.5% in
// the Group D beds, which share one pour; every value within its band, native and
// portable); before that, from a build with -DSPA_NATIVE=OFF at e87e2fd, whose solver,
// analysis and studies are cdc541a's (2026-12-24, issue 29: the stored numbers become the
// portable build's, the bands are added, and rows 4 are stored beside rows 2 and 5); before
// that, from the development machine's -march=native build, at the commit after
// 44421ef (2026-12-22: the bed's surface from its area-fraction profile, in place of the
// mean of column tops, which a splashed particle lifted: bed heights 0.2-1.0% lower,
// nothing else); before that, the commit after e760771 (2026-12-22: the pour ends when the
// bed is at rest by its kinetic energy, and the run continues the poured bed with its
// velocities and tangential springs instead of rebuilding it from positions: dP and H_L
// move in the 4th digit); before that, the commit after 682c099 (2026-12-22: the coupling
// averages voidage and drag over the scenarios' bandwidth, 15 d, in place of the gas cell
// alone; on the smoke beds, 7 cells wide, that is a wide kernel: dP at the top of the dry
// ramp fell 15%, 1201 to 1016 Pa, and the dry bed's height at t = 0.05 s 2%); before that,
// the commit after d91ec9f (2026-12-17: the pour feeds its falling lattice into the DEM row
// by row, the same pour to round-off, which a 300-particle bed turns into another
// realization of its packing: Group D's smoke bed went from area fraction 0.889, nearly
// crystalline, to 0.842, 2.6% taller, so dP at the top of the ramp fell 10% (Group A's:
// 0.852 to 0.854); before that, the commit after 2fa931e: the gas pressure solved by
// multigrid-preconditioned CG to 1e-10 in place of a direct LDLT, and the particles spread
// onto the grid row by row: round-off only, which the bubbling beds amplify to 0.4% (D) and
// 0.8% (A) in dP and 1e-4 in H_L by t = 0.05 s, while the wet plug keeps every printed
// digit; before that, 7f5acb1: the pour's times in units of t_g = sqrt(d'/g); 6d7675e: the
// 7 d mesh): each row of timeseries.csv is 0.01 s of the smoke protocol (row 2: t = 0.02 s,
// the top of Group D's ramp to 1.2 m/s; row 5: t = 0.05 s, u0 back at 0). When a change of
// physics is intended, rerun the smoke preset from a -DSPA_NATIVE=OFF build, replace the
// numbers, say why in the commit, and measure the bands again where the beds' spread may
// have changed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/run_record.hpp"
#include "studies/runner.hpp"

namespace spa::studies {
namespace {

namespace fs = std::filesystem;

constexpr bool kPortable = SPA_REGRESSION_PORTABLE;

struct Stored {
  std::size_t row;
  double t, u0, dP, H_L, bed_height;          // the portable build's: s, m/s, Pa, m, m
  double dP_band, H_L_band, bed_height_band;  // relative half-widths for any build; 0: none
};

bool near(double got, double stored, double relative) { return std::abs(got - stored) <= relative * std::abs(stored); }

void expect_regression(const std::string& scenario, double dP_weight, const std::vector<Stored>& stored) {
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
  const analysis::RunMeta meta = analysis::read_meta(r.dir + "/meta.json");
  fs::remove_all(out);
  constexpr double kDigits = 1e-8;
  EXPECT_PRED3(near, meta.dP_weight, dP_weight, kDigits) << scenario << ": the bed's weight per area, Pa";
  for (const Stored& s : stored) {
    ASSERT_LT(s.row, rows.size()) << scenario;
    const analysis::TimeseriesRow& got = rows[s.row];
    const std::string at = scenario + " row " + std::to_string(s.row) + ": ";
    EXPECT_PRED3(near, got.t, s.t, kDigits) << at << "t";
    EXPECT_PRED3(near, got.u0, s.u0, kDigits) << at << "u0";
    if (kPortable) {
      EXPECT_PRED3(near, got.dP, s.dP, kDigits) << at << "dP, bit for bit";
      EXPECT_PRED3(near, got.H_L, s.H_L, kDigits) << at << "H_L, bit for bit";
      EXPECT_PRED3(near, got.bed_height, s.bed_height, kDigits) << at << "bed height, bit for bit";
    }
    if (s.dP_band > 0) EXPECT_PRED3(near, got.dP, s.dP, s.dP_band) << at << "dP within its band";
    EXPECT_PRED3(near, got.H_L, s.H_L, s.H_L_band) << at << "H_L within its band";
    EXPECT_PRED3(near, got.bed_height, s.bed_height, s.bed_height_band) << at << "bed height within its band";
  }
}

// Beside each row: the sd of dP, H_L and bed height over the nearby runs; how far the
// farthest of them, or the native build's run, strayed from the values stored at cdc541a;
// and how far the native build's run strays from the values stored now (issue 30).
TEST(Regression, GroupDDrySmokeAtM3) {
  expect_regression("group_d_dry", 734.7147438737271,
                    {{2, 0.02008704084, 1.2, 976.6120952, 0.01336277016, 0.05316378383, 0.21, 0.07, 0.10},  // 3.5 1.0 1.6%; 7.6 2.5 3.7%; 4.7 1.5 0.1%
                     {4, 0.04008151466, 0.793478827, 436.7235308, 0.01403063514, 0.05364696554, 0.08, 0.05, 0.07},  // 1.3 0.8 1.1%; 3.7 2.6 2.5%; 1.3 0.6 0.2%
                     {5, 0.05007875158, 0, 6.954944719, 0.01411589383, 0.05369688917, 0, 0.07, 0.06}});  // 39 1.1 1.0%; 101 3.2 2.0%; 25 0.1 0.3%
}

TEST(Regression, GroupDWetSmokeAtM3) {
  expect_regression("group_d_wet", 734.7147438737271,
                    {{4, 0.04008151466, 0.793478827, 440.5154631, 0.01393759169, 0.05365953275, 0.16, 0.05, 0.06},  // 2.6 0.8 1.0%; 10 2.9 1.7%; 0.4 0.0 0.3%
                     {5, 0.05007875158, 0, 7.592434769, 0.01396655825, 0.05368238081, 0, 0.08, 0.08}});  // 35 1.2 1.2%; 210 4.6 2.4%; 45 1.1 0.4%
}

TEST(Regression, GroupABubblingSmokeAtM3) {
  expect_regression("group_a_bubbling", 22.15779954106628,
                    {{4, 0.04013538949, 0.01479691576, 18.50631329, 0.001975255354, 0.005907886085, 0.08, 0.03, 0.04},  // 1.2 0.4 0.6%; 2.9 1.0 1.3%; 0.9 0.4 0.8%
                     {5, 0.05006134603, 0, 17.91130276, 0.00193156665, 0.005905908732, 0.08, 0.03, 0.04}});  // 1.2 0.4 0.6%; 3.3 0.9 1.2%; 1.7 0.3 0.8%
}

}  // namespace
}  // namespace spa::studies
