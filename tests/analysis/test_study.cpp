// A results folder read back: a constructed run folder (meta.json with the run's inputs,
// timeseries.csv with a known defluidization curve and H_L history) gives the u_mf of the
// curve, Wen-Yu from the recorded inputs, and a breakthrough from H_L / H_bed that bed
// expansion alone does not trigger; unfinished runs are listed, not analysed; a bed whose
// dP never reaches its weight never fluidized; a control arm sees the original beds and its
// own; failed runs are listed with their diagnosis.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "analysis/run_record.hpp"
#include "analysis/study.hpp"
#include "analysis/vtk_particles.hpp"
#include "solver/params.hpp"

namespace spa::analysis {
namespace {

namespace fs = std::filesystem;

// u0: up to 1.2 m/s, hold, down to 0 at t = 5 s; dP = min(a u0 + b u0², W) with
// u_mf = 0.7 m/s; the bed doubles its height at t = 0.5 s (expansion, H_L/H unchanged);
// H_L / H then rises from 0.25 to 0.5 between t_mix and t_mix + 1.
// dP_weight: the weight per area meta.json records (W below: a fluidized bed; 0: unknown).
// With expands = true the bed's height follows u0 from t = 0.5 s on, H = 0.4 (1 + u0 / 1.2);
// u_mf moves the curve's kink.
// drag: the law the record names ("": none, as records the fixed-bed check cannot judge).
void write_run(const fs::path& dir, double t_mix, double dP_cap = 0.0, double dP_weight = 0.0,
               BedPacking packing = {}, double u_mf = 0.7, bool expands = false, const std::string& drag = "") {
  fs::create_directories(dir);
  // The inputs the analysis reads, as a run records them (the Group D particle in air).
  RunMeta meta;
  meta.inputs = "[bed]\nwidth = 0.5\nd = 1.0e-3\nrho_p = 2650\n[gas]\nrho_f = 1.15\nmu_f = 1.75e-5\n"
                "[analysis]\neps_bcl = 0.6,0.7,0.8\n" + (drag.empty() ? "" : "[coupling]\ndrag = " + drag + "\n");
  meta.revision = "abc";
  meta.build = "b1";
  meta.threads = 1;
  meta.wall_s = 12.5;
  meta.dP_weight = dP_weight;
  meta.packing = packing;
  std::ofstream(dir / "meta.json") << meta_json(meta);
  const double a = 1500.0 * 0.7 / u_mf, b = 900.0 * 0.49 / (u_mf * u_mf);  // the same weight W
  const double W = dP_cap > 0.0 ? dP_cap : a * u_mf + b * u_mf * u_mf;
  std::ofstream csv(dir / "timeseries.csv");
  csv << "t,u0,dP,H_L,bed_height\n";
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    const double u0 = t < 1.0 ? 1.2 * t : t < 3.0 ? 1.2 : 1.2 * (5.0 - t) / 2.0;
    const double H = t < 0.5 ? 0.4 : expands ? 0.4 * (1.0 + u0 / 1.2) : 0.8;
    const double ratio = 0.25 + 0.25 * std::clamp(t - t_mix, 0.0, 1.0);
    csv << t << ',' << u0 << ',' << std::min(a * u0 + b * u0 * u0, W) << ',' << ratio * H << ',' << H << '\n';
  }
}

TEST(Study, ReadsRunsAndMeasuresWhatTheyHold) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_" + std::to_string(::getpid()));
  fs::remove_all(base);
  write_run(base / "group_d_dry/spa_m1_seed1", 1.0);
  write_run(base / "group_d_dry/spa_m3_seed1", 2.0);
  write_run(base / "group_d_dry/spa_m3_rotation-representative_seed1", 2.0);  // another arm
  fs::create_directories(base / "group_d_dry/spa_m6_seed1");  // still running: no meta.json

  EXPECT_THROW(analyse_study(base.string()), ParameterError) << "no study.json and no preset";
  const Study st = analyse_study(base.string(), "nightly");
  EXPECT_EQ(st.record.preset, "nightly");
  ASSERT_EQ(st.runs.size(), 2u) << "the SPA runs";
  ASSERT_EQ(st.other_runs.size(), 1u);
  EXPECT_EQ(st.other_runs[0].id.rotation, RotationFrom::representative);
  EXPECT_EQ(st.builds(), std::vector<std::string>{"b1"});
  ASSERT_EQ(st.unfinished.size(), 1u);
  const RunAnalysis* m1 = st.find("group_d_dry", 1, 1);
  ASSERT_TRUE(m1 && m1->umf) << (m1 ? m1->umf_error : "no run");
  EXPECT_NEAR(m1->umf->u_mf, 0.7, 0.7 * 0.01);
  EXPECT_NEAR(m1->umf_wen_yu, 0.576, 0.002) << "from the recorded inputs: d = 1 mm, 2650 kg/m^3, air";
  EXPECT_DOUBLE_EQ(m1->wall_s, 12.5);
  // Expansion at 0.5 s doubles H_L but not H_L / H_bed: breakthrough only once mixing starts
  // (0.02 above 0.25 is 8% of the way, at t_mix + 0.08).
  ASSERT_TRUE(m1->mixing.t_breakthrough);
  EXPECT_NEAR(*m1->mixing.t_breakthrough, 1.08, 0.011);
  ASSERT_TRUE(st.find("group_d_dry", 3, 1)->mixing.t_breakthrough);
  EXPECT_NEAR(*st.find("group_d_dry", 3, 1)->mixing.t_breakthrough, 2.08, 0.011);
  EXPECT_EQ(st.seeds_of("group_d_dry", 3), std::vector<int>{1});
  EXPECT_TRUE(st.seeds_of("group_d_dry", 6).empty());
  EXPECT_FALSE(m1->never_fluidized) << "no recorded weight: not decided";
  EXPECT_FALSE(m1->umf_weight_line) << "nor a weight line";
  fs::remove_all(base);
}

// The weight the curve's plateau reaches: W = 1500 · 0.7 + 900 · 0.49 = 1491 Pa.
constexpr double kPlateau = 1491.0;

TEST(Study, ABedThatNeverCarriedItsWeightHasNoFitOnlyABound) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_bound_" + std::to_string(::getpid()));
  fs::remove_all(base);
  // Settled at eps_0 = 0.45 and 0.4 m; at u_mf on the way down the bed stands 0.8 m high
  // (write_run), so the same solids give eps_mf = 1 − 0.55 · 0.4 / 0.8 = 0.725.
  write_run(base / "group_d_dry/spa_m1_seed1", 1.0, 0.0, kPlateau, {.area_fraction = 0.825, .voidage = 0.45, .height = 0.4});
  // A coarse bed held at 1.2 m/s whose dP stops at 70% of its weight: the fixed-bed curve
  // flattens there, which a fit would read as a plateau at u_mf ≈ 0.6 m/s.
  write_run(base / "group_d_dry/naive_m3_seed1", 1.0, 0.7 * kPlateau, kPlateau);
  write_run(base / "group_d_dry/naive_m6_seed1", 1.0, 0.85 * kPlateau, kPlateau);
  const Study st = analyse_study(base.string(), "nightly");
  const RunAnalysis* m1 = st.find("group_d_dry", 1, 1);
  ASSERT_TRUE(m1);
  EXPECT_FALSE(m1->never_fluidized);
  EXPECT_NEAR(m1->dP_hold / m1->dP_weight, 1.0, 1e-9);
  ASSERT_TRUE(m1->umf) << m1->umf_error;
  ASSERT_TRUE(m1->umf_weight_line) << m1->umf_weight_line_error;
  EXPECT_NEAR(m1->umf_weight_line->u_mf, 0.7, 0.007) << "the fixed bed meets the recorded weight at u_mf";
  EXPECT_EQ(m1->umf_weight_line->plateau_dP, kPlateau);
  EXPECT_NEAR(m1->eps_mf, 0.725, 1e-12);

  const Study naive = control_arm(st, SpaMode::naive);
  EXPECT_EQ(naive.arm, SpaMode::naive);
  ASSERT_EQ(naive.runs.size(), 3u) << "m = 1 of SPA and the control's m = 3 and 6";
  EXPECT_EQ(naive.find("group_d_dry", 1, 1)->id.mode, SpaMode::spa);
  const RunAnalysis* n3 = naive.find("group_d_dry", 3, 1);
  ASSERT_TRUE(n3);
  EXPECT_EQ(n3->id.mode, SpaMode::naive);
  EXPECT_TRUE(n3->never_fluidized);
  EXPECT_DOUBLE_EQ(n3->u0_max, 1.2);
  EXPECT_FALSE(n3->umf) << "no fit of a fixed bed";
  EXPECT_FALSE(n3->defluidization.empty()) << "the branch is still there to plot";
  EXPECT_NE(n3->umf_error.find("never fluidized: at u0 = 1.2 m/s the gas carried 70% of its weight"), std::string::npos)
      << n3->umf_error;
  const RunAnalysis* n6 = naive.find("group_d_dry", 6, 1);
  EXPECT_FALSE(n6->never_fluidized) << "85% is above kFluidizedWeightFraction";
  EXPECT_TRUE(n6->umf);
  EXPECT_TRUE(std::isnan(n6->eps_mf)) << "no recorded packing";
  EXPECT_TRUE(control_arm(st, SpaMode::spa).find("group_d_dry", 3, 1) == nullptr) << "SPA holds no m = 3 here";
  fs::remove_all(base);
}

// A fixed bed must be a bed at rest: its slope at u_mf lies within kMaxFixedBedSlopeOverLaw
// of what the run's drag law gives its poured bed (eps_0 = 0.45, 0.1 m high, d = 1 mm: Ergun's
// slope at 0.7 m/s is 0.1 · (150 μ_f 0.55² / (0.45³ d²) + 3.5 ρ_f 0.55 · 0.7 / (0.45³ d)) =
// 2571.95 Pa s/m, against the curve's 1500 + 2 · 900 · 0.7 = 2760: 1.073). The same weight met
// at 0.07 m/s rises 27,600 Pa s/m against the law's 1041.45 there (26.5 times): the shape a wet
// plug falling back onto the distributor drew, a u_mf the nightly would have judged.
TEST(Study, AFixedBedSteeperThanTheDragLawAllowsIsNoFit) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_law_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const BedPacking poured{.area_fraction = 0.825, .voidage = 0.45, .height = 0.1};
  write_run(base / "group_d_wet/spa_m1_seed1", 1.0, 0.0, kPlateau, poured, 0.7, false, "ergun_wen_yu");
  write_run(base / "group_d_wet/spa_m3_seed1", 1.0, 0.0, kPlateau, poured, 0.07, false, "ergun_wen_yu");
  const Study st = analyse_study(base.string(), "nightly");
  const RunAnalysis *m1 = st.find("group_d_wet", 1, 1), *m3 = st.find("group_d_wet", 3, 1);
  ASSERT_TRUE(m1 && m1->umf) << (m1 ? m1->umf_error : "no run");
  EXPECT_NEAR(m1->fixed_bed_over_law, 1.0731, 0.003);
  EXPECT_TRUE(m1->umf_weight_line) << m1->umf_weight_line_error;
  ASSERT_TRUE(m3);
  EXPECT_FALSE(m3->umf) << "u_mf " << m3->umf->u_mf;
  EXPECT_FALSE(m3->umf_weight_line) << "the weight line meets the same branch";
  EXPECT_NEAR(m3->fixed_bed_over_law, 26.5, 1.0) << "the binned branch's kink lies within a bin of 0.07 m/s";
  EXPECT_EQ(m3->umf_error.rfind("u_mf fit: below u_mf dP rises ", 0), 0u) << m3->umf_error;
  EXPECT_NE(m3->umf_error.find(" times as steeply as the drag law gives this bed at rest (voidage 0.450, 0.1 m high)"),
            std::string::npos)
      << m3->umf_error;
  EXPECT_NE(m3->umf_weight_line_error.find("u_mf by the weight line:"), std::string::npos) << m3->umf_weight_line_error;
  int shown = 0;
  for (const MetricRow& row : study_metrics(st))
    if (row.name == "fixed-bed slope / drag law's at rest") shown += row.m;
  EXPECT_EQ(shown, 1 + 3) << "the report shows the ratio of both, the refused one too";
  fs::remove_all(base);
}

// Issue 32: the smoke preset's Group A m = 6 bed, 75 discs of 0.6 mm in a bed 5.26 mm
// high, read an area fraction of 1.0941. Equal discs pass the hexagonal 0.9069 only by
// overlapping every neighbour by 1 − sqrt(0.9069 / 1.0941) = 9.0% of d'; its window, 3 × 6 d
// above the floor and below the surface, is 5.26 − 3.6 = 1.66 mm, 2.8 d' tall.
TEST(Study, AnAreaFractionAboveTheHexagonalLimitIsFlaggedWithItsCause) {
  RunAnalysis r;
  r.id.m = r.m = 6;
  r.d = 1e-4;
  r.packing = {.area_fraction = 1.0941, .voidage = 0.2706, .coordination = 3.0, .height = 5.26e-3};
  const std::string flag = packing_flag(r);
  for (const char* piece : {"area fraction 1.0941 is above the hexagonal limit 0.9069", "overlapping every neighbour by 9.0% of d'",
                            "window is 2.8 d' tall (1.66 mm)", "eps_0 of this bed is not measured"})
    EXPECT_NE(flag.find(piece), std::string::npos) << piece << "\n" << flag;
  r.packing.area_fraction = 0.8586;
  EXPECT_EQ(packing_flag(r), "");
  r.packing.area_fraction = kHexagonalAreaFraction;
  EXPECT_EQ(packing_flag(r), "") << "the limit itself is a packing";
}

// A snapshot of discs of d' = 2 mm on a square lattice filling the 0.5 m wide bed, 30 rows:
// its bulk window (18 mm from walls, bottom and surface: 3 window_diameter(1 mm), the same
// for every m) holds whole lattice cells, and the profile's surface is the lattice's top
// (60 mm, ten 6 mm slabs), so the area fraction is π/4 and the voidage 1 − (2/3)(π/4).
void write_square_lattice(const fs::path& file, double time) {
  constexpr double d = 0.002;
  Particles p;
  for (int row = 0; row < 30; ++row)
    for (int col = 0; col < 250; ++col) p.push_back({.x = (col + 0.5) * d, .y = (row + 0.5) * d, .d = d, .mass = 1.0});
  write_particles_vtk(file.string(), p, 1, time);
}

// The voidage on the way down is read at one u0 for every m: the original's u_mf (0.7 m/s)
// and half of it, not at each run's own u_mf (0.84 m/s for the m = 3 bed here, +20%), where
// its expanding bed would read looser.
TEST(Study, EpsMfIsReadAtTheOriginalsUmfForEveryM) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_common_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const BedPacking poured{.area_fraction = 0.825, .voidage = 0.45, .height = 0.4};
  write_run(base / "group_d_dry/spa_m1_seed1", 1.0, 0.0, kPlateau, poured, 0.7, true);
  write_run(base / "group_d_dry/spa_m3_seed1", 1.0, 0.0, kPlateau, poured, 0.84, true);
  const Study st = analyse_study(base.string(), "nightly");
  const RunAnalysis *m1 = st.find("group_d_dry", 1, 1), *m3 = st.find("group_d_dry", 3, 1);
  ASSERT_TRUE(m1->umf && m3->umf);
  EXPECT_NEAR(m3->umf->u_mf, 0.84, 0.01);
  const auto eps_at = [](double u) { return 1.0 - 0.55 * 0.4 / (0.4 * (1.0 + u / 1.2)); };
  for (const RunAnalysis* r : {m1, m3}) {
    EXPECT_DOUBLE_EQ(r->u0_ref, m1->umf->u_mf) << "m = " << r->m;
    EXPECT_NEAR(r->eps_mf, eps_at(0.7), 0.003) << "m = " << r->m;
    EXPECT_NEAR(r->eps_half, eps_at(0.35), 0.003) << "m = " << r->m;
  }
  EXPECT_GT(eps_at(0.84) - eps_at(0.7), 0.02) << "what reading m = 3 at its own u_mf would have added";
  fs::remove_all(base);
}

// A stepped run's u_mf comes from its holds (holds.csv), one point each, not from the time
// series: here the series' curve has its kink at 0.7 m/s and the holds' at 0.8 m/s
// (plateau 1,000 Pa, fixed bed 1,250 Pa s/m · u0), one of them flagged unsteady.
TEST(Study, ASteppedRunsUmfIsFittedToItsHolds) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_holds_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const fs::path dir = base / "group_d_dry/spa_m1_seed1";
  write_run(dir, 1.0);
  std::vector<Hold> holds;
  for (double u : {1.1, 1.0, 0.9, 0.85, 0.7, 0.6, 0.5, 0.4})
    holds.push_back({.u0 = u, .t_start = 5.0 - u, .t_end = 5.1 - u, .n = 50, .dP = std::min(1250.0 * u, 1000.0),
                     .steady = u != 0.9});
  std::ofstream(dir / "holds.csv") << holds_csv(holds);
  const Study st = analyse_study(base.string(), "nightly");
  const RunAnalysis* r = st.find("group_d_dry", 1, 1);
  ASSERT_TRUE(r && r->umf) << (r ? r->umf_error : "no run");
  EXPECT_EQ(r->holds.size(), 8u);
  EXPECT_EQ(r->defluidization.size(), 8u) << "one point per hold";
  EXPECT_NEAR(r->umf->u_mf, 0.8, 1e-6);
  int unsteady = -1;
  for (const MetricRow& row : study_metrics(st))
    if (row.name == "holds not steady") unsteady = static_cast<int>(row.value);
  EXPECT_EQ(unsteady, 1);
  fs::remove_all(base);
}

// The hexagonal order of a bulk (Bulk::psi6, six_share) on lattices of touching discs of
// d = 1 mm filling a 40 mm wide box: a triangular one is perfectly ordered, turned by 10°
// too (|ψ6| does not see the orientation); a square one has four neighbours in the shell,
// whose exp(6iθ) cancel, so psi6 = 0 and no particle has six.
ParticleSnapshot disc_lattice(bool triangular, double turn) {
  ParticleSnapshot s;
  const double d = 1e-3, width = 0.04, row = triangular ? d * std::sqrt(3.0) / 2.0 : d;
  const double c = std::cos(turn), sn = std::sin(turn), cx = 0.5 * width, cy = 0.03;
  for (int j = -45; j < 45; ++j)
    for (int i = -30; i < 30; ++i) {
      const double x0 = (i + (triangular && j % 2 != 0 ? 0.5 : 0.0)) * d, y0 = j * row;
      const double x = cx + c * x0 - sn * y0, y = cy + sn * x0 + c * y0;
      if (x < 0.5 * d || x > width - 0.5 * d || y < 0.5 * d || y > 0.06) continue;
      s.x.push_back(x);
      s.y.push_back(y);
      s.d.push_back(d);
      s.vx.push_back(0.0);
      s.vy.push_back(0.0);
      s.half_set.push_back(0);
    }
  return s;
}

TEST(Study, TheBulksHexagonalOrderIsOneOnATriangularLatticeAndZeroOnASquareOne) {
  for (double turn : {0.0, 10.0 * std::numbers::pi / 180.0}) {
    const Bulk b = measure_bulk(disc_lattice(true, turn), 0.04, 0.0);
    EXPECT_NEAR(b.psi6, 1.0, 1e-9) << "turned by " << turn << " rad";
    EXPECT_NEAR(b.six_share, 1.0, 1e-12);
  }
  const Bulk square = measure_bulk(disc_lattice(false, 0.0), 0.04, 0.0);
  EXPECT_NEAR(square.psi6, 0.0, 1e-9);
  EXPECT_EQ(square.six_share, 0.0);
  EXPECT_NEAR(square.coordination, 4.0, 1e-12) << "the contacts, counted by the same neighbour search";
}

TEST(Study, TheDefluidizedBedsBulkIsMeasuredAsThePourWas) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_end_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const BedPacking poured{.area_fraction = 0.825, .voidage = 0.45, .height = 0.4};
  // write_run's u0 falls to u_mf = 0.7 m/s at t = 3.83 s and to 0 at t = 5 s.
  write_run(base / "group_d_dry/spa_m1_seed1", 1.0, 0.0, kPlateau, poured);
  write_square_lattice(base / "group_d_dry/spa_m1_seed1/particles_0000.vtk", 2.0);
  write_square_lattice(base / "group_d_dry/spa_m1_seed1/particles_0001.vtk", 5.0);
  write_run(base / "group_d_dry/spa_m3_seed1", 1.0, 0.0, kPlateau, poured);
  write_square_lattice(base / "group_d_dry/spa_m3_seed1/particles_0000.vtk", 3.0);  // still fluidized
  const Study st = analyse_study(base.string(), "nightly");
  EXPECT_NEAR(st.find("group_d_dry", 1, 1)->eps_end, 1.0 - 2.0 / 3.0 * std::numbers::pi / 4.0, 1e-9);
  EXPECT_TRUE(std::isnan(st.find("group_d_dry", 3, 1)->eps_end)) << "no snapshot below u_mf";
  fs::remove_all(base);
}

TEST(Study, FailedRunsAreListedWithTheirDiagnosisAndTheirArm) {
  const fs::path base = fs::temp_directory_path() / ("spa_study_failed_" + std::to_string(::getpid()));
  fs::remove_all(base);
  write_run(base / "group_a_bubbling/spa_m1_seed1", 1.0);
  write_run(base / "group_a_bubbling/spa_m6_seed1", 1.0);
  fs::create_directories(base / "group_a_bubbling/naive_m6_seed1");
  std::ofstream(base / "group_a_bubbling/naive_m6_seed1/failed.json")
      << failure_json({.build = "b2", .input_hash = "h", .error = "DEM blow-up at t = 0.03 s", .failed = "now"});
  const Study st = analyse_study(base.string(), "nightly");
  ASSERT_EQ(st.failed.size(), 1u);
  EXPECT_TRUE(st.unfinished.empty()) << "a failed run is not an unfinished one";
  EXPECT_EQ(st.failed[0].id.mode, SpaMode::naive);
  EXPECT_EQ(st.failed[0].error, "DEM blow-up at t = 0.03 s");
  EXPECT_EQ(st.builds(), (std::vector<std::string>{"b1", "b2"})) << "a failure of another build is part of the set";
  EXPECT_EQ(st.failure("group_a_bubbling", 6, 1), nullptr) << "SPA's m = 6 ran";
  const Study naive = control_arm(st, SpaMode::naive);
  ASSERT_NE(naive.failure("group_a_bubbling", 6, 1), nullptr);
  EXPECT_EQ(naive.seeds_of("group_a_bubbling", 6), std::vector<int>{1}) << "so the verdicts can say why it is missing";
  EXPECT_EQ(naive.find("group_a_bubbling", 6, 1), nullptr);

  // A finished run whose time series was emptied (issue 32): listed as failed with the
  // reason, and the rest of the study is still read.
  std::ofstream(base / "group_a_bubbling/spa_m6_seed1/timeseries.csv", std::ios::trunc);
  const Study emptied = analyse_study(base.string(), "nightly");
  EXPECT_EQ(emptied.runs.size(), 1u) << "m = 1 still read";
  ASSERT_NE(emptied.failure("group_a_bubbling", 6, 1), nullptr);
  EXPECT_EQ(emptied.failure("group_a_bubbling", 6, 1)->error.rfind("its outputs cannot be read: ", 0), 0u)
      << emptied.failure("group_a_bubbling", 6, 1)->error;
  fs::remove_all(base);
}

}  // namespace
}  // namespace spa::analysis
