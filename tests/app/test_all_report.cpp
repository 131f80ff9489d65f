// The nightly job end to end on the smoke preset, through the executable: `all` runs the
// matrix, analyses it, judges every band, draws the plots and writes the report, JUnit and
// verdicts; `report` rebuilds the same verdicts from the outputs alone; `compare` puts two
// result sets side by side; a missing folder is an error (status 2).

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <fstream>
#include <sstream>
#include <tuple>
#include <vector>

#include "analysis/run_record.hpp"
#include "reports/bands.hpp"
#include "spawn.hpp"
#include "tests/in_order.hpp"

namespace {

namespace fs = std::filesystem;
using spa::testing::spawn;
using spa::testing::wait_for;
using spa::testing::read;
using spa::testing::in_order;

TEST(AllReport, SmokeMatrixGivesReportVerdictsJunitAndPlots) {
  const fs::path base = fs::temp_directory_path() / ("spa_all_report_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const fs::path out = base / "results", junit = base / "junit.xml";
  const int status = wait_for(spawn({SPA_CLI_PATH, "all", "--preset", "smoke", "--controls", "naive", "--out", out.string(),
                                     "--junit", junit.string()},
                                    (base / "all.log").string()));
  const std::string log = read(base / "all.log");
  ASSERT_EQ(status, 0) << "no band FAILs at smoke scale\n" << log;
  EXPECT_NE(log.find("report: " + (out / "report/index.html").string()), std::string::npos) << log;
  EXPECT_NE(log.find("summary: "), std::string::npos);

  const std::string html = read(out / "report/index.html"), verdicts = read(out / "report/verdicts.json");
  ASSERT_FALSE(html.empty());
  for (const spa::reports::Band& b : spa::reports::load_bands(spa::reports::default_bands_file())) {
    EXPECT_NE(html.find(">" + b.id + "<"), std::string::npos) << b.id;
    EXPECT_NE(verdicts.find("\"band\": \"" + b.id + "\""), std::string::npos) << b.id;
  }
  EXPECT_NE(verdicts.find("\"preset\": \"smoke\""), std::string::npos);
  // Issue 32: one column headed "band" in the verdict table, the interval is "passes within".
  const std::size_t table = html.find("<h2>Verdicts</h2>"), row_end = html.find("</tr>", table);
  ASSERT_NE(table, std::string::npos);
  ASSERT_NE(row_end, std::string::npos);
  const std::string header = html.substr(table, row_end - table);
  ASSERT_NE(header.find("<th>band</th>"), std::string::npos) << header;
  EXPECT_EQ(header.find("<th>band</th>"), header.rfind("<th>band</th>")) << header;
  EXPECT_NE(header.find("<th>passes within</th>"), std::string::npos) << header;
  // Issue 32: the smoke page says first that it tests the pipeline, and the grid names each
  // band in words, its id on hover.
  EXPECT_TRUE(in_order(html, {"id=\"banner\"><b>The smoke preset tests the pipeline, not the physics", "id=\"grid\""}));
  EXPECT_NE(html.find("<th title=\"umf_spa_group_d_dry\"><details><summary>group_d_dry: (u_mf(m) - u_mf(1)) / u_mf(1), the seeds' means unpaired"),
            std::string::npos);
  EXPECT_NE(html.find("; liquid-bridge gap: representative ; walls: dry ; pair bridges: m3 "), std::string::npos)
      << "the page names the gap the wet beds used, and their walls";
  // Every verdict of the smoke matrix as it stands: 50 ms of fluidization has no plateau
  // and no mixing to measure (INCONCLUSIVE), the paper-scale bands are NOT-RUN, and what
  // can be measured passes. A change of any row is a change of the harness to look at.
  // (The 0.7 mm analysis grid, common to every m, cuts the 5 mm smoke bed into 7 cells: its
  // original Group A bed shows no bubble at eps_bcl = 0.8, so that band is INCONCLUSIVE. At
  // eps_bcl = 0.6 the smoke Group D beds poured since the lattice is fed row by row show no
  // bubble at m = 3 and 6, so m = 3 cannot be the closer: INCONCLUSIVE. Before, one bubble
  // at m = 3 and none at m = 6 made it PASS: at 300 particles the realization decides.
  // Since the coupling averages over 15 d, the smoke Group A beds gave m = 3 the closer
  // bubble sizes at eps_bcl = 0.7 and 0.8: PASS, on two to four four-cell regions in the
  // bottom row. Since those are distributor jets, not bubbles (analysis/bubbles.hpp, issue
  // 32), the beds hold none there: INCONCLUSIVE.)
  const std::vector<std::tuple<const char*, int, const char*>> expected = {
      {"umf_spa_group_d_dry", 3, "INCONCLUSIVE"},          {"umf_spa_group_d_dry", 6, "INCONCLUSIVE"},
      {"umf_spa_group_d_wet", 3, "INCONCLUSIVE"},          {"umf_spa_group_d_wet", 6, "INCONCLUSIVE"},
      {"umf_spa_group_a", 3, "INCONCLUSIVE"},              {"umf_spa_group_a", 6, "INCONCLUSIVE"},
      {"umf_wen_yu_ratio_group_d_dry", 1, "INCONCLUSIVE"}, {"umf_wen_yu_ratio_group_a", 1, "INCONCLUSIVE"},
      {"umf_paper_group_d_dry", 1, "NOT-RUN"},             {"umf_paper_group_d_wet", 6, "NOT-RUN"},
      {"umf_paper_group_a", 3, "NOT-RUN"},                 {"wen_yu_group_d", 1, "NOT-RUN"},
      {"H_L_group_d_dry", 3, "PASS"},                      {"H_L_group_d_dry", 6, "PASS"},
      {"breakthrough_order_group_a", 3, "INCONCLUSIVE"},   {"breakthrough_order_group_a", 6, "INCONCLUSIVE"},
      {"bubbles_m3_closer_group_d_06", 3, "INCONCLUSIVE"}, {"bubbles_m3_closer_group_d_08", 3, "INCONCLUSIVE"},
      {"bubbles_m3_closer_group_a_07", 3, "INCONCLUSIVE"}, {"bubbles_m3_closer_group_a_08", 3, "INCONCLUSIVE"},
      {"bubble_sizes_paper_m1", 1, "NOT-RUN"},             {"bubble_sizes_paper_m3", 3, "NOT-RUN"},
      // The absolute bubble bands: the smoke beds hold too few bubbles for a KS p-value.
      {"bubble_sizes_m3_like_m1_group_d_06", 3, "INCONCLUSIVE"}, {"bubble_sizes_m3_like_m1_group_a_08", 3, "INCONCLUSIVE"},
      {"rise_velocity_m3_like_m1_group_a_07", 3, "INCONCLUSIVE"},
  };
  for (const auto& [band, m, want] : expected) {
    // verdicts.json holds one verdict per line.
    std::istringstream lines(verdicts);
    std::string line, status;
    while (std::getline(lines, line))
      if (line.find("\"band\": \"" + std::string(band) + "\"") != std::string::npos &&
          line.find("\"m\": " + std::to_string(m) + ", \"arm\": \"spa\"") != std::string::npos) {
        const std::size_t at = line.find("\"status\": \"") + 11;
        status = line.substr(at, line.find('"', at) - at);
      }
    EXPECT_EQ(status, want) << band << " m = " << m;
  }
  EXPECT_NE(log.find("summary: 2 PASS, 0 FAIL, 29 INCONCLUSIVE, 13 NOT-RUN -> exit status 0"), std::string::npos) << log;
  // The naive control beside SPA: the smoke beds are too short for most bands, but the H_L
  // band passes the naive beds as well (and the report says it cannot tell them apart); the
  // naive Group A m = 6 beds blow up in the pour under the smoke's soft spring, and the
  // matrix goes on with the failure recorded.
  EXPECT_NE(log.find("2 control runs failed"), std::string::npos) << log;
  EXPECT_NE(log.find("group_a_bubbling m=6 naive seed 1: failed, a control: reported, not fatal: DEM blow-up"),
            std::string::npos) << log;
  EXPECT_NE(log.find("H_L_group_d_dry: naive m = 3: H_L_mean_relative_error = "), std::string::npos) << log;
  EXPECT_NE(log.find("negative control (not in the exit status): 0 bands sensitive, 2 INSENSITIVE, 0 fail both, 0 pass "
                     "the control and fail SPA, 27 undecided"),
            std::string::npos) << log;
  EXPECT_NE(verdicts.find("\"band\": \"umf_spa_group_a\", \"m\": 6, \"arm\": \"naive\""), std::string::npos);
  EXPECT_NE(verdicts.find("group_a_bubbling naive m = 6 failed: DEM blow-up"), std::string::npos) << verdicts;
  EXPECT_NE(html.find("id=\"controls\""), std::string::npos);
  EXPECT_NE(html.find("naive control dashed"), std::string::npos) << "the control's curves beside SPA's";
  EXPECT_NE(verdicts.find("\"exit_status\": " + std::to_string(status)), std::string::npos);
  const std::string xml = read(junit);
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_NE(xml.find("<testsuite name=\"spa-validate smoke\""), std::string::npos);
  EXPECT_NE(xml.find("</testsuites>"), std::string::npos);
  EXPECT_NE(xml.find("H_L_group_d_dry m=3 control=naive\">\n      <skipped message=\"control, not counted: PASS"),
            std::string::npos) << xml;
  // No bubble plot: the smoke Group D beds, 50 d wide under the 15 d averaging length, hold
  // no bubble in their 50 ms, and the Group A beds' only regions were jets at the
  // distributor, which are not bubbles (analysis/bubbles.hpp). The plots of bubbles are
  // tests/reports/test_plots.cpp's.
  for (const char* plot : {"defluidization_group_d_dry", "H_L_group_d_dry", "H_L_group_a_homogeneous",
                           "bed_group_d_dry_0", "voidage_group_d_dry"}) {
    const std::string png = read(out / "report/plots" / (std::string(plot) + ".png"));
    EXPECT_GT(png.size(), 1000u) << plot;
    EXPECT_EQ(png.rfind("\x89PNG", 0), 0u) << plot;
    EXPECT_NE(html.find("id=\"" + std::string(plot) + "\""), std::string::npos) << plot;
  }

  // Every run finished (the two failed naive controls are their result): status 0, and the
  // page says how far the matrix is from the same list.
  ASSERT_EQ(wait_for(spawn({SPA_CLI_PATH, "status", out.string()}, (base / "status.log").string())), 0)
      << read(base / "status.log");
  EXPECT_NE(read(base / "status.log").find("20 runs, 18 complete"), std::string::npos) << read(base / "status.log");
  EXPECT_NE(html.find("18 of 20 runs complete for this build<br>group_a_bubbling/naive_m6_seed1: failed (a control: its result)"),
            std::string::npos);

  // The report again, from the outputs alone: the same verdicts.
  ASSERT_EQ(wait_for(spawn({SPA_CLI_PATH, "report", out.string()}, (base / "report.log").string())), status)
      << read(base / "report.log");
  EXPECT_EQ(read(out / "report/verdicts.json"), verdicts);
  // A "mesh study" on the folder's own mesh measures nothing: an error (status 2), after
  // the verdicts are written.
  EXPECT_EQ(wait_for(spawn({SPA_CLI_PATH, "report", out.string(), "--mesh", out.string()}, (base / "mesh.log").string())), 2);
  EXPECT_NE(read(base / "mesh.log").find("it measures no mesh effect"), std::string::npos) << read(base / "mesh.log");
  EXPECT_EQ(read(out / "report/verdicts.json"), verdicts);

  // One run of another build in the set: `report` says so in its first lines, the page first.
  const fs::path meta = out / "group_d_dry/spa_m3_seed1/meta.json";
  const std::string meta_text = read(meta);
  spa::analysis::RunMeta older = spa::analysis::read_meta(meta.string());
  older.build += "+older";
  std::ofstream(meta) << spa::analysis::meta_json(older);
  ASSERT_EQ(wait_for(spawn({SPA_CLI_PATH, "report", out.string()}, (base / "mixed.log").string())), status);
  const std::string mixed = read(base / "mixed.log");
  std::size_t third_line = 0;
  for (int k = 0; k < 3; ++k) {
    third_line = mixed.find('\n', third_line + 1);
    ASSERT_NE(third_line, std::string::npos) << mixed;
  }
  const std::size_t warning = mixed.find("WARNING: this result set mixes 2 builds");
  ASSERT_NE(warning, std::string::npos) << mixed;
  EXPECT_LT(warning, third_line) << mixed;
  EXPECT_NE(mixed.find("+older (1 run)"), std::string::npos) << mixed;
  const std::string mixed_html = read(out / "report/index.html");
  EXPECT_TRUE(in_order(mixed_html, {"id=\"mixed-builds\"", "<h2>Verdicts</h2>"}));
  // A record of other inputs (its hash, which carries the build, is not this build's): the
  // run is stale, `all` would run it again, and status is no longer 0.
  older.input_hash = "0";
  std::ofstream(meta) << spa::analysis::meta_json(older);
  EXPECT_EQ(wait_for(spawn({SPA_CLI_PATH, "status", out.string()}, (base / "status2.log").string())), 1);
  EXPECT_NE(read(base / "status2.log").find("group_d_dry/spa_m3_seed1                               300       3.24e+06"),
            std::string::npos) << read(base / "status2.log");
  EXPECT_NE(read(base / "status2.log").find("stale"), std::string::npos) << read(base / "status2.log");
  std::ofstream(meta) << meta_text;

  ASSERT_EQ(wait_for(spawn({SPA_CLI_PATH, "compare", out.string(), out.string(), "--out", (base / "cmp").string()},
                           (base / "compare.log").string())),
            0)
      << read(base / "compare.log");
  EXPECT_NE(read(base / "cmp/index.html").find("A against B"), std::string::npos);
  EXPECT_EQ(read(base / "compare.log").find("<- differs"), std::string::npos) << "a set against itself";
  EXPECT_NE(read(base / "compare.log").find("\n0 of 80 verdicts differ in status or value; 0 band(s) PASS in A and FAIL in B\n"),
            std::string::npos) << read(base / "compare.log");
  // One seed a side: no interval of B - A, and compare says so rather than guessing.
  EXPECT_NE(read(base / "compare.log").find("cannot tell: fewer than 2 seeds with a value on a side (A 1, B 1)"),
            std::string::npos) << read(base / "compare.log");

  // Strict: the same verdicts, and every INCONCLUSIVE band now fails the run.
  ASSERT_EQ(wait_for(spawn({SPA_CLI_PATH, "report", out.string(), "--strict"}, (base / "strict.log").string())), 1)
      << read(base / "strict.log");
  EXPECT_NE(read(base / "strict.log").find("29 INCONCLUSIVE, 13 NOT-RUN (strict: INCONCLUSIVE fails) -> exit status 1"),
            std::string::npos) << read(base / "strict.log");
  ASSERT_EQ(wait_for(spawn({SPA_CLI_PATH, "report", out.string()}, (base / "report.log").string())), 0);

  // Another drag law: a different result set, and compare says where. Its verdicts are
  // physics of beds a few bubbles large (exit 1 when one fails: with Di Felice the smoke
  // m = 3 Group A bed shows no bubble at eps_bcl = 0.7), not what this test guards; the
  // matrix itself must complete (exit 2 would be an error).
  const fs::path other = base / "results_di_felice";
  const int di_felice = wait_for(spawn({SPA_CLI_PATH, "all", "--preset", "smoke", "--drag", "di_felice", "--out", other.string()},
                                       (base / "all_di_felice.log").string()));
  ASSERT_TRUE(di_felice == 0 || di_felice == 1) << read(base / "all_di_felice.log");
  ASSERT_NE(read(base / "all_di_felice.log").find("summary: "), std::string::npos) << read(base / "all_di_felice.log");
  // Without --out the page goes beside the two folders, not into one of them (issue 32), and
  // says first how many verdicts differ.
  // Exit status 1 exactly when a band that PASSed with the default drag FAILs with Di Felice.
  const int compared = wait_for(spawn({SPA_CLI_PATH, "compare", out.string(), other.string()}, (base / "compare2.log").string()));
  const std::string cmp2 = read(base / "compare2.log");
  ASSERT_TRUE(compared == 0 || compared == 1) << cmp2;
  EXPECT_EQ(compared == 1, cmp2.find("LOST ITS PASS") != std::string::npos) << cmp2;
  EXPECT_EQ(compared == 1, cmp2.find("-> exit status 1") != std::string::npos) << cmp2;
  const fs::path beside = base / ("compare_" + out.filename().string() + "_results_di_felice");
  EXPECT_TRUE(fs::is_regular_file(beside / "index.html")) << cmp2;
  for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename().string().rfind("compare_", 0), std::string::npos);
  const std::string page = read(beside / "index.html");
  EXPECT_TRUE(in_order(page, {"verdicts differ in status or value</b>", "<h2>Verdicts</h2>"})) << "the summary first";
  EXPECT_NE(cmp2.find("H_L_group_d_dry"), std::string::npos) << cmp2;
  EXPECT_NE(cmp2.find("<- differs"), std::string::npos) << "the H_L errors move with the drag law\n" << cmp2;
  EXPECT_EQ(cmp2.find("\n0 of 80 verdicts differ"), std::string::npos) << cmp2;

  // SIGTERM in the analysis after the matrix (every run skipped) ends `all` at once, and the
  // report of the last night stays whole.
  const std::string verdicts_before = read(out / "report/verdicts.json");
  const pid_t again = spawn({SPA_CLI_PATH, "all", "--preset", "smoke", "--controls", "naive", "--out", out.string()},
                            (base / "again.log").string());
  for (int k = 0; k < 600 && read(base / "again.log").find("analysing") == std::string::npos; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_NE(read(base / "again.log").find("analysing"), std::string::npos) << read(base / "again.log");
  const auto t0 = std::chrono::steady_clock::now();
  kill(again, SIGTERM);
  EXPECT_EQ(wait_for(again), -SIGTERM) << read(base / "again.log");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  const std::string verdicts_after = read(out / "report/verdicts.json");
  EXPECT_TRUE(verdicts_after == verdicts_before || verdicts_after.find("\n  ]\n}\n") != std::string::npos)
      << "the old report or a whole new one";

  EXPECT_EQ(wait_for(spawn({SPA_CLI_PATH, "report", (base / "nothing").string()}, (base / "missing.log").string())), 2);
  EXPECT_NE(read(base / "missing.log").find("does not exist"), std::string::npos);
  fs::remove_all(base);
}

}  // namespace
