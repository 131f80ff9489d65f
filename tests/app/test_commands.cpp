// The analysis subcommands end to end on files: a defluidization CSV gives u_mf; voidage
// snapshots give bubbles.csv and histogram.csv; bad input names the file.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "analysis/json.hpp"
#include "analysis/run_record.hpp"
#include "analysis/study.hpp"
#include "analysis/vtk.hpp"
#include "solver/params.hpp"
#include "app/commands.hpp"
#include "tests/scratch.hpp"

namespace spa::app {
namespace {

namespace fs = std::filesystem;

// The number after `"key": ` in the JSON text `out`; NaN, which no EXPECT_NEAR accepts, when
// the key is missing.
double json_value(const std::string& out, const std::string& key) {
  const std::string tag = "\"" + key + "\": ";
  const std::size_t at = out.find(tag);
  return at == std::string::npos ? std::nan("") : std::stod(out.substr(at + tag.size()));
}

fs::path scratch(const std::string& name) {
  static const spa::testing::ScratchDir dir("spa_cmd");
  const fs::path p = dir.path() / name;
  fs::create_directories(p);
  return p;
}

TEST(UmfCommand, ReportsUmfOfASyntheticDefluidizationCurve) {
  // Plateau 7800 Pa; fixed bed dP = a u0 + b u0² with a = 6000, b = 9231 so that it meets
  // the plateau at u0 = 0.65 m/s (6000 · 0.65 + 9231 · 0.4225 = 7800).
  const fs::path dir = scratch("umf");
  std::ofstream csv(dir / "run.csv");
  csv << "t,u0,dP,H_L\n";
  for (int k = 0; k <= 40; ++k) {
    const double u0 = 1.2 * (1.0 - k / 40.0);
    const double dp = std::min(7800.0, 6000.0 * u0 + 9231.0 * u0 * u0);
    csv << k * 0.05 << ',' << u0 << ',' << dp << ",0.1\n";
  }
  csv.close();
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_umf({(dir / "run.csv").string(), "--json"}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const auto at = out.find("\"u_mf\": ");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NEAR(std::stod(out.substr(at + 8)), 0.65, 0.02 * 0.65) << out;
  // The weight-line estimator, given the weight: the same u_mf on this calm curve.
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_umf({(dir / "run.csv").string(), "--weight", "7800"}), 0);
  const std::string weighed = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(weighed.find("plateau dP        7800 Pa  (the given weight"), std::string::npos) << weighed;
  EXPECT_NE(weighed.find("u_mf              0.649"), std::string::npos) << weighed;  // 9231 is 9230.77 rounded
  EXPECT_THROW(run_umf({(dir / "run.csv").string(), "--weight", "-1"}), ParameterError);
  fs::remove_all(dir);
}

TEST(UmfCommand, MissingFileIsNamed) {
  try {
    run_umf({"/nonexistent/run.csv"});
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/run.csv"), std::string::npos) << e.what();
  }
}

// Issue 32: what is wrong, in the user's words, not the function's name.
TEST(UmfCommand, AFitThatCannotBeMadeSaysWhyWithoutInternalNames) {
  const fs::path dir = scratch("umf_short");
  std::ofstream csv(dir / "run.csv");
  csv << "t,u0,dP,H_L\n0,0.3,10,0.1\n1,0.2,8,0.1\n2,0.1,4,0.1\n";
  csv.close();
  try {
    run_umf({(dir / "run.csv").string()});
    FAIL() << "three points fitted";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("u_mf fit: 3 points"), std::string::npos) << what;
    EXPECT_EQ(what.find("fit_umf"), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

TEST(BubblesCommand, WritesBubblesAndHistogramFromSnapshots) {
  // A 40 x 120 field, 5 mm cells: dense phase 0.4 below y = 0.45 m, freeboard above, and a
  // bubble of diameter 50 mm rising at 0.5 m/s over three snapshots 0.02 s apart.
  const fs::path dir = scratch("bubbles");
  std::vector<std::string> files;
  for (int k = 0; k < 3; ++k) {
    analysis::ScalarField f;
    f.nx = 40;
    f.ny = 120;
    f.dx = f.dy = 0.005;
    f.x0 = f.y0 = 0.0025;
    f.name = "voidage";
    f.location = analysis::Location::cells;
    f.values.resize(40 * 120);
    const double yc = 0.15 + 0.5 * 0.02 * k;
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const double x = f.x0 + i * f.dx, y = f.y0 + j * f.dy;
        const bool bubble = std::hypot(x - 0.1, y - yc) < 0.025;
        f.values[static_cast<std::size_t>(j * f.nx + i)] = y > 0.45 ? 1.0 : (bubble ? 0.95 : 0.4);
      }
    files.push_back((dir / ("snap" + std::to_string(k) + ".vtk")).string());
    analysis::write_vtk_scalar(files.back(), f, k % 2 == 1);
  }
  std::vector<std::string> args = files;
  for (const char* a : {"--dt", "0.02", "--eps-bcl", "0.7", "--out"}) args.emplace_back(a);
  args.push_back((dir / "out").string());
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_bubbles(args), 0);
  ::testing::internal::GetCapturedStdout();

  std::ifstream rows(dir / "out" / "bubbles.csv");
  std::string header, line;
  std::getline(rows, header);
  // The first ten columns as before; the track's fit and the step velocity after them.
  EXPECT_EQ(header, "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b,u_b_se,u_b_step");
  int n = 0;
  double u_b = NAN, u_b_step = NAN, d_b = 0.0;
  while (std::getline(rows, line)) {
    ++n;
    std::vector<std::string> cells;
    std::stringstream ss(line + ",");  // keep an empty last field
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 12u) << line;
    EXPECT_EQ(cells[4], "0") << "one track";
    d_b = std::stod(cells[8]);
    u_b = std::stod(cells[9]);
    if (!cells[11].empty()) u_b_step = std::stod(cells[11]);
  }
  EXPECT_EQ(n, 3) << "one bubble per snapshot, the freeboard never counted";
  EXPECT_NEAR(d_b, 0.05, 0.005) << "within one cell";
  EXPECT_NEAR(u_b, 0.5, 0.05 * 0.5);
  EXPECT_NEAR(u_b_step, 0.5, 0.05 * 0.5);
  EXPECT_TRUE(fs::exists(dir / "out" / "histogram.csv"));
  fs::remove_all(dir);
}

TEST(MixingCommand, FindsBreakthroughAndMixedTimes) {
  // H_L = 0.1 m until 0.5 s, then rising 0.2 m/s: breaks through the 0.008 m margin (2% of
  // 0.4 m) after 0.04 s more, reaches the mixed level 0.2 m at 1.0 s.
  const fs::path dir = scratch("mixing");
  std::ofstream csv(dir / "hl.csv");
  csv << "# H_L record\nt,u0,H_L\n";
  for (int k = 0; k <= 150; ++k) {
    const double t = 0.01 * k;
    csv << t << ",1.2," << (t < 0.5 ? 0.1 : 0.1 + 0.2 * (t - 0.5)) << "\n";
  }
  csv.close();
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_mixing({(dir / "hl.csv").string(), "--bed-height", "0.4", "--json"}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const auto tb = out.find("\"t_breakthrough\": "), tm = out.find("\"t_mixed\": ");
  ASSERT_NE(tb, std::string::npos) << out;
  EXPECT_NEAR(std::stod(out.substr(tb + 18)), 0.54, 0.011) << out;
  EXPECT_NEAR(std::stod(out.substr(tm + 11)), 1.0, 0.011) << out;
  fs::remove_all(dir);
}

// Issue 32: the command and the report read the same mixing times from one run's record, an
// expanding bed (H_bed doubles from 0.4 to 0.8 m at 0.3 s and H_L with it: no mixing) whose
// lower half then rises: the old command, at a fixed 4 H_L(0), broke through at the expansion.
TEST(MixingCommand, GivesTheReportsTimesOnARunsRecord) {
  const fs::path base = scratch("mixing_run"), run = base / "group_d_dry/spa_m1_seed1";
  fs::create_directories(run);
  analysis::RunMeta meta;
  meta.inputs = "[bed]\nwidth = 0.5\nd = 1.0e-3\nrho_p = 2650\n[gas]\nrho_f = 1.15\nmu_f = 1.75e-5\n[analysis]\neps_bcl = 0.7\n";
  std::ofstream(run / "meta.json") << analysis::meta_json(meta);
  std::ofstream csv(run / "timeseries.csv");
  csv << "t,u0,dP,H_L,bed_height\n";
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k, H = t < 0.3 ? 0.4 : 0.8;
    const double ratio = 0.25 + 0.25 * std::clamp(t - 1.0, 0.0, 1.0);
    csv << t << ",1.2,1000," << ratio * H << ',' << H << '\n';
  }
  csv.close();
  const analysis::Study st = analysis::analyse_study(base.string(), "nightly");
  const analysis::RunAnalysis* r = st.find("group_d_dry", 1, 1);
  ASSERT_TRUE(r && r->mixing.t_breakthrough && r->mixing.t_mixed);
  EXPECT_NEAR(*r->mixing.t_breakthrough, 1.09, 0.011) << "0.02 above 0.25 is 8% of the way";
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_mixing({(run / "timeseries.csv").string(), "--json"}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("\"t_breakthrough\": " + analysis::json_number(*r->mixing.t_breakthrough)), std::string::npos) << out;
  EXPECT_NE(out.find("\"t_mixed\": " + analysis::json_number(*r->mixing.t_mixed)), std::string::npos) << out;
  fs::remove_all(base);
}

TEST(MetricsCommand, BubbleTablesAndHLRecordsAgainstAReference) {
  const fs::path dir = scratch("metrics");
  // Reference D_b {0.01, 0.02}; test {0.02, 0.03}: W1 = 0.01 m, KS = 0.5, count ratio 1.
  std::ofstream(dir / "ref.csv") << "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b\n0,0,0.7,0,0,0,0,0,0.01,\n1,0.1,0.7,0,0,0,0,0,0.02,0.5\n";
  std::ofstream(dir / "test.csv") << "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b\n0,0,0.7,0,0,0,0,0,0.02,\n1,0.1,0.7,0,0,0,0,0,0.03,0.5\n";
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_metrics({(dir / "test.csv").string(), (dir / "ref.csv").string(), "--json"}), 0);
  std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("\"count_ratio\": 1"), std::string::npos) << out;
  EXPECT_NEAR(json_value(out, "D_b_wasserstein1"), 0.01, 1e-12) << out;
  EXPECT_NEAR(json_value(out, "D_b_ks"), 0.5, 1e-12) << out;
  // u_b repeats on a track's rows and counts once per track: reference tracks {0.5, 0.3},
  // test {0.5, 0.4}, so W1 = 0.05 m/s (counted per row, 5 rows against 1: 0.083).
  std::ofstream ref(dir / "ref_u.csv"), test(dir / "test_u.csv");
  ref << "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b,u_b_se,u_b_step\n";
  test << "snapshot,t,eps_bcl,id,track,x,y,area,D_b,u_b,u_b_se,u_b_step\n";
  for (int k = 0; k < 3; ++k) ref << k << ",0,0.7,0,0,0,0,0,0.01,0.5,0.01,\n" << k << ",0,0.7,1,1,0,0,0,0.01,0.3,0.01,\n";
  for (int k = 0; k < 5; ++k) test << k << ",0,0.7,0,0,0,0,0,0.01,0.5,0.01,\n";
  test << "5,0,0.7,0,1,0,0,0,0.01,0.4,0.01,\n";
  ref.close(), test.close();
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_metrics({(dir / "test_u.csv").string(), (dir / "ref_u.csv").string(), "--json"}), 0);
  out = ::testing::internal::GetCapturedStdout();
  EXPECT_NEAR(json_value(out, "u_b_wasserstein1"), 0.05, 1e-12) << out;
  // H_L records: the test is 10% above the reference everywhere.
  std::ofstream(dir / "hl_ref.csv") << "t,H_L\n0,0.1\n1,0.2\n";
  std::ofstream(dir / "hl_test.csv") << "t,H_L\n0,0.11\n0.5,0.165\n1,0.22\n";
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_metrics({(dir / "hl_test.csv").string(), (dir / "hl_ref.csv").string(), "--json"}), 0);
  out = ::testing::internal::GetCapturedStdout();
  EXPECT_NEAR(json_value(out, "H_L_mean_relative_error"), 0.1, 1e-9) << out;
  fs::remove_all(dir);
}

TEST(BubblesCommand, NoTimeAndNoDtIsAnError) {
  const fs::path dir = scratch("notime");
  analysis::ScalarField f;
  f.nx = f.ny = 4;
  f.dx = f.dy = 0.01;
  f.name = "voidage";
  f.values.assign(16, 0.4);
  analysis::write_vtk_scalar((dir / "a.vtk").string(), f, false);
  try {
    run_bubbles({(dir / "a.vtk").string()});
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("--dt"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Issue 32: plan warns when --out holds another preset's study, which `all` would rerun
// and re-record; not when it holds this preset's.
TEST(PlanCommand, WarnsWhenTheFolderHoldsAnotherPresetsStudy) {
  const fs::path dir = scratch("other_preset");
  analysis::StudyRecord record;
  record.preset = "nightly";
  std::ofstream(dir / "study.json") << analysis::study_json(record);
  const auto plan_out = [&](const char* preset) {
    ::testing::internal::CaptureStdout();
    run_plan({"--preset", preset, "--out", dir.string(), "--threads", "1"});
    return ::testing::internal::GetCapturedStdout();
  };
  EXPECT_NE(plan_out("smoke").find("warning: " + dir.string() + " holds a study of preset 'nightly'; `all --preset smoke` there"),
            std::string::npos);
  EXPECT_EQ(plan_out("nightly").find("warning:"), std::string::npos) << "its own preset";
  fs::remove_all(dir);
}

// Issue 32: two bubble tables without a bubble are an error that says so, not silence; a
// level with bubbles on one side only is still a line.
TEST(MetricsCommand, TablesWithoutBubblesSaySo) {
  const fs::path dir = scratch("no_bubbles");
  std::ofstream(dir / "a.csv") << "t,eps_bcl,D_b\n";
  std::ofstream(dir / "b.csv") << "t,eps_bcl,D_b\n";
  try {
    run_metrics({(dir / "a.csv").string(), (dir / "b.csv").string()});
    FAIL() << "two empty tables accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("no bubbles in " + (dir / "a.csv").string() + " nor in"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "a.csv") << "t,eps_bcl,D_b\n0.1,0.7,0.02\n0.2,0.7,0.03\n";
  ::testing::internal::CaptureStdout();
  run_metrics({(dir / "a.csv").string(), (dir / "b.csv").string()});
  EXPECT_NE(::testing::internal::GetCapturedStdout().find("eps_bcl = 0.70: count ratio nan"), std::string::npos)
      << "bubbles at 0.7 in the result, none in the reference: no ratio";
  fs::remove_all(dir);
}

// Issue 32: a file VTK cannot read gives the one line that says so, not VTK's own log.
TEST(BubblesCommand, AFileVtkCannotReadSaysSoInOneLine) {
  const fs::path dir = scratch("unreadable");
  std::ofstream(dir / "bad.vtk") << "garbage\n";
  ::testing::internal::CaptureStderr();
  std::string what;
  try {
    run_bubbles({(dir / "bad.vtk").string(), "--dt", "0.01"});
  } catch (const std::exception& e) {
    what = e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "VTK's messages stay quiet";
  EXPECT_NE(what.find((dir / "bad.vtk").string()), std::string::npos) << what;
  fs::remove_all(dir);
}

// A run.lock naming the very process that reads it is what that process's own finished
// run left (the report at the end of `all`), not a run in progress: the nightly's page
// called its failed control runs "running (pid … on …)". The CLI is exec'ed into the pid
// the lock names.
TEST(PlanCommand, ALockNamingTheReaderItselfIsNotARunInProgress) {
  const spa::testing::ScratchDir dir("spa_cmd_own_lock");
  const fs::path run = dir.path() / "group_d_dry" / "spa_m1_seed1", out = dir.path() / "plan.txt";
  fs::create_directories(run);
  const std::string plan = std::string(SPA_CLI_PATH) + " plan --preset smoke --scenarios group_d_dry --magnifications 1 --seeds 1 --out " +
                           dir.path().string();
  const std::string script = "echo \"pid $$ on $(hostname)\" > " + (run / "run.lock").string() + "; exec " + plan + " > " + out.string();
  ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("group_d_dry/spa_m1_seed1"), std::string::npos) << text;
  EXPECT_EQ(text.find("running (pid"), std::string::npos) << text;
  EXPECT_NE(text.find("0 running"), std::string::npos) << text;
}

}  // namespace
}  // namespace spa::app
