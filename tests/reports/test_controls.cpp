// The negative control: a verdict on a lower bound (a bed that never fluidized), the control
// arm's verdicts beside SPA's on a constructed study, what they show about each band
// (sensitivity), and that no control verdict reaches the exit status, strict or not.

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "reports/bands.hpp"
#include "tests/reports/band_fixture.hpp"
#include "reports/report.hpp"
#include "reports/sensitivity.hpp"
#include "reports/verdicts.hpp"

namespace spa::reports {
namespace {

using analysis::Study, analysis::RunAnalysis;

using testing::interval;

TEST(Verdicts, ALowerBoundFailsAboveTheBandAndDecidesNothingBelowItsTop) {
  const Band b = interval(-0.1, 0.1);
  const Verdict above = judge(b, 3, {0.7}, {true});
  EXPECT_EQ(above.status, Status::fail) << "u_mf > 1.2 m/s against 0.7 m/s: at least +71%";
  EXPECT_TRUE(above.lower_bound);
  EXPECT_EQ(value_text(above), "> 0.7");
  const Verdict inside = judge(b, 3, {0.05}, {true});
  EXPECT_EQ(inside.status, Status::inconclusive) << "the true value may lie anywhere above 0.05";
  EXPECT_NE(inside.note.find("only a lower bound"), std::string::npos);
  EXPECT_EQ(judge(b, 3, {-0.3}, {true}).status, Status::inconclusive) << "below the band: the value may still be in it";
  EXPECT_EQ(judge(b, 3, {0.7, 0.3}, {true, false}).status, Status::fail) << "every seed outside";
  EXPECT_EQ(judge(b, 3, {0.7, 0.05}, {true, false}).status, Status::inconclusive) << "seeds disagree";
  EXPECT_EQ(judge(b, 3, {0.7}, {false}).status, Status::fail);
  EXPECT_FALSE(judge(b, 3, {0.05}, {false}).lower_bound);
}

// group_d_dry: SPA u_mf 0.70 (m = 1) and 0.74 (m = 3); the naive m = 3 bed never
// fluidized at 1.2 m/s (a bound +71% above m = 1), the naive m = 6 bed failed to run; every
// bed has the same H_L(t), so the H_L band passes the control as well as SPA.
Study study_with_control() {
  Study st;
  st.dir = "constructed";
  st.record.preset = "nightly";
  auto run = [](int m, SpaMode mode) {
    RunAnalysis r;
    r.id = {"group_d_dry", m, mode, RotationFrom::original, 1};
    r.scenario = "group_d_dry";
    r.m = m;
    r.umf_wen_yu = 0.576;
    r.defluidization = {{0.0, 0.1, 1.0}};
    r.t = {0.0, 1.0};
    r.H_L = {0.1, 0.1};
    return r;
  };
  for (const auto& [m, u] : {std::pair{1, 0.70}, std::pair{3, 0.74}}) {
    st.runs.push_back(run(m, SpaMode::spa));
    st.runs.back().umf = analysis::UmfFit{};
    st.runs.back().umf->u_mf = u;
    st.runs.back().packing = {.area_fraction = 0.8, .voidage = m == 1 ? 0.45 : 0.46, .height = 0.1};
    st.runs.back().eps_mf = 0.47;
  }
  RunAnalysis naive = run(3, SpaMode::naive);
  naive.never_fluidized = true;
  naive.u0_max = 1.2;
  naive.dP_hold = 1000.0;
  naive.dP_weight = 2000.0;
  st.other_runs.push_back(naive);
  analysis::FailedRun failed;
  failed.id = {"group_d_dry", 6, SpaMode::naive, RotationFrom::original, 1};
  failed.dir = "x/naive_m6_seed1";
  failed.error = "DEM blow-up at t = 0.03 s";
  failed.build = "b";
  st.failed.push_back(failed);
  return st;
}

const Verdict& find(const std::vector<Verdict>& vs, const std::string& id, int m, SpaMode arm) {
  for (const Verdict& v : vs)
    if (v.band.id == id && v.m == m && v.arm == arm) return v;
  static const Verdict none;
  ADD_FAILURE() << "no verdict " << id << " m = " << m;
  return none;
}

TEST(Controls, TheNaiveArmIsJudgedBesideSpaAndNeverChangesTheExitStatus) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  const Study st = study_with_control();
  const std::vector<Verdict> vs = evaluate(bands, st);
  const Verdict& spa = find(vs, "umf_spa_group_d_dry", 3, SpaMode::spa);
  EXPECT_EQ(spa.status, Status::pass);
  EXPECT_NE(spa.note.find("eps_0 = 0.460, eps_mf = 0.470 at m = 3; eps_0 = 0.450, eps_mf = 0.470 at m = 1"),
            std::string::npos) << "the packing beside every u_mf verdict: " << spa.note;
  const Verdict& naive = find(vs, "umf_spa_group_d_dry", 3, SpaMode::naive);
  EXPECT_EQ(naive.status, Status::fail);
  EXPECT_TRUE(naive.lower_bound);
  EXPECT_NEAR(naive.value, 0.5 / 0.7, 1e-12);
  EXPECT_NE(naive.note.find("naive m = 3 never fluidized (held at u0 = 1.2 m/s, dP reached 50% of the bed's weight)"),
            std::string::npos) << naive.note;
  const Verdict& failed = find(vs, "umf_spa_group_d_dry", 6, SpaMode::naive);
  EXPECT_EQ(failed.status, Status::not_run);
  EXPECT_NE(failed.note.find("group_d_dry naive m = 6 failed: DEM blow-up"), std::string::npos) << failed.note;
  for (const Verdict& v : vs) EXPECT_FALSE(v.control() && v.m == 1) << v.band.id << ": m = 1 is SPA's";

  // The control fails and the harness stays green, strict or not.
  EXPECT_EQ(exit_status(vs, false), 0) << "a naive verdict FAILs, and no SPA one does";
  std::vector<Verdict> spa_only;
  for (const Verdict& v : vs)
    if (!v.control()) spa_only.push_back(v);
  EXPECT_EQ(exit_status(vs, false), exit_status(spa_only, false));
  EXPECT_EQ(exit_status(vs, true), exit_status(spa_only, true));
  EXPECT_FALSE(fails(naive, false));
  EXPECT_FALSE(fails(naive, true));
  const std::string xml = junit_xml(vs, "s", true);
  EXPECT_NE(xml.find("name=\"umf_spa_group_d_dry m=3 control=naive\">\n      <skipped message=\"control, not counted: FAIL"),
            std::string::npos) << xml;

  // What each band shows: u_mf tells the naive bed from SPA; H_L does not.
  const std::vector<SensitivityRow> rows = sensitivity(vs);
  auto kind_of = [&](const std::string& id, int m) {
    for (const SensitivityRow& r : rows)
      if (r.spa->band.id == id && r.spa->m == m) return r.kind;
    ADD_FAILURE() << "no row " << id;
    return Sensitivity::undecided;
  };
  EXPECT_EQ(kind_of("umf_spa_group_d_dry", 3), Sensitivity::sensitive);
  EXPECT_EQ(kind_of("H_L_group_d_dry", 3), Sensitivity::insensitive);
  EXPECT_EQ(kind_of("umf_spa_group_d_dry", 6), Sensitivity::undecided);
  for (const SensitivityRow& r : rows) EXPECT_TRUE(r.control->applies) << r.spa->band.id << ": not a band of this preset";
  const std::string table = verdict_table(vs);
  EXPECT_NE(table.find("naive m = 3: umf_relative_to_m1 = > 0.7143: FAIL, as expected (SPA: PASS; sensitive)"),
            std::string::npos) << table;
  EXPECT_NE(table.find("naive m = 3: H_L_mean_relative_error = 0: PASS, NOT expected (SPA: PASS; INSENSITIVE)"),
            std::string::npos) << table;
  const std::string json = verdicts_json(vs, st, false);
  EXPECT_NE(json.find("\"m\": 3, \"arm\": \"naive\", \"lower_bound\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"band\": \"H_L_group_d_dry\", \"m\": 3, \"arm\": \"naive\", \"spa\": \"PASS\", \"control\": "
                      "\"PASS\", \"sensitivity\": \"INSENSITIVE\"}"),
            std::string::npos) << json;
  const std::string html = report_html(st, vs, {}, {}, ".");
  EXPECT_NE(html.find("id=\"controls\""), std::string::npos);
  EXPECT_NE(html.find("cannot tell a good coarse graining from a bad one"), std::string::npos);
  EXPECT_NE(html.find("DEM blow-up at t = 0.03 s"), std::string::npos) << "failed runs are named on the page";
  // The summary grid gives the control arm its own columns, after SPA's.
  const std::size_t grid = html.find("id=\"grid\""), spa3 = html.find("<th>m = 3</th>", grid),
                    naive3 = html.find("<th>naive m = 3</th>", grid);
  ASSERT_NE(naive3, std::string::npos) << "no control column";
  EXPECT_LT(spa3, naive3);
  EXPECT_NE(html.find("id=\"cell-umf_spa_group_d_dry-naive_m_=_3\"", grid), std::string::npos);
}

TEST(Controls, AStudyWithoutControlsHasNoControlVerdicts) {
  Study st = study_with_control();
  st.other_runs.clear();
  st.failed.clear();
  for (const Verdict& v : evaluate(load_bands(default_bands_file()), st)) EXPECT_FALSE(v.control()) << v.band.id;
  st.record.controls = {SpaMode::naive};  // asked for, none ran: NOT-RUN rows that say so
  const std::vector<Verdict> vs = evaluate(load_bands(default_bands_file()), st);
  const Verdict& v = find(vs, "umf_spa_group_d_dry", 3, SpaMode::naive);
  EXPECT_EQ(v.status, Status::not_run);
  EXPECT_NE(v.note.find("no run of group_d_dry at naive m = 3"), std::string::npos) << v.note;
}

}  // namespace
}  // namespace spa::reports
