#include "quantities.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/metrics.hpp"
#include "bands.hpp"
#include "solver/registry.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::reports {

namespace {

using analysis::RunAnalysis, analysis::Study, analysis::BubbleLevel;

constexpr double kInf = std::numeric_limits<double>::infinity();

Measured ok(double v) { return {Measured::ok, v, "", ""}; }
Measured missing(const std::string& why) { return {Measured::missing, 0.0, why, ""}; }
Measured unmeasurable(const std::string& why) { return {Measured::unmeasurable, 0.0, why, ""}; }
Measured lower_bound(double v, const std::string& why) { return {Measured::lower_bound, v, why, ""}; }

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
  // A bed without bubbles is as far from the original as can be.
  const double w = d.empty() ? kInf : analysis::wasserstein1(d, d1);
  const double w6 = d6.empty() ? kInf : analysis::wasserstein1(d6, d1);
  if (std::isinf(w) && std::isinf(w6)) return unmeasurable("no bubbles in the " + label(*run) + " and " + label(*six) + " beds at " + eps_text(b));
  if (w6 == 0.0) return ok(w == 0.0 ? 1.0 : kInf);
  return ok(std::isinf(w6) ? 0.0 : w / w6);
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
  // below that there is no p to judge by.
  const double n_e = static_cast<double>(x.size()) * static_cast<double>(x1.size()) / static_cast<double>(x.size() + x1.size());
  if (n_e < analysis::kKsMinEffectiveSize) {
    char why[64];
    std::snprintf(why, sizeof why, "): n_e = %.3g, below the %.0g", n_e, analysis::kKsMinEffectiveSize);
    return unmeasurable(counts + " (" + eps_text(b) + why + " the KS p-value needs");
  }
  Measured out = ok(analysis::ks_p_value(x, x1));
  char d[32];
  std::snprintf(d, sizeof d, ", KS D = %.3f", analysis::ks_statistic(x, x1));
  out.detail = counts + d;
  return out;
}

Measured bubble_ks_p_vs_m1(const Band& b, int m, int seed, const Study& st) {
  return ks_p_vs_m1(b, m, seed, st, "bubbles", &analysis::diameters);
}

Measured rise_velocity_ks_p_vs_m1(const Band& b, int m, int seed, const Study& st) {
  return ks_p_vs_m1(b, m, seed, st, "tracked bubbles", &analysis::rise_velocities);
}

constexpr std::array kQuantities{
    Quantity{"umf_relative_to_m1", "-", false, "(u_mf(m) - u_mf(1)) / u_mf(1), same seed", &umf_relative_to_m1,
             "defluidization"},
    Quantity{"umf_over_wen_yu", "-", false, "u_mf(m) / Wen-Yu u_mf of the original particle", &umf_over_wen_yu,
             "defluidization"},
    Quantity{"umf", "m/s", false, "u_mf from the defluidization branch", &umf, "defluidization"},
    Quantity{"umf_wen_yu", "m/s", false, "Wen-Yu (1966) u_mf of the scenario's particle and gas", &umf_wen_yu,
             "defluidization"},
    Quantity{"H_L_mean_relative_error", "-", false, "mean |H_L(m) - H_L(1)| / H_L(1) over the common time range",
             &H_L_mean_relative_error, "H_L"},
    Quantity{"breakthrough_delay", "s", false, "t_b(m) - t_b(previous m); never broken through = +inf",
             &breakthrough_delay, "H_L"},
    Quantity{"bubble_w1_ratio_to_m6", "-", true, "W1(D_b(m), D_b(1)) / W1(D_b(6), D_b(1)) at eps_bcl",
             &bubble_w1_ratio_to_m6, "bubble_sizes"},
    Quantity{"bubble_area_median", "m", true, "area-weighted median D_b at eps_bcl", &bubble_area_median,
             "bubble_sizes"},
    Quantity{"bubble_ks_p_vs_m1", "-", true, "two-sample KS p-value of D_b(m) against D_b(1) at eps_bcl",
             &bubble_ks_p_vs_m1, "bubble_sizes"},
    Quantity{"rise_velocity_ks_p_vs_m1", "-", true, "two-sample KS p-value of u_b(m) against u_b(1) at eps_bcl",
             &rise_velocity_ks_p_vs_m1, "rise_velocity"},
};

}  // namespace

std::span<const Quantity> quantities() { return kQuantities; }

const Quantity& find_quantity(std::string_view name) { return find_by_name(kQuantities, name, "quantity"); }

}  // namespace spa::reports
