#pragma once
// Stepped defluidization: u0 lowered in steps, each step held until the bed's pressure drop
// is steady, and dP averaged over the steady part of each hold. This is u_mf as a bench
// measures it. A continuous ramp reads a bed that is still collapsing, so its u_mf moves
// with the ramp rate (studies/findings.md, section 7: +12 points at a 3x slower ramp).
// The runner's controller (studies/defluidization.hpp) decides with summarize_hold when a
// hold ends. The analysis reads the same summaries back from holds.csv
// (analysis/run_record.hpp) and fits u_mf to them (umf.hpp, fit_umf_curve).
//
// The steady part of a hold is the last half of the hold so far. The bed takes back its
// weight from the gas in the first part of a hold, and the second half is what it settled
// to. Over that part, dP(t) gets a least-squares line. The hold is steady when the line's
// drift over the part, |slope| · length, is at most the larger of
//   - the scatter of dP about the line (rms). A drift below the scatter cannot be told from
//     it in that window: a bubbling bed is steady in that sense, and it is averaged.
//   - max_drift · the bed's weight per area. A fixed bed hardly fluctuates, and it must
//     still settle to within a small share of its weight: 0.5% of the weight at u_mf is
//     0.5% in u_mf on a linear fixed-bed branch.
// A hold lasts at least `hold` and at most hold_limit · hold. A hold that reaches the limit
// unsteady ends there and is kept, flagged (Hold::steady false); the analysis counts such
// holds and the u_mf table shows the count.
//
// Units: s, m/s, Pa.

#include <span>
#include <vector>

#include "solver/params.hpp"
#include "umf.hpp"

namespace spa::analysis {

struct HoldRule {
  double hold = 0.2;         // T: the shortest hold, s
  double hold_limit = 4.0;   // the longest hold, in T
  double max_drift = 0.005;  // the drift always accepted, as a share of the bed's weight per area
  void validate() const;     // throws ParameterError naming the bad value
};

// The rule as a scenario sets it ([defluidization] section), defaults above.
inline constexpr ParamDecl<HoldRule> kHoldParams[] = {
    {"hold", "s", &HoldRule::hold, positive(), "T, the shortest hold of each u0 step"},
    {"hold_limit", "", &HoldRule::hold_limit, Interval{1.0, 1e3, true, true},
     "the longest hold, in T: a hold still unsteady there ends, flagged"},
    {"max_drift", "", &HoldRule::max_drift, Interval{0.0, 1.0, false, true},
     "drift of dP over a hold's steady half that is always accepted, as a share of the bed's weight per area"},
};

// One hold at one u0: when it ran, and its steady part's mean, scatter and drift.
struct Hold {
  double u0 = 0.0;                       // m/s
  double t_start = 0.0, t_end = 0.0;     // the hold, s
  double t_steady = 0.0;                 // start of its steady part, s
  std::size_t n = 0;                     // samples in the steady part
  double dP = 0.0, dP_rms = 0.0;         // mean of dP over the steady part and the scatter about its line, Pa
  double drift = 0.0;                    // |slope| · (t_end - t_steady), Pa
  bool steady = false;                   // drift within the rule (see above)
};

// The hold made by `samples` (all at one u0, in time order, from the hold's start):
// its steady part's statistics against the rule, with dP_weight the bed's weight per
// area (Pa). Throws ParameterError when samples is empty, or when they are not all at one
// u0 or not in time order.
Hold summarize_hold(std::span<const UmfSample> samples, double t_start, double dP_weight, const HoldRule& rule);

// Whether a hold that has run so far should end: steady after at least T, or at the limit.
bool hold_ends(const Hold& h, const HoldRule& rule);

// The points the u_mf fit takes from a stepped run: one per hold, (t_end, u0, dP), by u0.
std::vector<UmfSample> hold_points(std::span<const Hold> holds);

}  // namespace spa::analysis
