// Verdicts of several seeds (reports/verdicts.hpp, "Several seeds"): u_mf's error unpaired
// with Welch's interval, and per seed with the reason when the original has one seed; the
// bubble bands on the seeds' pooled bubbles (the KS test with the seeds' design effect, the
// W1 ratio and the original's own scatter by a bootstrap over seeds); an INCONCLUSIVE
// interval says how many seeds would decide it, in the note and the report's cell.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/seed_statistics.hpp"
#include "reports/bands.hpp"
#include "reports/report.hpp"
#include "reports/verdicts.hpp"

namespace spa::reports {
namespace {

using analysis::Study, analysis::RunAnalysis, analysis::BubbleLevel;

RunAnalysis run(const std::string& scenario, int m, int seed) {
  RunAnalysis r;
  r.scenario = scenario;
  r.m = m;
  r.seed = seed;
  r.id.mode = SpaMode::spa;
  r.t = {0.0, 1.0};
  r.H_L = {0.1, 0.1};
  r.umf_wen_yu = 0.576;
  return r;
}

void with_umf(RunAnalysis& r, double u) {
  r.defluidization = {{0.0, 0.1, 1.0}};
  r.umf = analysis::UmfFit{};
  r.umf->u_mf = u;
}

Study nightly() {
  Study st;
  st.dir = "constructed";
  st.record.preset = "nightly";
  return st;
}

const Verdict& find(const std::vector<Verdict>& vs, const std::string& id, int m) {
  for (const Verdict& v : vs)
    if (v.band.id == id && v.m == m && !v.control()) return v;
  throw std::runtime_error("no verdict " + id);
}

// Group D dry u_mf at m = 1 and 3, three seeds each.
Study umf_study(const std::vector<double>& u1, const std::vector<double>& u3) {
  Study st = nightly();
  for (int m : {1, 3})
    for (std::size_t k = 0; k < (m == 1 ? u1 : u3).size(); ++k) {
      RunAnalysis r = run("group_d_dry", m, static_cast<int>(k) + 1);
      with_umf(r, (m == 1 ? u1 : u3)[k]);
      st.runs.push_back(r);
    }
  return st;
}

TEST(SeedVerdicts, UmfErrorIsUnpairedWithWelchsInterval) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  const std::vector<double> u1{0.64, 0.65, 0.66}, u3{0.66, 0.67, 0.68};
  const Verdict v = find(evaluate(bands, umf_study(u1, u3)), "umf_spa_group_d_dry", 3);
  const analysis::SeedEstimate e = *analysis::unpaired_relative(u3, u1);
  EXPECT_TRUE(v.across_seeds);
  EXPECT_NEAR(v.value, 0.02 / 0.65, 1e-12);
  EXPECT_DOUBLE_EQ(v.ci_low, e.low);
  EXPECT_DOUBLE_EQ(v.ci_high, e.high);
  EXPECT_EQ(v.status, Status::pass) << v.note;
  EXPECT_EQ(v.seeds, (std::vector<int>{1, 2, 3}));
  EXPECT_NE(v.note.find("unpaired seeds"), std::string::npos) << v.note;
  // Pairing by seed number would give another interval: the pairs' errors 0.0313, 0.0308, 0.0303.
  const Verdict per_seed = judge(v.band, 3, {0.02 / 0.64, 0.02 / 0.65, 0.02 / 0.66});
  EXPECT_GT(std::abs(per_seed.ci_high - v.ci_high), 0.01);

  // A seed without a fit is left out, named, and the rest stay unpaired.
  Study unfit = umf_study(u1, {0.66, 0.67, 0.68, 0.69});
  RunAnalysis broken = run("group_d_dry", 3, 4);
  broken.defluidization = {{0.0, 0.1, 1.0}};
  broken.umf_error = "no plateau";
  unfit.runs.back() = broken;
  const Verdict partial = find(evaluate(bands, unfit), "umf_spa_group_d_dry", 3);
  EXPECT_TRUE(partial.across_seeds) << partial.note;
  EXPECT_NEAR(partial.value, 0.02 / 0.65, 1e-12);
  EXPECT_NE(partial.note.find("seed 4 left out: u_mf fit at m = 3: no plateau"), std::string::npos) << partial.note;

  // One original seed: no original scatter to be unpaired against; seed 1's own pair, and why.
  Study one = umf_study(u1, u3);
  one.runs.erase(one.runs.begin() + 1, one.runs.begin() + 3);
  const Verdict shared = find(evaluate(bands, one), "umf_spa_group_d_dry", 3);
  EXPECT_FALSE(shared.across_seeds);
  EXPECT_EQ(shared.seeds, std::vector<int>{1});
  EXPECT_NE(shared.note.find("some seeds left out: no run of group_d_dry at m = 1"), std::string::npos) << shared.note;
}

TEST(SeedVerdicts, AnInconclusiveIntervalSaysHowManySeedsDecideIt) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  // An error of +13.8% with a spread: the interval straddles the band's top, 0.10.
  const Verdict v = find(evaluate(bands, umf_study({0.64, 0.65, 0.66}, {0.71, 0.74, 0.77})), "umf_spa_group_d_dry", 3);
  ASSERT_EQ(v.status, Status::inconclusive) << v.value << " [" << v.ci_low << ", " << v.ci_high << "]";
  const std::optional<int> n = analysis::seeds_to_decide(v.value, v.ci_low, v.ci_high, 0.10, 3, true);
  ASSERT_TRUE(n);
  EXPECT_EQ(v.seeds_to_decide, *n);
  EXPECT_GT(v.seeds_to_decide, 3);
  EXPECT_NE(v.note.find("about " + std::to_string(*n) + " seeds a side would decide it"), std::string::npos) << v.note;
  Study st = umf_study({0.64, 0.65, 0.66}, {0.71, 0.74, 0.77});
  const std::string page = report_html(st, {v}, {}, {}, "plots");
  EXPECT_NE(page.find("~" + std::to_string(*n) + " seeds decide"), std::string::npos);
  EXPECT_NE(verdicts_json({v}, st, false).find("\"seeds_to_decide\": " + std::to_string(*n)), std::string::npos);
}

// An interval wider than the band, about a value above it: FAIL needs the interval to leave
// the top edge, not the bottom one (0.177 from 0, but only 0.087 from 0.09).
TEST(SeedVerdicts, TheSeedsToDecideAreCountedFromTheEdgeThatDecides) {
  Band b = load_bands(default_bands_file()).front();
  b.low = 0.0, b.high = 0.09;
  const Verdict v = judge(b, 3, {0.1198, 0.1017, 0.3094});  // H_L's three seeds at m = 3 (n3)
  ASSERT_EQ(v.status, Status::inconclusive);
  ASSERT_LT(v.ci_low, 0.0);
  EXPECT_EQ(v.seeds_to_decide, *analysis::seeds_to_decide(v.value, v.ci_low, v.ci_high, 0.09, 3, true));
  EXPECT_GT(v.seeds_to_decide, *analysis::seeds_to_decide(v.value, v.ci_low, v.ci_high, 0.0, 3, true));
  // A value inside a band narrower than its interval: both edges must go.
  const Verdict inside = judge(b, 3, {0.01, 0.05, 0.08});
  ASSERT_EQ(inside.status, Status::inconclusive);
  ASSERT_LT(inside.ci_low, 0.0);
  ASSERT_GT(inside.ci_high, 0.09);
  EXPECT_EQ(inside.seeds_to_decide,
            std::max(*analysis::seeds_to_decide(inside.value, inside.ci_low, inside.ci_high, 0.0, 3, true),
                     *analysis::seeds_to_decide(inside.value, inside.ci_low, inside.ci_high, 0.09, 3, true)));
}

// Bubbles with a bed-level offset per seed (its own mean size) and per-bubble scatter.
void with_bubbles(RunAnalysis& r, std::mt19937_64& rng, double mean, double bed_sd, int n) {
  std::normal_distribution<double> bed(0.0, bed_sd), bubble(0.0, 0.004);
  const double offset = bed(rng);
  for (double eps : {0.6, 0.7, 0.8}) {
    BubbleLevel l;
    l.eps_bcl = eps;
    for (int k = 0; k < n; ++k) {
      analysis::TrackedBubble b;
      b.D_b = std::max(0.001, mean + offset + bubble(rng));
      l.bubbles.push_back(b);
    }
    r.bubbles.push_back(l);
  }
}

// Group D dry beds at m = 1, 3, 6: three seeds each, 60 bubbles a level; m = 3's bubbles
// `shift` larger, m = 6's 15 mm larger.
Study bubble_study(double shift, int seeds = 3) {
  std::mt19937_64 rng(5);
  Study st = nightly();
  for (int m : {1, 3, 6})
    for (int seed = 1; seed <= seeds; ++seed) {
      RunAnalysis r = run("group_d_dry", m, seed);
      with_bubbles(r, rng, 0.02 + (m == 3 ? shift : m == 6 ? 0.015 : 0.0), 0.001, 60);
      st.runs.push_back(r);
    }
  return st;
}

TEST(SeedVerdicts, BubbleBandsPoolTheSeedsAndCountSeedsNotBubbles) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  const std::vector<Verdict> same = evaluate(bands, bubble_study(0.0));
  const Verdict ks = find(same, "bubble_sizes_m3_like_m1_group_d_07", 3);
  EXPECT_TRUE(ks.across_seeds);
  EXPECT_EQ(ks.status, Status::pass) << ks.note;
  EXPECT_NE(ks.note.find("180 bubbles at m = 3 (seeds 1-3), 180 at m = 1"), std::string::npos) << ks.note;
  EXPECT_NE(ks.note.find("design effect"), std::string::npos) << ks.note;
  const Verdict ratio = find(same, "bubbles_m3_closer_group_d_07", 3);
  EXPECT_TRUE(ratio.across_seeds);
  EXPECT_EQ(ratio.status, Status::pass) << ratio.note;
  EXPECT_LT(ratio.ci_high, 1.0);
  const Verdict scatter = find(same, "bubble_sizes_m3_within_m1_scatter_group_d_07", 3);
  EXPECT_TRUE(scatter.across_seeds);
  EXPECT_NE(scatter.status, Status::fail) << scatter.note;
  EXPECT_LT(scatter.value, 0.10) << scatter.note;

  const std::vector<Verdict> apart = evaluate(bands, bubble_study(0.008));
  EXPECT_EQ(find(apart, "bubble_sizes_m3_like_m1_group_d_07", 3).status, Status::fail);
  const Verdict far = find(apart, "bubble_sizes_m3_within_m1_scatter_group_d_07", 3);
  EXPECT_EQ(far.status, Status::fail) << far.value << " [" << far.ci_low << ", " << far.ci_high << "] " << far.note;
  EXPECT_GT(far.ci_low, 0.10);
}

// SPA drawn from the original's own distribution is, on average over studies, as far from
// the original as the original is from itself: the excess's mean over 50 studies of 3 seeds
// is 0 within 0.012 of the mean D_b (measured over 200 studies: mean 0.0009, sd 0.028, so
// the mean of 50 has an sd of 0.004; the self distance is about 0.06).
TEST(SeedVerdicts, TheExcessOverTheOriginalsScatterIsZeroForAnSpaLikeTheOriginal) {
  std::vector<Band> bands;
  for (const Band& b : load_bands(default_bands_file()))
    if (b.id == "bubble_sizes_m3_within_m1_scatter_group_d_07") bands.push_back(b);
  ASSERT_EQ(bands.size(), 1u);
  std::mt19937_64 rng(9);
  double sum = 0.0;
  const int studies = 50;
  for (int k = 0; k < studies; ++k) {
    Study st = nightly();
    for (int m : {1, 3})
      for (int seed = 1; seed <= 3; ++seed) {
        RunAnalysis r = run("group_d_dry", m, seed);
        with_bubbles(r, rng, 0.02, 0.001, 60);
        st.runs.push_back(r);
      }
    sum += evaluate(bands, st).front().value;
  }
  EXPECT_NEAR(sum / studies, 0.0, 0.012);
}

TEST(SeedVerdicts, OneSeedCannotMeasureTheOriginalsScatter) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  const std::vector<Verdict> vs = evaluate(bands, bubble_study(0.0, 1));
  const Verdict scatter = find(vs, "bubble_sizes_m3_within_m1_scatter_group_d_07", 3);
  EXPECT_EQ(scatter.status, Status::inconclusive);
  EXPECT_NE(scatter.note.find("needs 2 or more seeds with bubbles at m = 1 and at m = 3"), std::string::npos) << scatter.note;
  Study none = nightly();
  EXPECT_EQ(find(evaluate(load_bands(default_bands_file()), none), "bubble_sizes_m3_within_m1_scatter_group_d_07", 3).status,
            Status::not_run) << "no runs: not run, not inconclusive";
  EXPECT_FALSE(find(vs, "bubble_sizes_m3_like_m1_group_d_07", 3).across_seeds) << "one seed: judged per seed as before";
}

// A bubble seen in several snapshots is one bubble: with 60 detections of 10 tracks a side,
// the KS test of one seed counts n_e = 5, not 30, and its p-value says less.
TEST(SeedVerdicts, TheKsTestCountsTracksNotSnapshots) {
  const std::vector<Band> bands = load_bands(default_bands_file());
  Study st = bubble_study(0.004, 1);
  const double p_snapshots = find(evaluate(bands, st), "bubble_sizes_m3_like_m1_group_d_07", 3).value;
  for (RunAnalysis& r : st.runs)
    for (BubbleLevel& l : r.bubbles) l.tracks.resize(10);
  const Verdict v = find(evaluate(bands, st), "bubble_sizes_m3_like_m1_group_d_07", 3);
  EXPECT_GT(v.value, p_snapshots);
  EXPECT_NE(v.note.find("n_e = 5 (at most the tracks')"), std::string::npos) << v.note;
}

}  // namespace
}  // namespace spa::reports
