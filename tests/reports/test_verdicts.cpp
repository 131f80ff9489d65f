// Reference bands and verdicts: the shipped band file parses and names its sources; bad band
// files name file, line and key; the verdict logic on constructed samples (PASS, FAIL,
// edges, INCONCLUSIVE from a straddling interval or disagreeing seeds, NOT-RUN) and on a
// constructed study (missing runs, unmeasurable quantities); JUnit well-formed with one
// case per band and m; Wen-Yu against the paper's Table 2.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "analysis/correlations.hpp"
#include "reports/bands.hpp"
#include "tests/reports/band_fixture.hpp"
#include "reports/report.hpp"
#include "reports/verdicts.hpp"
#include "solver/params.hpp"
#include "tests/in_order.hpp"
#include "tests/scratch.hpp"

namespace spa::reports {
namespace {

namespace fs = std::filesystem;
using analysis::Study, analysis::RunAnalysis, analysis::BubbleLevel, analysis::study_metrics, analysis::wen_yu_umf;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

fs::path write_band_file(const std::string& name, const std::string& text) {
  static const spa::testing::ScratchDir dir("spa_bands");
  const fs::path p = dir.path() / (name + ".ini");
  std::ofstream(p) << text;
  return p;
}

using testing::interval;

TEST(Bands, ShippedFileParsesAndEveryBandNamesItsSource) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  std::set<std::string> ids, quantities_used;
  for (const Band& b : bands) {
    EXPECT_TRUE(ids.insert(b.id).second) << "duplicate id " << b.id;
    EXPECT_FALSE(b.source.empty()) << b.id;
    EXPECT_FALSE(b.paper.empty()) << b.id;
    EXPECT_FALSE(b.m.empty()) << b.id;
    EXPECT_LE(b.low, b.high) << b.id;
    quantities_used.insert(b.quantity);
  }
  // SPEC §6: every band it names is in the file.
  for (const char* q : {"umf_relative_to_m1", "umf_over_wen_yu", "umf", "umf_wen_yu", "H_L_mean_relative_error",
                        "breakthrough_delay", "bubble_w1_ratio_to_m6", "bubble_area_median"})
    EXPECT_TRUE(quantities_used.count(q)) << q;
  // Spot checks of values the paper prints.
  for (const Band& b : bands) {
    if (b.id == "H_L_group_d_dry") {
      EXPECT_DOUBLE_EQ(b.high, 0.09);
    }
    if (b.id == "umf_paper_group_d_dry") {
      EXPECT_NEAR(b.low, 0.585, 1e-12);
      EXPECT_FALSE(b.applies_to("nightly"));
    }
    if (b.id == "umf_spa_group_d_dry") {
      EXPECT_TRUE(b.applies_to("smoke"));
    }
  }
}

TEST(Bands, BadFilesNameTheLineAndKey) {
  const std::string head = "[b]\nquantity = umf\nscenario = group_d_dry\nm = 1\nunits = m/s\npresets = all\npaper = x\n";
  EXPECT_NE(error_of([&] { load_bands(write_band_file("nosource", head + "low = 0\n").string()); })
                .find("band [b] has no 'source'"),
            std::string::npos);
  const fs::path unknown = write_band_file("unknown", head + "source = s\nlow = 0\nlimit = 3\n");
  EXPECT_NE(error_of([&] { load_bands(unknown.string()); }).find(unknown.string() + ":10: unknown key 'limit'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load_bands(write_band_file("quantity", "[b]\nquantity = speed\n").string());
            }).find("quantity = 'speed' is not a quantity"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_bands(write_band_file("order", head + "source = s\nlow = 2\nhigh = 1\n").string()); })
                .find("low > high"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_bands(write_band_file("both", head + "source = s\nvalue = 2\n").string()); })
                .find("value without tolerance"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_bands(write_band_file("none", head + "source = s\n").string()); })
                .find("needs either low and/or high, or value and tolerance"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load_bands(write_band_file("m", "[b]\nm = 2\n").string());
            }).find("m = '2'; allowed: 1, 3, 6"),
            std::string::npos);
  const std::string bubbles = "[b]\nquantity = bubble_area_median\nscenario = s\nm = 1\nunits = m\npresets = all\n"
                              "paper = x\nsource = s\nhigh = 1\n";
  EXPECT_NE(error_of([&] { load_bands(write_band_file("eps", bubbles).string()); }).find("needs eps_bcl"),
            std::string::npos);
}

TEST(Verdicts, OneSeedPassesInsideFailsOutsideAndEdgesBelong) {
  const Band b = interval(-0.1, 0.1);
  EXPECT_EQ(judge(b, 3, {0.05}).status, Status::pass);
  EXPECT_EQ(judge(b, 3, {0.1}).status, Status::pass) << "the edge is inside";
  EXPECT_EQ(judge(b, 3, {-0.1}).status, Status::pass);
  EXPECT_EQ(judge(b, 3, {std::nextafter(0.1, 1.0)}).status, Status::fail);
  EXPECT_EQ(judge(b, 3, {-0.3}).status, Status::fail);
  EXPECT_EQ(judge(b, 3, {}).status, Status::not_run);
  EXPECT_TRUE(std::isnan(judge(b, 3, {0.05}).ci_low)) << "no interval from one seed";
  Band open = interval(0.0, kInf);
  EXPECT_EQ(judge(open, 6, {kInf}).status, Status::pass) << "never broke through: later than any finite time";
  EXPECT_EQ(judge(open, 6, {-kInf}).status, Status::fail);
}

TEST(Verdicts, SeveralSeedsUseTheConfidenceIntervalOfTheMean) {
  const Band b = interval(-0.1, 0.1);
  // mean 0, s = 0.01, n = 3: half width 4.303 * 0.01 / sqrt(3) = 0.02484
  const Verdict inside = judge(b, 3, {-0.01, 0.0, 0.01});
  EXPECT_EQ(inside.status, Status::pass);
  EXPECT_NEAR(inside.ci_high - inside.value, 4.303 * 0.01 / std::sqrt(3.0), 1e-12);
  // mean 0.09, the interval reaches past 0.1: undecided, not flipping between nights.
  const Verdict edge = judge(b, 3, {0.08, 0.09, 0.10});
  EXPECT_EQ(edge.status, Status::inconclusive);
  EXPECT_NE(edge.note.find("straddles"), std::string::npos);
  EXPECT_EQ(judge(b, 3, {0.30, 0.31, 0.32}).status, Status::fail);
  EXPECT_EQ(judge(b, 3, {0.05, 0.05}).status, Status::pass) << "zero spread: the interval is the point";
  const Band open = interval(0.0, kInf);
  EXPECT_EQ(judge(open, 6, {kInf, 0.2}).status, Status::pass) << "each seed inside";
  EXPECT_EQ(judge(open, 6, {kInf, -0.2}).status, Status::inconclusive) << "seeds disagree";
}

// A study of constructed runs: u_mf and breakthrough known, no bubbles anywhere.
Study constructed_study(double umf1, double umf3, std::optional<double> t_b1, std::optional<double> t_b3) {
  Study st;
  st.dir = "constructed";
  st.record.preset = "nightly";
  for (const auto& [m, umf, t_b] : {std::tuple{1, umf1, t_b1}, std::tuple{3, umf3, t_b3}})
    for (const char* scenario : {"group_d_dry", "group_a_homogeneous"}) {
      RunAnalysis r;
      r.scenario = scenario;
      r.m = m;
      r.seed = 1;
      r.umf_wen_yu = 0.576;
      r.defluidization = {{0.0, 0.1, 1.0}};
      r.umf = analysis::UmfFit{};
      r.umf->u_mf = umf;
      r.mixing.t_breakthrough = t_b;
      r.t = {0.0, 1.0};
      r.H_L = {0.1, 0.1};
      st.runs.push_back(r);
    }
  return st;
}

TEST(Verdicts, EvaluateMeasuresJudgesAndSaysWhyNot) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  const Study st = constructed_study(0.70, 0.74, 0.2, std::nullopt);
  auto find = [&](const std::vector<Verdict>& vs, const std::string& id, int m) {
    for (const Verdict& v : vs)
      if (v.band.id == id && v.m == m) return v;
    ADD_FAILURE() << "no verdict " << id << " m=" << m;
    return Verdict{};
  };
  const std::vector<Verdict> vs = evaluate(bands, st);
  const Verdict umf3 = find(vs, "umf_spa_group_d_dry", 3);
  EXPECT_EQ(umf3.status, Status::pass);
  EXPECT_NEAR(umf3.value, 0.04 / 0.70, 1e-12);
  EXPECT_EQ(umf3.plot, "defluidization_group_d_dry");
  EXPECT_EQ(find(vs, "umf_spa_group_d_dry", 6).status, Status::not_run) << "no m = 6 run";
  EXPECT_NE(find(vs, "umf_spa_group_d_dry", 6).note.find("no run of group_d_dry at m = 6"), std::string::npos);
  EXPECT_NEAR(find(vs, "umf_wen_yu_ratio_group_d_dry", 1).value, 0.70 / 0.576, 1e-12);
  EXPECT_EQ(find(vs, "umf_paper_group_d_dry", 1).status, Status::not_run) << "paper-scale band at nightly";
  const Verdict order = find(vs, "breakthrough_order_group_a", 3);
  EXPECT_EQ(order.status, Status::pass) << "m = 3 never broke through: later than m = 1";
  EXPECT_TRUE(std::isinf(order.value));
  EXPECT_EQ(find(vs, "bubbles_m3_closer_group_d_06", 3).status, Status::not_run) << "no m = 6 run";
  EXPECT_EQ(exit_status(vs, false), 0);

  // A run shorter than the paper's breakthrough time that never broke through is no
  // evidence that it would have broken through later (paper: m = 3 at 0.68 s).
  Study short_runs = constructed_study(0.70, 0.74, 0.2, std::nullopt);
  for (RunAnalysis& r : short_runs.runs) r.t = {0.0, 0.5};
  const Verdict early = find(evaluate(bands, short_runs), "breakthrough_order_group_a", 3);
  EXPECT_EQ(early.status, Status::inconclusive);
  EXPECT_NE(early.note.find("m = 3 did not break through within its 0.5 s run, shorter than the paper's 0.68 s"),
            std::string::npos) << early.note;

  const std::vector<Verdict> bad = evaluate(bands, constructed_study(0.70, 0.90, std::nullopt, std::nullopt));
  EXPECT_EQ(find(bad, "umf_spa_group_d_dry", 3).status, Status::fail);
  EXPECT_EQ(exit_status(bad, false), 1);
  const Verdict neither = find(bad, "breakthrough_order_group_a", 3);
  EXPECT_EQ(neither.status, Status::inconclusive);
  EXPECT_NE(neither.note.find("neither m = 1 nor m = 3 broke through"), std::string::npos);

  // Strict: an applicable band that is INCONCLUSIVE fails; NOT-RUN stays neutral.
  const std::vector<Verdict> unmeasured = evaluate(bands, constructed_study(0.70, 0.74, std::nullopt, std::nullopt));
  EXPECT_EQ(exit_status(unmeasured, false), 0);
  EXPECT_EQ(exit_status(unmeasured, true), 1);
  std::vector<Verdict> only_not_run;
  for (const Verdict& v : unmeasured)
    if (v.status == Status::not_run) only_not_run.push_back(v);
  ASSERT_FALSE(only_not_run.empty());
  EXPECT_EQ(exit_status(only_not_run, true), 0);
  const std::string strict_xml = junit_xml(unmeasured, "s", true);
  EXPECT_NE(strict_xml.find("<failure message=\"INCONCLUSIVE (strict): "), std::string::npos) << strict_xml;
  EXPECT_EQ(junit_xml(unmeasured, "s", false).find("<failure"), std::string::npos);
}

// The absolute bubble band: D_b at m = 3 against m = 1 by a two-sample KS test, with the
// sample sizes in the note; a bed without bubbles at the level is INCONCLUSIVE, never PASS.
TEST(Verdicts, BubbleSizesOfM3AgainstM1ByATwoSampleTest) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  auto study = [](double shift, int n3) {
    Study st;
    st.dir = "constructed";
    st.record.preset = "nightly";
    for (int m : {1, 3, 6}) {
      RunAnalysis r;
      r.scenario = "group_d_dry";
      r.m = m;
      r.t = {0.0, 1.0};
      r.H_L = {0.1, 0.1};
      for (double eps : {0.6, 0.7, 0.8}) {
        BubbleLevel l;
        l.eps_bcl = eps;
        const int n = m == 3 ? n3 : 60;
        for (int k = 0; k < n; ++k) {
          analysis::TrackedBubble b;
          b.D_b = 0.02 + 0.001 * ((k * 37) % 60) + (m == 3 ? shift : 0.0);
          l.bubbles.push_back(b);
        }
        r.bubbles.push_back(l);
      }
      st.runs.push_back(r);
    }
    return st;
  };
  auto verdict = [&](const Study& st) {
    for (const Verdict& v : evaluate(bands, st))
      if (v.band.id == "bubble_sizes_m3_like_m1_group_d_07") return v;
    ADD_FAILURE() << "no verdict";
    return Verdict{};
  };
  const Verdict same = verdict(study(0.0, 60));
  EXPECT_EQ(same.status, Status::pass) << same.note;
  EXPECT_NE(same.note.find("60 bubbles at m = 3, 60 at m = 1"), std::string::npos) << same.note;
  const Verdict shifted = verdict(study(0.03, 60));
  EXPECT_EQ(shifted.status, Status::fail) << "half the range apart: rejected";
  EXPECT_LT(shifted.value, 0.05);
  const Verdict none = verdict(study(0.0, 0));
  EXPECT_EQ(none.status, Status::inconclusive);
  EXPECT_NE(none.note.find("0 bubbles at m = 3"), std::string::npos) << none.note;
}

// Minimal well-formedness: every tag closes in order, attributes quoted.
bool well_formed(const std::string& xml, int& testcases) {
  std::vector<std::string> stack;
  testcases = 0;
  for (std::size_t p = xml.find('<'); p != std::string::npos; p = xml.find('<', p + 1)) {
    const std::size_t end = xml.find('>', p);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(p + 1, end - p - 1);
    if (tag.empty() || tag[0] == '?') continue;
    if (std::count(tag.begin(), tag.end(), '"') % 2) return false;
    const std::string name = tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" /", 1) - (tag[0] == '/' ? 1 : 0));
    if (name == "testcase" && tag[0] != '/') ++testcases;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != name) return false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(name);
    }
  }
  return stack.empty();
}

TEST(Verdicts, JunitIsWellFormedWithOneCasePerBandAndM) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  const std::vector<Verdict> vs = evaluate(bands, constructed_study(0.70, 0.90, 0.2, 0.1));
  const std::string xml = junit_xml(vs, "spa-validate <nightly> & \"x\"", false);
  int cases = 0;
  EXPECT_TRUE(well_formed(xml, cases)) << xml;
  EXPECT_EQ(cases, static_cast<int>(vs.size()));
  std::size_t expected = 0;
  for (const Band& b : bands) expected += b.m.size();
  EXPECT_EQ(vs.size(), expected);
  EXPECT_NE(xml.find("<failure message=\"measured 0.2857"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<skipped message=\"NOT-RUN"), std::string::npos);
  EXPECT_NE(xml.find("&lt;nightly&gt; &amp; &quot;x&quot;"), std::string::npos);
}

TEST(Verdicts, TheReportPageNamesEveryVerdict) {
  const std::vector<Verdict> vs = evaluate(load_bands(default_bands_file()), constructed_study(0.70, 0.90, 0.2, 0.1));
  const Study st = constructed_study(0.70, 0.90, 0.2, 0.1);
  const std::string html = report_html(st, vs, {}, study_metrics(st), ".");
  for (const Verdict& v : vs) {
    EXPECT_NE(html.find(">" + v.band.id + "<"), std::string::npos) << v.band.id;
    const std::string source = v.band.source.substr(0, v.band.source.find('"'));  // quotes are escaped
    EXPECT_NE(html.find(source), std::string::npos) << v.band.id;
  }
  for (const char* s : {"class=\"PASS\"", "class=\"FAIL\"", "class=\"NOT-RUN\"", "preset</td><td>nightly"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  EXPECT_EQ(html.find("http"), std::string::npos) << "offline: nothing fetched";
}

TEST(Verdicts, TheSummaryGridComesFirstWithACellPerVerdict) {
  const Study st = constructed_study(0.70, 0.90, 0.2, 0.1);
  const std::vector<Verdict> vs = evaluate(load_bands(default_bands_file()), st);
  // One plot on the page (its PNG need not exist here): the H_L cells link to it.
  const std::vector<Plot> plots{{.id = "H_L_group_d_dry", .title = "H_L", .scenario = "group_d_dry", .png = "none.png", .svg = "", .caption = "H_L against t."}};
  const std::string html = report_html(st, vs, plots, study_metrics(st), ".");
  const std::size_t grid = html.find("<table class=\"grid\" id=\"grid\">"), end = html.find("</table>", grid);
  ASSERT_NE(grid, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  EXPECT_TRUE(spa::testing::in_order(html, {"<table class=\"grid\" id=\"grid\">", "class=\"stamp\""})) << "the grid is the first screen";
  const std::size_t verdicts = html.find("<h2>Verdicts</h2>");
  ASSERT_NE(verdicts, std::string::npos);
  EXPECT_LT(end, verdicts);
  for (const Verdict& v : vs) {
    const std::string cell = "<td class=\"" + std::string(status_name(v.status)) + "\" id=\"cell-" + v.band.id + "-m_=_" +
                             std::to_string(v.m) + "\"><details><summary><b>" + status_name(v.status) + "</b> ";
    const std::size_t at = html.find(cell, grid);
    EXPECT_LT(at, end) << v.band.id << " m = " << v.m;
  }
  const std::size_t hl = html.find("id=\"cell-H_L_group_d_dry-m_=_3\"", grid);
  ASSERT_LT(hl, end);
  EXPECT_EQ(html.find("<a href=\"#H_L_group_d_dry\">", hl), html.find("</b> ", hl) + 5) << "its value links to its plot";
  for (std::size_t a = html.find("<a href=\"#", grid); a < end; a = html.find("<a href=\"#", a + 1))
    EXPECT_EQ(html.compare(a, 27, "<a href=\"#H_L_group_d_dry\">"), 0) << "no link to a plot the page lacks: " << html.substr(a, 60);
  // The figure's caption, and the bands it supports.
  EXPECT_NE(html.find("<figcaption><b>H_L</b>. H_L against t. Supports: <code>H_L_group_d_dry</code>."), std::string::npos);
}

TEST(Plots, EveryKindHasACaption) {
  for (const char* id : {"defluidization_group_d_dry", "H_L_group_d_dry", "bubble_sizes_group_a_bubbling",
                         "rise_velocity_group_a_bubbling", "bed_group_d_dry_0", "voidage_group_d_dry", "history_H_L_group_d_dry"})
    EXPECT_GT(plot_caption(id).size(), 40u) << id;
  EXPECT_EQ(plot_caption("unknown"), "");
}

TEST(WenYu, MatchesThePapersTable2) {
  // Table 2: 0.57 m/s (Group D, 1 mm, 2650 kg/m^3) and 0.0027 m/s (Group A, 0.1 mm, 800)
  // in air (1.15 kg/m^3, 1.75e-5 Pa s); the paper prints two significant digits.
  EXPECT_NEAR(wen_yu_umf(1e-3, 2650, 1.15, 1.75e-5), 0.57, 0.01);
  EXPECT_NEAR(wen_yu_umf(1e-4, 800, 1.15, 1.75e-5), 0.0027, 0.00005);
  // Hand value: Ar = 97,577, Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7 = 37.83.
  EXPECT_NEAR(wen_yu_umf(1e-3, 2650, 1.15, 1.75e-5), 37.83 * 1.75e-5 / (1.15 * 1e-3), 5e-4);
}

}  // namespace
}  // namespace spa::reports
