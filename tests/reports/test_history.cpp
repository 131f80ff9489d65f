// `history`: verdicts.json read back as written, sets ordered by when they ran (not by
// folder name), the trend page and its plots; folders that hold no set are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "analysis/run_record.hpp"
#include "analysis/study.hpp"
#include "reports/bands.hpp"
#include "reports/history.hpp"
#include "reports/report.hpp"
#include "reports/verdicts.hpp"
#include "solver/params.hpp"
#include "tests/in_order.hpp"
#include "tests/scratch.hpp"

namespace spa::reports {
namespace {

namespace fs = std::filesystem;

const Band& band(const std::string& id) {
  static const std::vector<Band> bands = load_bands(default_bands_file());
  for (const Band& b : bands)
    if (b.id == id) return b;
  throw std::runtime_error("no band " + id);
}

// A result set as `all` leaves it: study.json finished at `when`, report/verdicts.json
// with u_mf's SPA error at m = 3 (one seed), the H_L band unmeasured, and an open band.
void write_set(const fs::path& dir, const std::string& when, double umf_error) {
  fs::create_directories(dir / "report");
  analysis::StudyRecord record;
  record.preset = "nightly";
  record.revision = "rev-" + when.substr(0, 10);
  record.started = record.finished = when;
  std::ofstream(dir / "study.json") << analysis::study_json(record);
  analysis::Study st;
  st.dir = dir.string();
  st.record = record;
  const std::vector<Verdict> vs{judge(band("umf_spa_group_d_dry"), 3, {umf_error}), judge(band("H_L_group_d_dry"), 3, {}),
                                judge(band("breakthrough_order_group_a"), 3, {0.4})};
  std::ofstream(dir / "report" / "verdicts.json") << verdicts_json(vs, st, false);
}

TEST(History, VerdictsJsonReadsBackAsWritten) {
  const testing::ScratchDir tmp("history_json");
  write_set(tmp.path() / "a", "2026-12-16T03:00:00Z", 0.05);
  const auto vs = read_verdicts_json((tmp.path() / "a" / "report" / "verdicts.json").string());
  ASSERT_EQ(vs.size(), 3u);
  EXPECT_EQ(vs[0].band, "umf_spa_group_d_dry");
  EXPECT_EQ(vs[0].arm, "spa");
  EXPECT_EQ(vs[0].m, 3);
  EXPECT_EQ(vs[0].status, "PASS");
  EXPECT_DOUBLE_EQ(vs[0].value, 0.05);
  EXPECT_DOUBLE_EQ(vs[0].low, -0.1);
  EXPECT_DOUBLE_EQ(vs[0].high, 0.1);
  EXPECT_EQ(vs[1].status, "NOT-RUN");
  EXPECT_TRUE(std::isnan(vs[1].value));
  EXPECT_DOUBLE_EQ(vs[1].low, 0.0);
  EXPECT_DOUBLE_EQ(vs[1].high, 0.09);
  EXPECT_TRUE(std::isinf(vs[2].high) && vs[2].high > 0) << "≥ 0 is open above (null in the file): " << vs[2].high;
  std::ofstream(tmp.path() / "bad.json") << "{\"verdicts\": [{\"band\": 3}]}";
  EXPECT_THROW(read_verdicts_json((tmp.path() / "bad.json").string()), ParameterError);
}

TEST(History, SetsInTimeOrderATrendPageAndAPlotPerBand) {
  const testing::ScratchDir tmp("history_page");
  // Folder names in the opposite order of the dates: the dates decide.
  write_set(tmp.path() / "nightlies" / "a", "2026-12-17T03:00:00Z", 0.2);
  write_set(tmp.path() / "nightlies" / "b", "2026-12-16T03:00:00Z", 0.05);
  const auto sets = load_history({(tmp.path() / "nightlies").string()});
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].revision, "rev-2026-12-16");
  EXPECT_EQ(set_label(sets[1]), "12-17 03:00");
  const auto series = history_series(sets);
  ASSERT_EQ(series.size(), 3u);
  EXPECT_DOUBLE_EQ(series[0].points[0]->value, 0.05);
  EXPECT_DOUBLE_EQ(series[0].points[1]->value, 0.2);

  const HistoryResult r = build_history({(tmp.path() / "nightlies").string()}, (tmp.path() / "out").string());
  EXPECT_EQ(r.sets, 2u);
  EXPECT_EQ(r.series, 3u);
  std::ifstream in(r.html);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(spa::testing::in_order(html, {"<b>PASS</b> 0.05", "<b>FAIL</b> 0.2"})) << "the older set's cell comes first";
  EXPECT_TRUE(spa::testing::in_order(html, {"12-16 03:00", "12-17 03:00"}));
  EXPECT_TRUE(fs::exists(tmp.path() / "out" / "plots" / "history_umf_spa_group_d_dry.png"));
  EXPECT_NE(html.find("id=\"history_umf_spa_group_d_dry\""), std::string::npos) << "the plot is on the page";
}

TEST(History, AFolderWithoutSetsOrASetWithoutDateIsRefused) {
  const testing::ScratchDir tmp("history_bad");
  fs::create_directories(tmp.path() / "empty");
  EXPECT_THROW(load_history({(tmp.path() / "empty").string()}), ParameterError);
  write_set(tmp.path() / "undated", "2026-12-16T03:00:00Z", 0.05);
  fs::remove(tmp.path() / "undated" / "study.json");
  EXPECT_THROW(load_history({(tmp.path() / "undated").string()}), ParameterError);
}

}  // namespace
}  // namespace spa::reports
