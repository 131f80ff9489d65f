#pragma once
// What changed between two result sets (`compare A B`), with the seeds' evidence: the
// question "did my new drag or cohesion model keep SPA accuracy?" answered per quantity.
//
// Per metric of study_metrics (scenario, m, name; the original bed at m = 1 and each SPA bed),
// and per band (its value: SPA's error, or a distance to the original), the difference
// B − A of the seeds' means, with its 95% interval. Where both sides hold the same seeds
// (the nightly's seeds 1-3 with one model and with another), seed s pours the same bed in A
// and B, so B − A is taken seed by seed (Student's t over the pairs): the packing's scatter
// drops out, as it must when only a model changed; otherwise Welch's, unpaired. Then:
//   changed       the interval excludes 0
//   no change detected
//                 it does not; `detectable` is the smallest |B − A| these seeds would find
//                 4 times in 5 (80% power): (t_{0.975, dof} + z_{0.8}) · se, z_{0.8} = 0.84
//   cannot tell   fewer than 2 seeds with a value on a side (no spread to judge by), or a
//                 band whose value has no interval (a p-value): then only the verdicts speak
// A band's difference is Welch's on its per-seed samples; for a value measured on every seed
// at once (pooled bubbles, u_mf's unpaired error) it is read from the two 95% intervals as
// independent normal estimates, half-width √(h_A² + h_B²). A new drag law is expected to
// move the original bed (its u_mf at m = 1); the band rows say whether SPA still follows it.
//
// compare's exit status is 1 when a band that PASSed in A FAILs in B (SPA's arm): a model
// branch can gate on it.

#include <string>
#include <vector>

#include "analysis/study.hpp"
#include "verdicts.hpp"

namespace spa::reports {

enum class Change { changed, not_detected, cannot_tell };
const char* change_name(Change c);  // "changed", "no change detected", "cannot tell"

struct QuantityChange {
  std::string scenario, name, units;
  int m = 1;
  int seeds_a = 0, seeds_b = 0;  // seeds with a finite value
  double a = 0.0, b = 0.0;       // the seeds' means (NaN without one)
  double diff = 0.0, low = 0.0, high = 0.0, detectable = 0.0;  // NaN when cannot tell
  Change change = Change::cannot_tell;
  bool paired = false;  // both sides hold the same seeds: B − A seed by seed
  std::string why;  // cannot tell: why
};

// Every metric either set has, in A's order then B's new ones.
std::vector<QuantityChange> metric_changes(const std::vector<analysis::MetricRow>& a,
                                           const std::vector<analysis::MetricRow>& b);

struct BandChange {
  const Verdict* a = nullptr;
  const Verdict* b = nullptr;
  QuantityChange value;      // the band's value (its name: the band's id), B − A
  bool lost_pass = false;    // SPA's arm: PASS in A, FAIL in B
};
// a[k] and b[k] are one band, scenario and arm (as build_comparison aligns them).
std::vector<BandChange> band_changes(const std::vector<Verdict>& a, const std::vector<Verdict>& b);

// "+0.0123 [−0.004, +0.029] m/s: no change detected (these seeds detect ±0.031)".
std::string change_text(const QuantityChange& c);

// 1 when any band lost its PASS, else 0.
int compare_exit_status(const std::vector<BandChange>& changes);

}  // namespace spa::reports
