#pragma once
// The results folder as files: the one module that writes and reads them, so the runner
// (studies/runner.cpp), `spa-validate all` and the analysis of a finished study
// (analysis/study.hpp) cannot disagree on a name or a field.
//
//   DIR/study.json                       what the matrix was asked to do (StudyRecord)
//   DIR/<scenario>/spa_m<m>_seed<s>/     one run (naive_m<m>_seed<s>/ for the naive mode):
//     meta.json                          every input, input hash, revision, host, times (RunMeta)
//     timeseries.csv                     t (s), u0 (m/s), dP (Pa), H_L (m), bed_height (m)
//     voidage_NNNN.vtk, particles_NNNN.vtk  snapshots (analysis/vtk.hpp, vtk_particles.hpp)

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace spa::analysis {

// One row of timeseries.csv (also the runner's checkpointed rows: keep it plain data).
struct TimeseriesRow {
  double t, u0, dP, H_L, bed_height;  // s, m/s, Pa, m, m
};
std::string timeseries_csv(const std::vector<TimeseriesRow>& rows);
// Throws ParameterError naming the file for a missing column or no data rows.
std::vector<TimeseriesRow> read_timeseries(const std::string& path);

struct RunMeta {
  std::string scenario, spa, input_hash, inputs, revision, host, started, finished;
  std::uint64_t seed = 1;
  int threads = 0;
  bool resumed = false;
  double wall_s = 0.0;
  std::int64_t dem_steps = 0;
  long particles = 0;
};
std::string meta_json(const RunMeta& meta);
// Absent fields read as their defaults ("unknown" for revision and host). Throws
// ParameterError when the file cannot be read.
RunMeta read_meta(const std::string& path);
// Whether the meta.json at `path` exists and records this input hash (the run is complete).
bool meta_has_input_hash(const std::string& path, const std::string& input_hash);

struct StudyRecord {
  std::string preset, drag, cohesion, host, revision, started, finished;
  std::vector<std::string> sets;
  int jobs = 0, seeds = 0, threads = 0;
};
std::string study_json(const StudyRecord& study);
std::optional<StudyRecord> read_study_record(const std::string& dir);  // nullopt: no DIR/study.json

// "spa_m3_seed1", "naive_m6_seed2".
std::string run_folder_name(bool naive, int m, std::uint64_t seed);
// m and seed of an SPA run folder's name; nullopt for any other name.
struct RunFolderName {
  int m = 1, seed = 1;
};
std::optional<RunFolderName> parse_spa_run_folder(const std::string& name);

// "voidage_0003.vtk"; the files PREFIX_NNNN.vtk of a folder, in index order.
std::string snapshot_file_name(const std::string& prefix, std::int64_t index);
std::vector<std::string> snapshot_files(const std::string& dir, const std::string& prefix);

// The stamps of meta.json, study.json and the report: UTC now as 2026-12-12T13:26:18Z, and
// this machine's name.
std::string now_iso();
std::string host_name();

}  // namespace spa::analysis
