#pragma once
// The results folder as files: the one module that writes and reads them, so the runner
// (studies/runner.cpp), `spa-validate all` and the analysis of a finished study
// (analysis/study.hpp) cannot disagree on a name or a field.
//
//   DIR/study.json                       what the matrix was asked to do (StudyRecord)
//   DIR/<scenario>/<RunId folder>/       one run (spa_m<m>_seed<s>, naive_m<m>_seed<s>, ...):
//     meta.json                          every input, input hash, revision, host, times (RunMeta)
//     timeseries.csv                     t (s), u0 (m/s), dP (Pa), H_L (m), bed_height (m)
//     holds.csv                          a stepped defluidization's holds (analysis/holds.hpp), one row each
//     failed.json                        instead of meta.json: the solver could not go on (RunFailure)
//     voidage_NNNN.vtk, particles_NNNN.vtk  snapshots (analysis/vtk.hpp, vtk_particles.hpp)

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/holds.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::analysis {

// One row of timeseries.csv (also the runner's checkpointed rows: keep it plain data).
struct TimeseriesRow {
  double t, u0, dP, H_L, bed_height;  // s, m/s, Pa, m, m
};
std::string timeseries_csv(const std::vector<TimeseriesRow>& rows);
// Throws ParameterError naming the file for a missing column or no data rows.
std::vector<TimeseriesRow> read_timeseries(const std::string& path);

// holds.csv: u0, t_start, t_end, t_steady, n, dP, dP_rms, drift, steady (1 or 0), one row
// per hold in the order they ran. read_holds throws std::runtime_error naming the file for
// a missing column, ParameterError for no data rows.
std::string holds_csv(const std::vector<Hold>& holds);
std::vector<Hold> read_holds(const std::string& path);

// What makes a run distinct, and its folder: <scenario>/<mode>_m<m>[_rotation-representative]_seed<s>
// (spa_m3_seed1, naive_m6_seed1, spa_m3_rotation-representative_seed2). The runner, the
// study reader, `compare` and the tests name run folders only through this.
struct RunId {
  std::string scenario;
  int m = 1;
  SpaMode mode = SpaMode::spa;
  RotationFrom rotation = RotationFrom::original;
  std::uint64_t seed = 1;

  std::string folder_name() const;  // the last component
  std::string path() const;         // <scenario>/<folder_name>
  // The RunId of <scenario>/<name>; nullopt for a name that is not a run folder's.
  static std::optional<RunId> parse(const std::string& scenario, const std::string& name);
  bool operator==(const RunId&) const = default;
};

// The settled bed a run started from (meta.json "packing"): the disc area fraction of its
// bulk (solver/bed.hpp's measure_bed), the voidage the coupling sees (pseudo-2D: 1 − 2/3 of
// the area fraction), contacts per particle, the surface height (m). Zeros: not recorded.
struct BedPacking {
  double area_fraction = 0.0, voidage = 0.0, coordination = 0.0, height = 0.0;
  double pour_time = 0.0;  // simulated time the pour took to rest, s (0: recorded before it was)
};

// meta.json: a finished run. `schema` is the record's version (kRunRecordSchema when
// written); a record of another version is not this code's and reads as not finished.
inline constexpr int kRunRecordSchema = 2;
struct RunMeta {
  int schema = kRunRecordSchema;
  RunId id;
  std::string spa;         // SpaScaling::describe(), for a person reading the file
  std::string build;       // the build identity that made the run (studies/runner.hpp)
  std::string input_hash;  // of the inputs and the build
  std::string inputs;      // every input as INI text
  std::string revision, host, started, finished;
  int threads = 0;
  bool resumed = false;
  double wall_s = 0.0;
  std::int64_t dem_steps = 0;
  long particles = 0;
  double dP_weight = 0.0;  // the bed's weight less buoyancy per area, Pa (0: not recorded)
  BedPacking packing;
};
std::string meta_json(const RunMeta& meta);
// Throws ParameterError naming the file when it cannot be read or is not a run record.
RunMeta read_meta(const std::string& path);
// Whether `path` holds a run record of this schema with this input hash (the run is
// complete and need not run again).
bool meta_has_input_hash(const std::string& path, const std::string& input_hash);

// failed.json: a run the solver could not integrate (a SimulationError: a blow-up, a
// particle escaping, a singular pressure system), with the diagnosis. It stays until the
// run is started again.
struct RunFailure {
  int schema = kRunRecordSchema;
  std::string build, input_hash, error, failed;  // failed: when (now_iso)
};
std::string failure_json(const RunFailure& failure);
// Throws ParameterError naming the file when it is not a failure record of this schema.
RunFailure read_failure(const std::string& path);

struct StudyRecord {
  int schema = kRunRecordSchema;
  std::string preset, drag, cohesion, host, revision, build, started, finished;
  std::vector<std::string> sets;
  int jobs = 0;
  // The seeds of the SPA runs, and of the control arms (empty: the same); a record written
  // when seeds were a count N holds 1..N.
  std::vector<int> seeds, control_seeds;
  int threads = 0;
  bool strict = false;
  std::vector<SpaMode> controls;  // the control arms asked for (json: their mode names)
  // The matrix's scenarios and magnifications as `all` resolved them; empty in a record
  // written before they were (then: the preset's [study] lists).
  std::vector<std::string> scenarios;
  std::vector<int> magnifications;
};
std::string study_json(const StudyRecord& study);
// "1-3", "1, 4, 7", "-" for none: seeds as `--seeds` takes them.
std::string seeds_text(const std::vector<int>& seeds);
// nullopt: no DIR/study.json. Throws ParameterError for one that cannot be read.
std::optional<StudyRecord> read_study_record(const std::string& dir);

// "voidage_0003.vtk"; the files PREFIX_NNNN.vtk of a folder, in index order.
std::string snapshot_file_name(const std::string& prefix, std::int64_t index);
std::vector<std::string> snapshot_files(const std::string& dir, const std::string& prefix);

// The stamps of meta.json, study.json and the report: UTC now as 2026-12-12T13:26:18Z, and
// this machine's name.
std::string now_iso();
std::string host_name();

}  // namespace spa::analysis
