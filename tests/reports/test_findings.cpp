// The u_mf findings table (reports/findings.hpp) on a constructed study with known
// answers: SPA errors of +8, +10 and +12% over three seeds give +10.0% ± 5.0% (Student t,
// 2 degrees of freedom: 4.30 · 0.02 / √3), the seeds' spread, the packing, W/d' and the
// gas cells the recorded inputs set up, tau/t_g' from the drag law; a scenario without a defluidization branch has no row.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "analysis/seed_statistics.hpp"
#include "analysis/vtk_particles.hpp"
#include "reports/findings.hpp"
#include "reports/verdicts.hpp"
#include "studies/settings.hpp"
#include "studies/scenario.hpp"

namespace spa::reports {
namespace {

using analysis::RunAnalysis, analysis::Study, analysis::t_quantile_975;

std::string nightly_inputs(const std::string& scenario) {
  studies::Settings s(studies::scenario_schema());
  s.load_file(SPA_SOURCE_DIR "/studies/scenarios/" + scenario + ".ini");
  s.set("bed.width=0.14");
  return s.write();
}

RunAnalysis run(const std::string& scenario, int m, int seed, double umf_fit, double umf_weight) {
  RunAnalysis r;
  r.id = {scenario, m, SpaMode::spa, RotationFrom::original, static_cast<std::uint64_t>(seed)};
  r.scenario = scenario;
  r.m = m;
  r.seed = seed;
  r.d = 1e-3;
  r.rho_p = 2500.0;
  r.mu_f = 1.75e-5;
  r.rho_f = 1.15;
  r.bed_width = 0.14;
  r.inputs = nightly_inputs(scenario);
  r.defluidization = {{0.0, 0.1, 1.0}};
  r.umf = analysis::UmfFit{.u_mf = umf_fit};
  r.umf_weight_line = analysis::UmfFit{.u_mf = umf_weight};
  r.packing.voidage = m == 1 ? 0.445 : 0.451;
  r.eps_mf = 0.44;
  r.fixed_bed_over_law = 0.9 + 0.1 * seed;
  return r;
}

TEST(Findings, TheUmfTableHasTheSpaErrorWithItsIntervalOverTheSeeds) {
  Study st;
  st.dir = "constructed";
  st.record.preset = "nightly";
  // Fit: errors +8, +10, +12%; weight line: +9, +10, +11% on other m = 1 values.
  const double u1[] = {0.70, 0.72, 0.68}, err[] = {0.08, 0.10, 0.12};
  const double w1[] = {0.70, 0.71, 0.69}, err_w[] = {0.09, 0.10, 0.11};
  for (int k = 0; k < 3; ++k) {
    st.runs.push_back(run("group_d_dry", 1, k + 1, u1[k], w1[k]));
    st.runs.push_back(run("group_d_dry", 3, k + 1, u1[k] * (1.0 + err[k]), w1[k] * (1.0 + err_w[k])));
    st.runs.back().inputs += "[mobility]\nrate = 300\nnoise = 0.002\n";  // the SPA beds kicked (mobility experiment)
  }
  RunAnalysis homogeneous = run("group_a_homogeneous", 1, 1, 0.0, 0.0);
  homogeneous.defluidization.clear();
  homogeneous.umf.reset();
  st.runs.push_back(homogeneous);

  const std::vector<UmfFinding> rows = umf_findings(st);
  ASSERT_EQ(rows.size(), 2u) << "group_d_dry at m = 1 and 3; no row without a branch";
  const UmfFinding &m1 = rows[0], &m3 = rows[1];
  EXPECT_EQ(m1.m, 1);
  EXPECT_EQ(m3.m, 3);
  EXPECT_EQ(m3.seeds, 3);
  EXPECT_NEAR(m3.error_fit.mean, 0.10, 1e-12);
  EXPECT_NEAR(m3.error_fit.sd, 0.02, 1e-12);
  EXPECT_NEAR(m3.error_fit.half95, t_quantile_975(2) * 0.02 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t_quantile_975(2), 4.3027, 1e-3);
  EXPECT_NEAR(m3.error_weight.mean, 0.10, 1e-12);
  EXPECT_NEAR(m3.error_weight.half95, t_quantile_975(2) * 0.01 / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(std::isnan(m1.error_fit.mean)) << "no error of m = 1 against itself";
  EXPECT_NEAR(m1.umf_fit.sd, 0.02, 1e-12);
  EXPECT_NEAR(m1.umf_weight.sd, 0.01, 1e-12);
  EXPECT_NEAR(m3.W_over_d, 140.0 / 3.0, 1e-9);
  EXPECT_EQ(m1.gas_cells, 20) << "0.14 m in the scenario's 7 mm cells";
  EXPECT_EQ(m3.gas_cells, 20) << "the same mesh at every m";
  EXPECT_EQ(m3.bandwidth, 0.015) << "the scenario's averaging length, recorded";
  EXPECT_EQ(m3.mobility_rate, 300.0) << "the mobility experiment's rate, recorded";
  EXPECT_EQ(m1.mobility_rate, 0.0);
  EXPECT_EQ(m3.mobility_noise, 0.002);
  EXPECT_EQ(m1.mobility_noise, 0.0);
  EXPECT_NEAR(m3.eps_0.mean, 0.451, 1e-12);
  // Ergun at zero slip: rho_p eps d² / (150 (1 − eps) μ_f) = 0.78238 s at eps_0 = 0.451, over
  // sqrt(d'/g) = 17.487 ms at m = 3; at m = 1 (eps_0 = 0.445), 0.76362 s over 10.096 ms.
  EXPECT_NEAR(m3.tau_over_tg.mean, 44.739, 1e-3);
  EXPECT_NEAR(m1.tau_over_tg.mean, 75.633, 1e-3);

  const std::string md = umf_findings_markdown(st, rows);
  for (const char* piece : {"| group_d_dry | 3 | 3 | 47 | 20 | 15 | 0.7699 ± 0.04813 | +10.0 ± 5.0% | ",
                            " | +10.0 ± 2.5% | ",
                            "| group_d_dry | 1 | 3 | 140 | 20 | 15 | 0.7 ± 0.04969 | - | ",
                            " | 0.02 / 0.01 | n/a | n/a | 1.1 ± 0.25 | 0.4450",
                            "| n/a | n/a | 1.1 ± 0.25 | 0.4510 ± 0.0000 | 0.440 ± 0.000 | n/a | n/a | n/a | n/a | 44.74 ± 0.00 | 300 | 2 |"})
    EXPECT_NE(md.find(piece), std::string::npos) << piece << "\n" << md;
}

// A linear branch dP = min(plateau, a (u0 + u_c)) from 2 u_mf down to 0, binned as the fit saw it.
std::vector<analysis::UmfSample> linear_branch(double a, double u_c, double plateau) {
  const double u_mf = plateau / a - u_c;
  std::vector<analysis::UmfSample> b;
  for (int i = 50; i >= 0; --i) {
    const double u0 = 2.0 * u_mf * i / 50.0;
    b.push_back({50.0 - i, u0, std::min(plateau, a * (u0 + u_c))});
  }
  return b;
}

TEST(Findings, TheStaticBedsLineWhereTheDragIsViscousOnly) {
  Study st;
  // Group A (d = 0.1 mm, rho_p = 800): Ergun's inertial term is 0.05% of β at u_mf = 4 mm/s.
  RunAnalysis a = run("group_a_bubbling", 1, 1, 62.0 / 14000.0 - 3e-4, 0.0);
  a.d = 1e-4;
  a.rho_p = 800.0;
  a.defluidization = linear_branch(14000.0, 3e-4, 62.0);
  // Group D (d = 1 mm) at u_mf = 0.7 m/s: 97%. The same straight branch gets no line.
  RunAnalysis d = run("group_d_dry", 1, 1, 0.7, 0.0);
  d.defluidization = linear_branch(7800.0 / 0.7, 0.0, 7800.0);
  st.runs = {a, d};
  const std::vector<UmfFinding> rows = umf_findings(st);
  ASSERT_EQ(rows.size(), 2u);
  const UmfFinding& ga = rows[0].scenario == "group_a_bubbling" ? rows[0] : rows[1];
  const UmfFinding& gd = rows[0].scenario == "group_a_bubbling" ? rows[1] : rows[0];
  EXPECT_NEAR(ga.static_slope.mean, 14000.0, 1e-6);
  EXPECT_NEAR(ga.static_intercept.mean, 4.2, 1e-9);
  EXPECT_TRUE(std::isnan(gd.static_slope.mean)) << gd.static_slope.mean;
  EXPECT_TRUE(std::isnan(gd.static_intercept.mean));
}

// Discs of d' = 0.6 mm on a square lattice, 50 columns of which every `keep`-th is kept, 20
// rows, in a 30 mm wide bed: the bulk window (1.8 mm in from walls, bottom and the profile's
// surface, 3 window_diameter(0.1 mm) for Group A at every m) holds 44 whole columns and 14
// whole rows, so its area fraction is π / (4 keep). The bed drifts, and its kept
// columns move up and down by v in turn (an even number of them in the window), so its
// velocity fluctuation is v there; the first column, outside the window, rises at 1 m/s.
analysis::Snapshot lattice(const std::filesystem::path& file, double t, int keep, double v = 0.0) {
  constexpr double d = 0.0006;
  Particles p;
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 50; col += keep)
      p.push_back({.x = (col + 0.5) * d, .y = (row + 0.5) * d, .d = d, .mass = 1.0, .vx = 0.3,
                   .vy = col == 0 ? 1.0 : col / keep % 2 ? -0.2 - v : -0.2 + v});
  analysis::write_particles_vtk(file.string(), p, 1, t);
  return {file.string(), t};
}

TEST(Findings, TheBulkOnTheWayDownIsReadFromEverySnapshotAfterTheHold) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("spa_collapse_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const double loose = 1.0 - 2.0 / 3.0 * std::numbers::pi / 8.0, dense = 1.0 - 2.0 / 3.0 * std::numbers::pi / 4.0;
  // Held at 0.03 m/s to 1 s, then down to 0 at 2 s; the snapshot at 0.5 s is the hold's.
  const auto bed = [&](int m, int seed) {
    RunAnalysis r = run("group_a_bubbling", m, seed, 0.004, 0.004);
    r.bed_width = 0.03;
    r.d = 1e-4;  // Group A's original
    r.t = {0.0, 0.5, 1.0, 1.5, 2.0};
    r.u0 = {0.03, 0.03, 0.03, 0.015, 0.0};
    r.u0_max = 0.03;
    const std::string name = std::to_string(m) + "_" + std::to_string(seed) + "_";
    r.particle_snapshots = {lattice(dir / (name + "0.vtk"), 0.5, 1), lattice(dir / (name + "1.vtk"), 1.0, 2),
                            lattice(dir / (name + "2.vtk"), 2.0, m == 1 ? 1 : 2, 0.00006 * seed)};
    return r;
  };
  Study st;
  st.dir = "constructed";
  st.runs = {bed(1, 1), bed(1, 2), bed(3, 1)};
  st.runs[0].particle_snapshots.insert(st.runs[0].particle_snapshots.begin() + 2, lattice(dir / "1_1_x.vtk", 1.75, 1));
  RunAnalysis held = bed(1, 1);  // a scenario that never defluidizes has no rows
  held.scenario = "group_a_homogeneous";
  held.id.scenario = held.scenario;
  held.defluidization.clear();
  st.runs.push_back(held);

  const std::vector<CollapsePoint> rows = collapse_findings(st);
  ASSERT_EQ(rows.size(), 3u);
  for (const CollapsePoint& p : rows) EXPECT_EQ(p.scenario, "group_a_bubbling");
  EXPECT_DOUBLE_EQ(rows[0].t, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].u0, 0.03);
  EXPECT_NEAR(rows[0].eps[0].mean, loose, 1e-12);
  EXPECT_EQ(rows[0].eps[0].n, 2);
  EXPECT_NEAR(rows[0].eps[1].mean, loose, 1e-12);
  EXPECT_EQ(rows[0].eps[2].n, 0) << "no m = 6 run";
  EXPECT_NEAR(rows[1].u0, 0.0075, 1e-15) << "between the samples at 1.5 and 2 s";
  EXPECT_EQ(rows[1].eps[0].n, 1);
  EXPECT_NEAR(rows[2].eps[0].mean, dense, 1e-12);
  EXPECT_NEAR(rows[2].eps[1].mean, loose, 1e-12);
  // Touching discs on a square lattice have four contacts; with every other column gone, two.
  EXPECT_DOUBLE_EQ(rows[0].Z[0].mean, 2.0);
  EXPECT_EQ(rows[0].Z[0].n, 2);
  EXPECT_DOUBLE_EQ(rows[2].Z[0].mean, 4.0);
  EXPECT_DOUBLE_EQ(rows[2].Z[1].mean, 2.0);
  EXPECT_EQ(rows[2].Z[2].n, 0);
  // v'/d' with the drift taken out: 0.06 mm/s on 0.6 mm discs, 0.12 mm/s for seed 2; none while still.
  EXPECT_NEAR(rows[2].v_over_d[1].mean, 0.1, 1e-12);
  EXPECT_NEAR(rows[2].v_over_d[0].mean, 0.15, 1e-12);
  EXPECT_NEAR(rows[0].v_over_d[0].mean, 0.0, 1e-10);  // round-off of the 0.3 m/s drift over 0.6 mm
  // v' about the mean of each 1.2 mm cell (two columns, two rows): at m = 1 a cell holds one
  // column going up and one going down, so v' is v with n − 1 = 3 of 4 (v · 2/√3); at m = 3
  // every cell holds one kept column, whose ±v is a flow from cell to cell: no fluctuation.
  EXPECT_NEAR(rows[2].v_prime[0].mean, 1.5 * 0.00006 * 2.0 / std::sqrt(3.0), 1e-10);
  EXPECT_NEAR(rows[2].v_prime[1].mean, 0.0, 1e-7);
  EXPECT_GT(rows[2].v_over_d[1].mean, 0.09) << "where v'/d' counts that flow";
  const std::string md = collapse_markdown(st, rows);
  EXPECT_NE(md.find("| group_a_bubbling | 2.00 | 0.0000 | 0.4764 ± 0.0000 | 0.7382 | n/a | 4.00 ± 0.00 | 2.00 | n/a | 0.15 ± 0.64 | 0.1 | n/a | 0.104 ± 0.44 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find(" v' (mm/s) m = 6 |"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(Findings, AStepsBulkOnTheWayDownIsReadAtEachHoldsLastSteadySnapshot) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("spa_collapse_steps_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const double loose = 1.0 - 2.0 / 3.0 * std::numbers::pi / 8.0, dense = 1.0 - 2.0 / 3.0 * std::numbers::pi / 4.0;
  // Two holds, 0.02 m/s over 1-2 s (steady from 1.5 s) and 0.01 m/s over 2-3.5 s at m = 1,
  // 2-2.6 s at m = 3: the same step at other times, so one row per step, not per time.
  const auto bed = [&](int m, double t_end_2) {
    RunAnalysis r = run("group_a_bubbling", m, 1, 0.004, 0.004);
    r.bed_width = 0.03;
    r.d = 1e-4;
    r.t = {0.0, 1.0, 2.0, t_end_2};
    r.u0 = {0.03, 0.02, 0.01, 0.01};
    r.u0_max = 0.03;
    r.holds = {{.u0 = 0.02, .t_start = 1.0, .t_end = 2.0, .t_steady = 1.5},
               {.u0 = 0.01, .t_start = 2.0, .t_end = t_end_2, .t_steady = 0.5 * (2.0 + t_end_2)}};
    const std::string name = std::to_string(m) + "_";
    // Before the steady half (1.2 s), in it (1.6 s: dense, then 1.9 s: loose, the last), in the second hold's.
    r.particle_snapshots = {lattice(dir / (name + "a.vtk"), 1.2, 1), lattice(dir / (name + "b.vtk"), 1.6, 1),
                            lattice(dir / (name + "c.vtk"), 1.9, 2), lattice(dir / (name + "d.vtk"), t_end_2, 1)};
    return r;
  };
  Study st;
  st.dir = "constructed";
  st.runs = {bed(1, 3.5), bed(3, 2.6)};
  const std::vector<CollapsePoint> rows = collapse_findings(st);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(std::isnan(rows[0].t));
  EXPECT_DOUBLE_EQ(rows[0].u0, 0.02);
  EXPECT_DOUBLE_EQ(rows[1].u0, 0.01);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(rows[0].eps[j].n, 1) << "one snapshot per hold and run";
    EXPECT_NEAR(rows[0].eps[j].mean, loose, 1e-12) << "the hold's last snapshot, not its first steady one";
    EXPECT_NEAR(rows[1].eps[j].mean, dense, 1e-12) << "m = 1 and m = 3 in one row at their own times";
  }
  const std::string md = collapse_markdown(st, rows);
  EXPECT_NE(md.find("| group_a_bubbling | hold | 0.02 |"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(Findings, OneSeedHasNoInterval) {
  const SeedMean one = seed_mean({0.1});
  EXPECT_EQ(one.mean, 0.1);
  EXPECT_TRUE(std::isnan(one.half95));
  const SeedMean none = seed_mean({std::nan(""), std::nan("")});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

}  // namespace
}  // namespace spa::reports
