#pragma once
// Verdicts: every band of reference/bands.ini checked on a study, per magnification.
//
//   PASS          the measured value (one seed) or its 95% confidence interval (several
//                 seeds: see below) lies in the band
//   FAIL          the value, or the whole interval, lies outside the band
//   INCONCLUSIVE  the interval straddles an edge of the band (more seeds would decide), or
//                 the runs exist but the quantity cannot be measured from them (e.g. no
//                 bubbles in the original bed) — the note says which
//   NOT-RUN       the band does not apply to this preset, or the runs it needs are absent
//
// Several seeds. The beds of two m share no particle (an m = 3 bed is a new pour, not a
// coarsened copy of the m = 1 bed of its seed number), so nothing is paired by seed where the
// quantity allows otherwise (reports/quantities.hpp's across_seeds, analysis/seed_statistics.hpp):
//   u_mf's error     unpaired: the seeds' mean at m against the original seeds' mean, Welch's
//                    interval with the delta method (needs 2 seeds a side)
//   bubble bands     the bubbles (D_b per snapshot, u_b per track) of every seed pooled, and
//                    intervals or p-values that count seeds, not bubbles (the bubbles of one
//                    bed are not independent draws): a bootstrap over seeds, or the KS test with
//                    its effective size over the seeds' design effect
//   per seed         every other quantity (H_L's error, a breakthrough delay, a u_mf that is
//                    only a bound), and any of the above with one seed a side: the quantity on
//                    each seed number's own pair of beds, mean ± t_{0.975, n−1} s / sqrt(n). A
//                    distance between two curves (H_L) is one draw per pair, whichever beds are
//                    paired, so pairing by seed number costs nothing there.
// An INCONCLUSIVE interval's note says how many seeds a side would decide it at the observed
// spread (seeds_to_decide), and the report's cell shows it.
//
// Edges belong to the band. With a sample that is infinite (a bed that never broke
// through) or only a lower bound (a bed that never fluidized has u_mf > its largest u0),
// the mean is meaningless: then each seed is judged alone — a bound above the band is
// outside it, a bound below its top decides nothing — and the verdict is PASS or FAIL when
// all seeds agree, INCONCLUSIVE otherwise.
//
// Control arms (`all --controls naive`): the same bands, measured on the control's beds
// against the same m = 1, at every m > 1 of a band, in verdicts of their own (`arm`). They
// show what the bands can detect (reports/sensitivity.hpp) and never change the exit status.
// Exit status of a nightly job: 1 when any verdict is FAIL, else 0. NOT-RUN is reported,
// not failed (a paper-scale band is NOT-RUN at every nightly). INCONCLUSIVE fails only in
// strict mode (`--strict`, on in the nightly preset): a band that applies to the preset
// and could not be measured is then a failure with its reason, so a nightly whose fits
// all broke is not green.

#include <string>
#include <vector>

#include "bands.hpp"
#include "analysis/study.hpp"

namespace spa::reports {

enum class Status { pass, fail, inconclusive, not_run };
const char* status_name(Status s);  // "PASS", "FAIL", "INCONCLUSIVE", "NOT-RUN"

struct Verdict {
  Band band;
  int m = 1;
  SpaMode arm = SpaMode::spa;    // spa, or the control arm measured
  Status status = Status::not_run;
  std::vector<int> seeds;        // the seeds measured
  std::vector<double> samples;   // one per seed
  std::vector<bool> lower_bounds;  // per sample: only a lower bound of the quantity (empty: none is)
  bool lower_bound = false;        // value (the mean) is a lower bound: some sample is one
  double value = 0.0;            // mean of the samples (NaN when none)
  double ci_low = 0.0, ci_high = 0.0;  // 95% interval of the mean; NaN for fewer than 2 finite samples
  std::string note;              // why, when not a plain PASS/FAIL
  std::string plot;              // plot id (reports/plots.hpp) that shows the quantity
  bool applies = true;           // false: NOT-RUN because the band is for other presets
  bool across_seeds = false;     // measured on every seed at once (samples then empty)
  // INCONCLUSIVE on an interval: seeds a side that would decide it at the observed spread;
  // 0 when not estimated, -1 when no number would (the value lies on the edge, or over 200).
  int seeds_to_decide = 0;

  bool control() const { return arm != SpaMode::spa; }
};

// The pure decision on already measured samples (what the tests exercise); lower_bounds,
// when not empty, says per sample whether it is only a lower bound.
Verdict judge(const Band& band, int m, const std::vector<double>& samples, const std::vector<bool>& lower_bounds = {});

// Every band at every m, measured on the study and judged; then the same for each control
// arm the study asked for or holds runs of (m > 1 only), with `arm` set.
std::vector<Verdict> evaluate(const std::vector<Band>& bands, const analysis::Study& study);

// "m = 3", "naive m = 3".
std::string arm_label(const Verdict& v);


// Outputs: the machine-readable list, a JUnit file (one test case per band and m;
// what fails → <failure>, the rest of NOT-RUN and INCONCLUSIVE → <skipped>; every control
// verdict → <skipped> with its status, as it tests the harness, not the code), the table
// (SPA's rows, then each control row with its sensitivity).
std::string verdicts_json(const std::vector<Verdict>& verdicts, const analysis::Study& study, bool strict);
std::string junit_xml(const std::vector<Verdict>& verdicts, const std::string& suite_name, bool strict);
std::string verdict_table(const std::vector<Verdict>& verdicts);
std::string format_value(double v, const std::string& units);  // "0.0123", "+inf", "n/a"
std::string value_text(const Verdict& v);  // its value with units, "> 0.37" for a lower bound
// FAIL, or INCONCLUSIVE when strict; never a control's verdict.
bool fails(const Verdict& v, bool strict);

// A verdict as verdicts.json recorded it (what `history` reads back): value NaN when not
// measured; low, high ±inf for an open band.
struct RecordedVerdict {
  std::string band, arm, status, units, band_text;
  int m = 1;
  double value = 0.0, low = 0.0, high = 0.0;
  bool lower_bound = false;
};
// Throws ParameterError naming the file when it cannot be read.
std::vector<RecordedVerdict> read_verdicts_json(const std::string& path);
int exit_status(const std::vector<Verdict>& verdicts, bool strict);

}  // namespace spa::reports
