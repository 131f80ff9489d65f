#pragma once
// A results folder (`spa-validate all --out DIR`) read back and analysed: every run's time
// series, its u_mf from the defluidization branch, H_L(t) and the mixing breakthrough, and
// the bubbles of its voidage snapshots at each eps_bcl. This is the one data model the
// verdicts, the plots and the report read; nothing here knows about bands.
//
// Layout read (analysis/run_record.hpp): DIR/study.json, and for each run
// DIR/<scenario>/<RunId folder>/ with meta.json, timeseries.csv, voidage_NNNN.vtk and
// particles_NNNN.vtk. Runs with failed.json are listed in `failed`; other runs without
// meta.json (unfinished) in `unfinished`; neither is otherwise analysed. Analysing writes
// each run's bubbles.csv and histogram.csv next to its snapshots (the same tables
// `spa-validate bubbles` writes).

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bubbles.hpp"
#include "mixing.hpp"
#include "run_record.hpp"
#include "umf.hpp"

namespace spa::analysis {

// Histogram bins of D_b: the bed width / 50 (10 mm for the paper's Group D bed, as in its
// Fig 7; 1 mm for its Group A bed), up to the bed width.
constexpr double kBubbleBinsPerWidth = 50.0;

// A bed that never fluidized: held at the largest u0 of its run, the gas carried less than
// this fraction of the bed's weight (less buoyancy) per area, on average over the hold.
// Its u_mf is then a bound, u_mf > max u0, not a fit (a fit would find a "plateau" in the
// fixed-bed branch). Measured on the nightly (a0a4d1f): held at 1.2 m/s the naive Group D
// beds carry 48% (m = 3) and 21% (m = 6) of their weight; every SPA bed 98-100% (the walls
// take the rest), the wet Group D plugs 104-132% (lifted against wall friction).
constexpr double kFluidizedWeightFraction = 0.8;

struct Snapshot {
  std::string file;  // path
  double t = 0.0;    // s
};

struct RunAnalysis {
  RunId id;  // scenario, m and seed below repeat it, as every consumer reads them
  std::string scenario, dir;
  int m = 1, seed = 1;
  std::string build;  // the build identity that made the run (meta.json)
  // From meta.json: the run's inputs (INI text, as `spa-validate run` resolved them),
  // revision, host, threads, wall time.
  std::string inputs, revision, host;
  int threads = 0;
  double wall_s = 0.0;
  long particles = 0;
  // Inputs the analysis needs (from `inputs`): original d (m), densities, gas viscosity.
  double d = 0.0, rho_p = 0.0, rho_f = 0.0, mu_f = 0.0, bed_width = 0.0;
  // timeseries.csv
  std::vector<double> t, u0, dP, H_L, bed_height;  // s, m/s, Pa, m, m
  // u_mf: when the run has a defluidization branch (u0 decreases after its maximum).
  std::vector<UmfSample> defluidization;  // the branch, binned as the fit saw it
  std::vector<Hold> holds;  // a stepped defluidization's (holds.csv); its branch is one point per hold
  std::optional<UmfFit> umf;
  std::string umf_error;     // why there is no fit, when there is a branch
  // The weight-line estimator (umf.hpp) on the same branch, when the run recorded its
  // weight; beside the fit in the metrics and the plot, not (yet) in the verdicts.
  std::optional<UmfFit> umf_weight_line;
  std::string umf_weight_line_error;  // why not, when the run recorded its weight
  // The bed's weight less buoyancy per area, (rho_p - rho_f) g V_s / (W depth), Pa: the
  // plateau a fluidized bed reads. dP_hold: the mean dP over the samples at the run's
  // largest u0 (the hold). never_fluidized: dP_hold < kFluidizedWeightFraction dP_weight;
  // then there is no fit and u_mf > u0_max.
  double dP_weight = 0.0, dP_hold = 0.0, u0_max = 0.0;
  bool never_fluidized = false;
  // The fit's fixed-bed slope at u_mf (a + 2 b u_mf) over the slope the run's own drag law
  // gives its poured bed at rest (voidage and height from `packing`) at the same u0
  // (umf.hpp, kMaxFixedBedSlopeOverLaw); NaN without a fit or a recorded packing.
  double fixed_bed_over_law = std::numeric_limits<double>::quiet_NaN();
  // The settled bed it started from (meta.json), and its voidage on the way down at one u0
  // for every m of the scenario, u0_ref: the original's u_mf (the fit's mean over the study's
  // m = 1 seeds). The same solids over the bed height then: eps_mf = 1 − (1 − eps_0) H_0 / H,
  // with H the run's bed_height when u0 first falls to u0_ref after its maximum, and eps_half
  // the same at u0_ref / 2, in the fixed bed. Read at a run's own u_mf instead, a run with a
  // higher u_mf would be read earlier, in a more expanded bed. NaN without a recorded
  // packing, or when the study has no m = 1 u_mf for the scenario.
  BedPacking packing;
  double eps_mf = std::numeric_limits<double>::quiet_NaN();
  double eps_half = std::numeric_limits<double>::quiet_NaN();
  double u0_ref = std::numeric_limits<double>::quiet_NaN();  // m/s
  // The defluidized bed's bulk voidage, measured on the last particle snapshot as the pour's
  // bed was (solver/bed.hpp: the window in metres, the same for every m), when that snapshot
  // comes after u0 fell below u0_ref. Beside eps_mf it tells a looser bulk from a rougher or bulging
  // surface, which the height reading cannot (NaN: no u0_ref, or no snapshot after it).
  double eps_end = std::numeric_limits<double>::quiet_NaN();
  // The same bulk's hexagonal order (vtk_particles.hpp's Bulk::psi6, six_share): what a
  // defluidized bed's packing collapsed into (NaN where eps_end is).
  double psi6_end = std::numeric_limits<double>::quiet_NaN();
  double six_end = std::numeric_limits<double>::quiet_NaN();
  double umf_wen_yu = 0.0;   // Wen & Yu (1966) for the original particle (correlations.hpp), m/s
  MixingTimes mixing;     // of H_L / H_bed (mixing.hpp, bed_mixing_times)
  std::vector<BubbleLevel> bubbles;  // one per eps_bcl of the run's inputs
  std::vector<Snapshot> voidage, particle_snapshots;

  // The bubbles at eps_bcl (to 1e-9), or nullptr when the run was not analysed at it.
  const BubbleLevel* level(double eps_bcl) const;
};

// D_b of every bubble of a level, m.
std::vector<double> diameters(const BubbleLevel& level);

// A run that the solver could not integrate (failed.json).
struct FailedRun {
  RunId id;
  std::string dir, error, build;
};

struct Study {
  std::string dir;
  // What the matrix was asked to do (DIR/study.json); without one, only the preset given.
  // The revision and host fall back to the first run's.
  StudyRecord record;
  std::vector<RunAnalysis> runs;     // the SPA runs (original rotation), sorted by scenario, m, seed
  std::vector<RunAnalysis> other_runs;  // every other arm (naive, representative rotation), sorted by folder
  std::vector<FailedRun> failed;        // runs with failed.json, sorted by folder
  std::vector<std::string> unfinished;  // run folders without meta.json or failed.json
  // The arm `runs` holds: spa for an analysed folder; a control's mode in control_arm's view.
  SpaMode arm = SpaMode::spa;

  std::vector<std::string> scenarios() const;  // sorted, unique
  std::vector<std::string> builds() const;     // of every run, sorted, unique: more than one is a mixed set
  std::vector<int> seeds_of(const std::string& scenario, int m) const;  // of this arm's runs, failed ones too
  const RunAnalysis* find(const std::string& scenario, int m, int seed) const;
  // The failed run of this arm at (scenario, m, seed), or nullptr.
  const FailedRun* failure(const std::string& scenario, int m, int seed) const;
};

// The study as the control arm `mode` sees it: `runs` holds the original beds (m = 1, which
// a control shares with SPA) and the control's runs at every m > 1, `arm` is `mode`; so
// every quantity measures the control against the same m = 1 as SPA. The seeds of m > 1
// are the control's.
Study control_arm(const Study& study, SpaMode mode);

// Every comparison metric of the study (SPEC §5), per scenario, m and seed; the SPA
// metrics are against the same seed's m = 1 run. Names: u_mf, u_mf (weight line), eps_mf, eps at u_mf/2, eps_end, u_mf/Wen-Yu,
// u_mf error vs m=1, t_breakthrough, t_mixed, H_L error vs m=1, and per eps_bcl: bubbles, bubble count
// ratio vs m=1, D_b W1 vs m=1, D_b KS vs m=1, mean u_b; wall time.
// The densest packing of equal discs, the triangular lattice's area fraction π / (2√3).
inline constexpr double kHexagonalAreaFraction = 0.90689968211710892;

// Why a settled bed's area fraction (packing) above kHexagonalAreaFraction is not a packing:
// discs would have to overlap every neighbour by 1 − sqrt(0.9069 / φ) of d' to reach it,
// where SPA's overlap is the original's (a small share of d); what reaches it is the bulk
// window counting discs whole by their centres when it is a few d' tall (3 window
// diameters above the floor and below the surface, solver/bed.hpp). "" when φ is not above.
std::string packing_flag(const RunAnalysis& r);

struct MetricRow {
  std::string scenario;
  int m = 1, seed = 1;
  std::string name, units;
  double value = 0.0;  // NaN: not measurable (e.g. no branch), +inf: never reached
};
std::vector<MetricRow> study_metrics(const Study& study);

// Reads and analyses DIR. `preset` is used when DIR has no study.json (results written
// before it existed); otherwise study.json's wins. Throws ParameterError for a folder
// without runs or unreadable files (naming them).
Study analyse_study(const std::string& dir, const std::string& preset = "");

}  // namespace spa::analysis
