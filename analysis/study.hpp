#pragma once
// A results folder (`spa-validate all --out DIR`) read back and analysed: every run's time
// series, its u_mf from the defluidization branch, H_L(t) and the mixing breakthrough, and
// the bubbles of its voidage snapshots at each eps_bcl. This is the one data model the
// verdicts, the plots and the report read; nothing here knows about bands.
//
// Layout read (analysis/run_record.hpp): DIR/study.json, and for each SPA run
// DIR/<scenario>/spa_m<m>_seed<s>/ with meta.json, timeseries.csv, voidage_NNNN.vtk and
// particles_NNNN.vtk. Runs without meta.json (unfinished) are listed in `unfinished` and
// otherwise ignored. Analysing writes each run's bubbles.csv and
// histogram.csv next to its snapshots (the same tables `spa-validate bubbles` writes).

#include <optional>
#include <string>
#include <vector>

#include "bubbles.hpp"
#include "mixing.hpp"
#include "run_record.hpp"
#include "umf.hpp"

namespace spa::analysis {

// Mixing is measured on H_L / H_bed (H_bed: the bed height at the same instant), which is
// ≈ 1/4 in the static bed and 1/2 when mixed, and which bed expansion alone leaves alone
// (H_L itself rises by several % as a Group A bed expands homogeneously, long before any
// lower-half particle breaks through). Breakthrough: the ratio departs from its static value
// by this much (8% of the way to mixed); fully mixed: it reaches 1/2.
constexpr double kBreakthroughMargin = 0.02;

// Histogram bins of D_b: the bed width / 50 (10 mm for the paper's Group D bed, as in its
// Fig 7; 1 mm for its Group A bed), up to the bed width.
constexpr double kBubbleBinsPerWidth = 50.0;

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
  std::optional<UmfFit> umf;
  std::string umf_error;     // why there is no fit, when there is a branch
  double umf_wen_yu = 0.0;   // Wen & Yu (1966) for the original particle (correlations.hpp), m/s
  MixingTimes mixing;     // of H_L / H_bed (see kBreakthroughMargin)
  std::vector<BubbleLevel> bubbles;  // one per eps_bcl of the run's inputs
  std::vector<Snapshot> voidage, particle_snapshots;

  // The bubbles at eps_bcl (to 1e-9), or nullptr when the run was not analysed at it.
  const BubbleLevel* level(double eps_bcl) const;
};

// D_b of every bubble of a level, m.
std::vector<double> diameters(const BubbleLevel& level);

struct Study {
  std::string dir;
  // What the matrix was asked to do (DIR/study.json); without one, only the preset given.
  // The revision and host fall back to the first run's.
  StudyRecord record;
  std::vector<RunAnalysis> runs;     // the SPA runs (original rotation), sorted by scenario, m, seed
  std::vector<RunAnalysis> other_runs;  // every other arm (naive, representative rotation), sorted by folder
  std::vector<std::string> unfinished;  // run folders without meta.json

  std::vector<std::string> scenarios() const;  // sorted, unique
  std::vector<std::string> builds() const;     // of every run, sorted, unique: more than one is a mixed set
  std::vector<int> seeds_of(const std::string& scenario, int m) const;
  const RunAnalysis* find(const std::string& scenario, int m, int seed) const;
};

// Every comparison metric of the study (SPEC §5), per scenario, m and seed; the SPA
// metrics are against the same seed's m = 1 run. Names: u_mf, u_mf/Wen-Yu, u_mf error vs
// m=1, t_breakthrough, t_mixed, H_L error vs m=1, and per eps_bcl: bubbles, bubble count
// ratio vs m=1, D_b W1 vs m=1, D_b KS vs m=1, mean u_b; wall time.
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
