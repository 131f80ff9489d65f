#pragma once
// The nightly report: a results folder analysed (study.hpp), every band judged
// (verdicts.hpp), the plots drawn (plots.hpp), and one HTML page that opens offline (the
// PNGs are embedded, the SVGs linked), whose first screen is a grid of every verdict (a
// row per band, a column per arm and m). Written into DIR/report/: index.html,
// verdicts.json, plots/. `compare` puts two result sets side by side the same way.

#include <string>
#include <vector>

#include "change.hpp"
#include "plots.hpp"
#include "analysis/study.hpp"
#include "verdicts.hpp"

namespace spa::reports {

struct ReportRequest {
  std::string results_dir;
  std::string preset;      // used only when the folder has no study.json
  std::string bands_file;  // "" = reference/bands.ini
  std::string junit_file;  // "" = none
  bool strict = false;     // INCONCLUSIVE fails (also when the study was run with --strict)
  std::string mesh_dir;    // "" = none; else a mesh study of these runs (reports/mesh_effect.hpp)
};

struct ReportResult {
  std::string html, verdicts_json;  // paths written
  std::vector<Verdict> verdicts;
  bool strict = false;              // as judged: the request's or the study's
  int exit_status = 0;              // exit_status(verdicts, strict)
  std::string mixed_builds;         // mixed_builds_warning of the study, "" for one build
};

ReportResult build_report(const ReportRequest& request);

struct CompareRequest {
  std::string dir_a, dir_b, out_dir;  // out_dir "" = compare_<name of A>_<name of B> beside DIR_A
  std::string preset;                 // for folders without study.json
  std::string bands_file;
};

struct CompareResult {
  std::string html;
  std::vector<Verdict> a, b;  // aligned: a[k] and b[k] are one band, scenario and arm
  std::vector<analysis::MetricRow> metrics_a, metrics_b;
  int differ = 0;  // pairs that verdicts_differ
  std::vector<BandChange> bands;         // per aligned pair (pointing into a and b)
  std::vector<QuantityChange> metrics;   // per scenario, m and metric, over the seeds
  int exit_status = 0;                   // compare_exit_status(bands)
};

// A verdict differs when its status or its measured value (as printed) does: a new model
// that moves a value inside the same band is a difference a user wants to see.
bool verdicts_differ(const Verdict& a, const Verdict& b);

CompareResult build_comparison(const CompareRequest& request);

// `history DIR…`: the trend page of several result sets (reports/history.hpp) in
// out_dir/index.html, with a plot per band in out_dir/plots/.
struct HistoryResult {
  std::string html;
  std::size_t sets = 0, series = 0;
};
HistoryResult build_history(const std::vector<std::string>& dirs, const std::string& out_dir);

// "" when every run of the study was made by one build; otherwise a warning naming the
// builds, which the page and `report` put first: such verdicts compare different code.
std::string mixed_builds_warning(const analysis::Study& study);

// The page, from its parts (what build_report writes; tests call it on constructed data).
// Parts of the page that build_report computes from more than the study: how far the
// matrix is (matrix_status_html) and the mesh effect (mesh_effect_html; "" without --mesh).
struct PageSections {
  std::string status, mesh;
  std::string banner;  // the preset's [study] banner, said first
};
std::string report_html(const analysis::Study& study, const std::vector<Verdict>& verdicts, const std::vector<Plot>& plots,
                        const std::vector<analysis::MetricRow>& metrics, const std::string& plot_dir,
                        const PageSections& sections = {});

// The matrix of the study as `status` sees it (studies/plan.hpp): every run complete, or
// the ones that are not with their state.
std::string matrix_status_html(const analysis::Study& study);

}  // namespace spa::reports
