#include "quantities.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "analysis/metrics.hpp"
#include "analysis/run_record.hpp"
#include "analysis/seed_statistics.hpp"
#include "bands.hpp"
#include "solver/registry.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::reports {

namespace {

using analysis::RunAnalysis, analysis::Study, analysis::BubbleLevel, analysis::SeedSamples;

constexpr double kInf = std::numeric_limits<double>::infinity();

Measured measured(Measured::Kind kind, double v, const std::string& why) {
  Measured x;
  x.kind = kind, x.value = v, x.why = why;
  return x;
}
Measured ok(double v) { return measured(Measured::ok, v, ""); }
Measured missing(const std::string& why) { return measured(Measured::missing, 0.0, why); }
Measured unmeasurable(const std::string& why) { return measured(Measured::unmeasurable, 0.0, why); }
Measured lower_bound(double v, const std::string& why) { return measured(Measured::lower_bound, v, why); }

// "m = 3", or "naive m = 3" for a control arm's bed (m = 1 is the original bed of every arm).
std::string label(SpaMode arm, int m) {
  return (m == 1 || arm == SpaMode::spa ? "" : std::string(mode_name(arm)) + " ") + "m = " + std::to_string(m);
}
std::string label(const RunAnalysis& r) { return label(r.id.mode, r.m); }

// Why a run the band needs is absent: it failed (the solver's diagnosis), or it was not run.
Measured no_run(const Band& b, int m, int seed, const Study& st) {
  if (const analysis::FailedRun* f = st.failure(b.scenario, m, seed))
    return missing(b.scenario + " " + label(st.arm, m) + " failed: " + f->error);
  return missing("no run of " + b.scenario + " at " + label(st.arm, m));
}

std::string eps_text(const Band& b) {
  char text[32];
  std::snprintf(text, sizeof text, "eps_bcl = %g", b.eps_bcl.value_or(std::numeric_limits<double>::quiet_NaN()));
  return text;
}

// u_mf of a run, a lower bound when the bed never fluidized, or why neither.
Measured umf_of(const RunAnalysis& r) {
  if (r.umf) return ok(r.umf->u_mf);
  if (r.never_fluidized) {
    char why[200];
    std::snprintf(why, sizeof why, "%s never fluidized (held at u0 = %.3g m/s, dP reached %.0f%% of the bed's weight): u_mf > %.3g m/s",
                  label(r).c_str(), r.u0_max, 100.0 * r.dP_hold / r.dP_weight, r.u0_max);
    return lower_bound(r.u0_max, why);
  }
  if (r.defluidization.empty()) return unmeasurable(label(r) + " has no defluidization branch");
  return unmeasurable("u_mf fit at " + label(r) + ": " + r.umf_error);
}

// "eps_0 = 0.452, eps_mf = 0.471, eps_end = 0.455 at m = 3": the packing beside a u_mf
// (issue 13: through Ergun, 0.01 in eps moves a Group A u_mf by about 10%).
std::string packing_text(const RunAnalysis& r) {
  if (!(r.packing.height > 0.0)) return "";
  char text[128];
  int n = std::snprintf(text, sizeof text, "eps_0 = %.3f", r.packing.voidage);
  if (!std::isnan(r.eps_mf)) n += std::snprintf(text + n, sizeof text - n, ", eps_mf = %.3f", r.eps_mf);
  if (!std::isnan(r.eps_end)) n += std::snprintf(text + n, sizeof text - n, ", eps_end = %.3f", r.eps_end);
  std::snprintf(text + n, sizeof text - n, " at %s", label(r).c_str());
  return text;
}

// Beside a u_mf whether measured or not: the packing is the first thing to look at either way.
Measured with_packing(Measured u, std::initializer_list<const RunAnalysis*> runs) {
  for (const RunAnalysis* r : runs) {
    const std::string p = packing_text(*r);
    if (!p.empty()) u.detail += (u.detail.empty() ? "" : "; ") + p;
  }
  return u;
}

Measured umf(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis* run = st.find(b.scenario, m, seed);
  return run ? with_packing(umf_of(*run), {run}) : no_run(b, m, seed, st);
}

Measured umf_over_wen_yu(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis* run = st.find(b.scenario, m, seed);
  if (!run) return no_run(b, m, seed, st);
  Measured u = umf_of(*run);
  if (u.kind == Measured::ok || u.kind == Measured::lower_bound) u.value /= run->umf_wen_yu;
  return with_packing(u, {run});
}

Measured umf_wen_yu(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis* run = st.find(b.scenario, m, seed);
  return run ? ok(run->umf_wen_yu) : no_run(b, m, seed, st);
}

// A bed that never fluidized bounds its relative error from below; an original bed that
// never fluidized leaves nothing to compare with.
Measured umf_relative_to_m1(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis *run = st.find(b.scenario, m, seed), *ref = st.find(b.scenario, 1, seed);
  if (!run) return no_run(b, m, seed, st);
  if (!ref) return no_run(b, 1, seed, st);
  Measured u = umf_of(*run);
  const Measured u1 = umf_of(*ref);
  if (u.kind != Measured::ok && u.kind != Measured::lower_bound) return with_packing(u, {run, ref});
  if (u1.kind == Measured::lower_bound) return with_packing(unmeasurable(u1.why), {run, ref});
  if (u1.kind != Measured::ok) return with_packing(u1, {run, ref});
  u.value = analysis::relative_error(u.value, u1.value);
  return with_packing(u, {run, ref});
}

std::string values_text(const std::vector<double>& x) {
  std::string s;
  char v[32];
  for (double u : x) std::snprintf(v, sizeof v, "%.4g", u), s += (s.empty() ? "" : ", ") + std::string(v);
  return s;
}

std::vector<int> union_of(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

// The error of the seeds' mean u_mf against the original seeds' mean, unpaired, over the seeds
// with a fit (the others named); nullopt (each seed judged alone) when a side has fewer than 2
// fits, or a u_mf is only a bound (a bed that never fluidized has no mean to take).
std::optional<Measured> umf_relative_across(const Band& b, int m, const Study& st) {
  if (m == 1) return std::nullopt;
  std::vector<double> u[2];
  std::vector<int> seeds[2];
  std::string left_out;
  for (int side : {0, 1})
    for (int seed : st.seeds_of(b.scenario, side == 0 ? m : 1)) {
      const RunAnalysis* run = st.find(b.scenario, side == 0 ? m : 1, seed);
      if (!run) return std::nullopt;
      const Measured x = umf_of(*run);
      if (x.kind == Measured::lower_bound) return std::nullopt;
      if (x.kind != Measured::ok) {
        left_out += "; seed " + std::to_string(seed) + " left out: " + x.why;
        continue;
      }
      u[side].push_back(x.value), seeds[side].push_back(seed);
    }
  const std::optional<analysis::SeedEstimate> e = analysis::unpaired_relative(u[0], u[1]);
  if (!e) return std::nullopt;
  Measured out = ok(e->value);
  out.ci_low = e->low, out.ci_high = e->high;
  out.seeds = union_of(seeds[0], seeds[1]);
  out.seeds_per_side = static_cast<int>(std::min(u[0].size(), u[1].size()));
  out.student = true;
  char dof[48];
  std::snprintf(dof, sizeof dof, "; Welch's %.1f degrees of freedom", e->dof);
  out.detail = "unpaired seeds (the beds of two m share no particle): u_mf at " + label(st.arm, m) + " (seeds " +
               analysis::seeds_text(seeds[0]) + ") " + values_text(u[0]) + " m/s, at m = 1 (seeds " +
               analysis::seeds_text(seeds[1]) + ") " + values_text(u[1]) + " m/s" + dof + left_out;
  return out;
}

Measured H_L_mean_relative_error(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis *run = st.find(b.scenario, m, seed), *ref = st.find(b.scenario, 1, seed);
  if (!run) return no_run(b, m, seed, st);
  if (!ref) return no_run(b, 1, seed, st);
  return ok(analysis::mean_relative_error(run->t, run->H_L, ref->t, ref->H_L));
}

// t_b(m) − t_b(the next smaller m of the ladder); +inf for a bed that never broke through.
Measured breakthrough_delay(const Band& b, int m, int seed, const Study& st) {
  const auto rung = std::find(kPaperMagnifications.begin(), kPaperMagnifications.end(), m);
  const int previous = rung == kPaperMagnifications.begin() || rung == kPaperMagnifications.end() ? 1 : *(rung - 1);
  const RunAnalysis *run = st.find(b.scenario, m, seed), *ref = st.find(b.scenario, previous, seed);
  if (!run) return no_run(b, m, seed, st);
  if (!ref) return no_run(b, previous, seed, st);
  const double t = run->mixing.t_breakthrough.value_or(kInf), t_prev = ref->mixing.t_breakthrough.value_or(kInf);
  if (std::isinf(t) && std::isinf(t_prev))
    return unmeasurable("neither " + label(*ref) + " nor " + label(*run) + " broke through within the run");
  // A bed that has not broken through by the end of a run shorter than the paper's
  // breakthrough time may yet do so: +inf is then no evidence of a late breakthrough.
  for (const RunAnalysis* r : {run, ref})
    if (std::isinf(r->mixing.t_breakthrough.value_or(kInf)) && b.paper_at.count(r->m) && r->t.back() < b.paper_at.at(r->m)) {
      char why[160];
      std::snprintf(why, sizeof why, "%s did not break through within its %.3g s run, shorter than the paper's %.3g s",
                    label(*r).c_str(), r->t.back(), b.paper_at.at(r->m));
      return unmeasurable(why);
    }
  return ok(t - t_prev);
}

Measured bubble_area_median(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis* run = st.find(b.scenario, m, seed);
  if (!run) return no_run(b, m, seed, st);
  const BubbleLevel* l = run->level(b.eps_bcl.value_or(NAN));
  if (!l) return unmeasurable(label(*run) + " has no bubble analysis at " + eps_text(b));
  std::vector<std::pair<double, double>> by_size;  // (D_b, area)
  double total = 0.0;
  for (const auto& bub : l->bubbles) by_size.emplace_back(bub.D_b, bub.area), total += bub.area;
  if (by_size.empty()) return unmeasurable(label(*run) + ": no bubbles at " + eps_text(b));
  std::sort(by_size.begin(), by_size.end());
  double below = 0.0;
  for (const auto& [d, a] : by_size)
    if ((below += a) >= 0.5 * total) return ok(d);
  return ok(by_size.back().first);
}

// A bubble seen in k snapshots is one bubble: the distinct bubbles behind n values of a level
// are its tracks (n itself for a level analysed without tracking).
double distinct_bubbles(const BubbleLevel& l, std::size_t n) { return static_cast<double>(l.tracks.empty() ? n : l.tracks.size()); }
double effective_size(double a, double b) { return a + b > 0.0 ? a * b / (a + b) : 0.0; }

// W1(D_b(m), D_b(1)) / W1(D_b(6), D_b(1)); a bed without bubbles is as far from the original as
// can be; NaN when neither m nor 6 has bubbles or the original has none.
double w1_ratio(const std::vector<double>& d, const std::vector<double>& d1, const std::vector<double>& d6) {
  if (d1.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double w = d.empty() ? kInf : analysis::wasserstein1(d, d1), w6 = d6.empty() ? kInf : analysis::wasserstein1(d6, d1);
  if (std::isinf(w) && std::isinf(w6)) return std::numeric_limits<double>::quiet_NaN();
  if (w6 == 0.0) return w == 0.0 ? 1.0 : kInf;
  return std::isinf(w6) ? 0.0 : w / w6;
}

Measured bubble_w1_ratio_to_m6(const Band& b, int m, int seed, const Study& st) {
  const RunAnalysis *run = st.find(b.scenario, m, seed), *ref = st.find(b.scenario, 1, seed),
                    *six = st.find(b.scenario, 6, seed);
  if (!run) return no_run(b, m, seed, st);
  if (!ref) return no_run(b, 1, seed, st);
  if (!six) return no_run(b, 6, seed, st);
  const double eps = b.eps_bcl.value_or(NAN);
  const BubbleLevel *l = run->level(eps), *l1 = ref->level(eps), *l6 = six->level(eps);
  if (!l || !l1 || !l6) return unmeasurable("no bubble analysis at " + eps_text(b));
  const std::vector<double> d = diameters(*l), d1 = diameters(*l1), d6 = diameters(*l6);
  if (d1.empty()) return unmeasurable("no bubbles in the original bed at " + eps_text(b));
  // The KS bands' minimum sample: a W1 of two bubbles decides nothing the KS test on them could
  // not; n_e of the distinct bubbles (tracks), as there.
  const double n_e = effective_size(distinct_bubbles(*l, d.size()), distinct_bubbles(*l1, d1.size()));
  if (!d.empty() && n_e < analysis::kKsMinEffectiveSize) {
    char why[180];
    std::snprintf(why, sizeof why, "%zu bubbles at %s, %zu at m = 1 (%s): n_e = %.3g (at most the tracks'), below the %.0g a comparison needs",
                  d.size(), label(*run).c_str(), d1.size(), eps_text(b).c_str(), n_e, analysis::kKsMinEffectiveSize);
    return unmeasurable(why);
  }
  const double r = w1_ratio(d, d1, d6);
  if (std::isnan(r)) return unmeasurable("no bubbles in the " + label(*run) + " and " + label(*six) + " beds at " + eps_text(b));
  return ok(r);
}

// The bubbles of a run at the band's eps_bcl, or why there are none to compare.
const BubbleLevel* level_of(const Band& b, const RunAnalysis& run, std::string& why) {
  const BubbleLevel* l = run.level(b.eps_bcl.value_or(NAN));
  if (!l) why = label(run) + " has no bubble analysis at " + eps_text(b);
  return l;
}

// The two-sample KS test of a bubble property at m against the same seed's m = 1 at the
// band's eps_bcl: its p-value, with the sample sizes. An empty sample is no evidence.
Measured ks_p_vs_m1(const Band& b, int m, int seed, const Study& st, const char* what,
                    std::vector<double> (*values)(const BubbleLevel&)) {
  const RunAnalysis *run = st.find(b.scenario, m, seed), *ref = st.find(b.scenario, 1, seed);
  if (!run) return no_run(b, m, seed, st);
  if (!ref) return no_run(b, 1, seed, st);
  std::string why;
  const BubbleLevel *l = level_of(b, *run, why), *l1 = l ? level_of(b, *ref, why) : nullptr;
  if (!l || !l1) return unmeasurable(why);
  const std::vector<double> x = values(*l), x1 = values(*l1);
  const std::string counts = std::to_string(x.size()) + " " + what + " at " + label(*run) + ", " + std::to_string(x1.size()) +
                             " at m = 1";
  if (x.empty() || x1.empty()) return unmeasurable(counts + " (" + eps_text(b) + "): nothing to test");
  // The p-value is the asymptotic one (analysis/metrics.hpp), which holds from n_e = 4 on;
  // below that there is no p to judge by. A bubble seen in k snapshots is one bubble: n_e is
  // at most the tracks'.
  const double n_e = std::min(effective_size(static_cast<double>(x.size()), static_cast<double>(x1.size())),
                              effective_size(distinct_bubbles(*l, x.size()), distinct_bubbles(*l1, x1.size())));
  if (n_e < analysis::kKsMinEffectiveSize) {
    char why[96];
    std::snprintf(why, sizeof why, "): n_e = %.3g (at most the tracks'), below the %.0g", n_e, analysis::kKsMinEffectiveSize);
    return unmeasurable(counts + " (" + eps_text(b) + why + " the KS p-value needs");
  }
  const double D = analysis::ks_statistic(x, x1);
  Measured out = ok(analysis::ks_p_value(D, n_e));
  char d[96];
  std::snprintf(d, sizeof d, ", KS D = %.3f, n_e = %.3g (at most the tracks')", D, n_e);
  out.detail = counts + d;
  return out;
}

Measured bubble_ks_p_vs_m1(const Band& b, int m, int seed, const Study& st) {
  return ks_p_vs_m1(b, m, seed, st, "bubbles", &analysis::diameters);
}

Measured rise_velocity_ks_p_vs_m1(const Band& b, int m, int seed, const Study& st) {
  return ks_p_vs_m1(b, m, seed, st, "tracked bubbles", &analysis::rise_velocities);
}

// A bubble property at the band's eps_bcl on every seed of the arm at m: one sample a seed
// that has the level (seeds without bubbles there keep an empty sample).
struct SeedSet {
  SeedSamples samples;
  std::vector<int> seeds;
  double tracks = 0.0;  // distinct bubbles (distinct_bubbles)
};
SeedSet seed_set(const Band& b, int m, const Study& st, std::vector<double> (*values)(const BubbleLevel&)) {
  SeedSet out;
  for (int seed : st.seeds_of(b.scenario, m))
    if (const RunAnalysis* r = st.find(b.scenario, m, seed))
      if (const BubbleLevel* l = r->level(b.eps_bcl.value_or(NAN))) {
        out.samples.push_back(values(*l)), out.seeds.push_back(seed);
        out.tracks += distinct_bubbles(*l, out.samples.back().size());
      }
  return out;
}

// n_e of the two sides' distinct bubbles: no test of snapshot samples knows more than that.
double track_n_e(const SeedSet& x, const SeedSet& x1) { return effective_size(x.tracks, x1.tracks); }

std::vector<double> pooled(const std::vector<const std::vector<double>*>& seeds) {
  std::vector<double> out;
  for (const std::vector<double>* s : seeds) out.insert(out.end(), s->begin(), s->end());
  return out;
}

std::size_t total(const SeedSamples& s) {
  std::size_t n = 0;
  for (const std::vector<double>& v : s) n += v.size();
  return n;
}

// Too few bubbles at m against m = 1 to compare at all: the pooled samples' effective size
// over the seeds' design effect below what the KS p-value needs (the same rule for every
// bubble band, so a W1 of two bubbles does not decide where the KS test on them cannot).
std::optional<std::string> too_few(const Band& b, int m, const Study& st, const SeedSet& x, const SeedSet& x1, const char* what) {
  const std::string counts = std::to_string(total(x.samples)) + " " + what + " in " + std::to_string(x.samples.size()) +
                             " seeds at " + label(st.arm, m) + ", " + std::to_string(total(x1.samples)) + " in " +
                             std::to_string(x1.samples.size()) + " at m = 1 (" + eps_text(b) + ")";
  const std::optional<analysis::ClusteredKs> k = analysis::clustered_ks_p(x.samples, x1.samples, track_n_e(x, x1));
  if (!k) return counts + ": fewer than 2 seeds with " + what + " on a side";
  if (k->n_e_eff < analysis::kKsMinEffectiveSize) {
    char why[160];
    std::snprintf(why, sizeof why, ": n_e = %.3g, over the seeds' design effect %.2f and at most the tracks', is %.3g, below the %.0g a comparison needs",
                  k->n_e, k->design_effect, k->n_e_eff, analysis::kKsMinEffectiveSize);
    return counts + why;
  }
  return std::nullopt;
}

Measured from_bootstrap(const analysis::SeedEstimate& e, const SeedSet& x, const SeedSet& x1) {
  Measured out = ok(e.value);
  out.ci_low = e.low, out.ci_high = e.high;
  out.seeds = union_of(x.seeds, x1.seeds);
  out.seeds_per_side = static_cast<int>(std::min(x.samples.size(), x1.samples.size()));
  return out;
}

// W1 ratio of the pooled samples, each m's seeds resampled for the interval.
std::optional<Measured> bubble_w1_ratio_across(const Band& b, int m, const Study& st) {
  const SeedSet x = seed_set(b, m, st, &analysis::diameters), x1 = seed_set(b, 1, st, &analysis::diameters),
                x6 = seed_set(b, 6, st, &analysis::diameters);
  if (x.samples.size() < 2 || x1.samples.size() < 2 || x6.samples.size() < 2) return std::nullopt;
  if (total(x1.samples) == 0) return unmeasurable("no bubbles in the original beds at " + eps_text(b));
  if (const auto why = too_few(b, m, st, x, x1, "bubbles")) return unmeasurable(*why);
  const auto ratio = [](const analysis::ArmDraw& d) { return w1_ratio(pooled(d[0]), pooled(d[1]), pooled(d[2])); };
  Measured out = from_bootstrap(analysis::seed_bootstrap({x.samples, x1.samples, x6.samples}, ratio), x, x1);
  out.seeds = union_of(out.seeds, x6.seeds);
  out.detail = "the bubbles of every seed pooled per m (" + std::to_string(total(x.samples)) + " at " + label(st.arm, m) + ", " +
               std::to_string(total(x1.samples)) + " at m = 1, " + std::to_string(total(x6.samples)) + " at " + label(st.arm, 6) +
               "); 95% interval: the seeds resampled, 2000 draws";
  if (std::isnan(out.value)) return unmeasurable("no bubbles at " + label(st.arm, m) + " nor at " + label(st.arm, 6) + " (" + eps_text(b) + ")");
  return out;
}

// The KS test of the pooled samples with the seeds' design effect.
std::optional<Measured> ks_across(const Band& b, int m, const Study& st, const char* what,
                                  std::vector<double> (*values)(const BubbleLevel&)) {
  const SeedSet x = seed_set(b, m, st, values), x1 = seed_set(b, 1, st, values);
  if (x.samples.size() < 2 || x1.samples.size() < 2) return std::nullopt;
  if (const auto why = too_few(b, m, st, x, x1, what)) return unmeasurable(*why);
  const double n_e_tracks = track_n_e(x, x1);
  const analysis::ClusteredKs k = *analysis::clustered_ks_p(x.samples, x1.samples, n_e_tracks);
  Measured out = ok(k.p);
  out.seeds = union_of(x.seeds, x1.seeds);
  char d[260];
  std::snprintf(d, sizeof d, " pooled over the seeds: KS D = %.3f, n_e = %.3g over the seeds' design effect %.2f = %.3g, "
                "at most the %.3g of the distinct bubbles (tracks %.0f and %.0f): n_e %.3g",
                k.D, k.n_e, k.design_effect, k.n_e / k.design_effect, n_e_tracks, x.tracks, x1.tracks, k.n_e_eff);
  out.detail = std::to_string(total(x.samples)) + " " + what + " at " + label(st.arm, m) + " (seeds " +
               analysis::seeds_text(x.seeds) + "), " + std::to_string(total(x1.samples)) + " at m = 1 (seeds " +
               analysis::seeds_text(x1.seeds) + ")" + d;
  return out;
}

std::optional<Measured> bubble_ks_across(const Band& b, int m, const Study& st) {
  return ks_across(b, m, st, "bubbles", &analysis::diameters);
}
std::optional<Measured> rise_velocity_ks_across(const Band& b, int m, const Study& st) {
  return ks_across(b, m, st, "tracked bubbles", &analysis::rise_velocities);
}

// The mean W1 between a bed at m and an original bed (every pair of seeds) less the mean W1
// between two original beds (every pair of distinct seeds), over the original's mean |x|:
// 0 when SPA is as close to the original as the original is to itself. Both are distances
// between two single beds, so their finite-sample parts are alike, and a difference of two
// means is unbiased where their ratio is not (over 3 pairs of original seeds the ratio of
// two alike distances averages 1.28, measured on synthetic beds). Seeds without a value at
// the level are left out.
std::optional<Measured> w1_over_m1_scatter_across(const Band& b, int m, const Study& st, const char* what,
                                                  std::vector<double> (*values)(const BubbleLevel&)) {
  SeedSet x = seed_set(b, m, st, values), x1 = seed_set(b, 1, st, values);
  if (x.samples.size() < 2 || x1.samples.size() < 2) return std::nullopt;  // per seed: why not, or not run
  if (const auto why = too_few(b, m, st, x, x1, what)) return unmeasurable(*why);
  for (SeedSet* s : {&x, &x1})
    for (std::size_t k = s->samples.size(); k-- > 0;)
      if (s->samples[k].empty()) s->samples.erase(s->samples.begin() + k), s->seeds.erase(s->seeds.begin() + k);
  const auto distances = [](const analysis::ArmDraw& d, double& cross, double& self) {
    cross = self = 0.0;
    int n_self = 0;
    for (const std::vector<double>* a : d[0])
      for (const std::vector<double>* r : d[1]) cross += analysis::wasserstein1(*a, *r);
    cross /= static_cast<double>(d[0].size() * d[1].size());
    for (std::size_t i = 0; i < d[1].size(); ++i)
      for (std::size_t j = i + 1; j < d[1].size(); ++j)
        if (d[1][i] != d[1][j]) self += analysis::wasserstein1(*d[1][i], *d[1][j]), ++n_self;  // a seed drawn twice is no pair
    self = n_self ? self / n_self : std::numeric_limits<double>::quiet_NaN();
  };
  double scale = 0.0;  // the original's mean |x|, fixed: the yardstick is not resampled
  std::size_t n1 = 0;
  for (const std::vector<double>& s : x1.samples)
    for (double v : s) scale += std::abs(v), ++n1;
  scale /= static_cast<double>(n1);
  if (!(scale > 0.0)) return unmeasurable("the original beds' " + std::string(what) + " are all 0 at " + eps_text(b));
  const auto excess = [&](const analysis::ArmDraw& d) {
    double cross, self;
    distances(d, cross, self);
    return (cross - self) / scale;
  };
  Measured out = from_bootstrap(analysis::seed_bootstrap({x.samples, x1.samples}, excess), x, x1);
  analysis::ArmDraw as_is(2);
  for (int a : {0, 1})
    for (const std::vector<double>& s : (a == 0 ? x : x1).samples) as_is[a].push_back(&s);
  double cross, self;
  distances(as_is, cross, self);
  char d[280];
  std::snprintf(d, sizeof d, "W1 over the original's mean |x| (%.4g): %.3g between a bed at %s and an original bed (%zu pairs), "
                "%.3g between two original beds (%zu pairs); 95%% interval: the seeds resampled, 2000 draws",
                scale, cross / scale, label(st.arm, m).c_str(), x.samples.size() * x1.samples.size(), self / scale,
                x1.samples.size() * (x1.samples.size() - 1) / 2);
  out.detail = d;
  return out;
}

std::optional<Measured> bubble_w1_scatter_across(const Band& b, int m, const Study& st) {
  return w1_over_m1_scatter_across(b, m, st, "bubbles", &analysis::diameters);
}
std::optional<Measured> rise_velocity_w1_scatter_across(const Band& b, int m, const Study& st) {
  return w1_over_m1_scatter_across(b, m, st, "tracked bubbles", &analysis::rise_velocities);
}

// Per seed there is no original scatter to judge by.
Measured needs_seeds(const Band& b, int m, int seed, const Study& st) {
  if (!st.find(b.scenario, m, seed)) return no_run(b, m, seed, st);
  return unmeasurable("needs 2 or more seeds with bubbles at m = 1 and at " + label(st.arm, m) +
                      ": the original beds' scatter among themselves is the yardstick");
}

constexpr std::array kQuantities{
    Quantity{"umf_relative_to_m1", "-", false,
             "(u_mf(m) - u_mf(1)) / u_mf(1), the seeds' means unpaired",
             &umf_relative_to_m1, "defluidization", &umf_relative_across},
    Quantity{"umf_over_wen_yu", "-", false, "u_mf(m) / Wen-Yu u_mf of the original particle", &umf_over_wen_yu,
             "defluidization"},
    Quantity{"umf", "m/s", false, "u_mf from the defluidization branch", &umf, "defluidization"},
    Quantity{"umf_wen_yu", "m/s", false, "Wen-Yu (1966) u_mf of the scenario's particle and gas", &umf_wen_yu,
             "defluidization"},
    Quantity{"H_L_mean_relative_error", "-", false, "mean |H_L(m) - H_L(1)| / H_L(1) over the common time range",
             &H_L_mean_relative_error, "H_L"},
    Quantity{"breakthrough_delay", "s", false, "t_b(m) - t_b(previous m); never broken through = +inf",
             &breakthrough_delay, "H_L"},
    Quantity{"bubble_w1_ratio_to_m6", "-", true, "W1(D_b(m), D_b(1)) / W1(D_b(6), D_b(1)), seeds pooled",
             &bubble_w1_ratio_to_m6, "bubble_sizes", &bubble_w1_ratio_across},
    Quantity{"bubble_area_median", "m", true, "area-weighted median D_b", &bubble_area_median,
             "bubble_sizes"},
    Quantity{"bubble_ks_p_vs_m1", "-", true,
             "KS p-value of D_b(m) against D_b(1), seeds pooled",
             &bubble_ks_p_vs_m1, "bubble_cdf", &bubble_ks_across},
    Quantity{"rise_velocity_ks_p_vs_m1", "-", true,
             "KS p-value of u_b(m) against u_b(1), seeds pooled",
             &rise_velocity_ks_p_vs_m1, "rise_velocity", &rise_velocity_ks_across},
    Quantity{"bubble_w1_excess_over_m1_scatter", "-", true,
             "W1 of D_b to m = 1 beyond m = 1's own scatter, / mean D_b",
             &needs_seeds, "bubble_cdf", &bubble_w1_scatter_across},
    Quantity{"rise_velocity_w1_excess_over_m1_scatter", "-", true,
             "W1 of u_b to m = 1 beyond m = 1's own scatter, / mean |u_b|",
             &needs_seeds, "rise_velocity", &rise_velocity_w1_scatter_across},
};

}  // namespace

std::span<const Quantity> quantities() { return kQuantities; }

const Quantity& find_quantity(std::string_view name) { return find_by_name(kQuantities, name, "quantity"); }

}  // namespace spa::reports
