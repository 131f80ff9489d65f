#pragma once
// The commands of spa-validate, one function each: it parses its own arguments, prints its
// --help, and returns the process exit status; bad input throws spa::ParameterError or
// std::runtime_error, which main maps to status 2. main.cpp's table lists them.

#include <string>
#include <vector>

#include "reports/report.hpp"

namespace spa::app {

using Args = std::vector<std::string>;

// command_study.cpp: the solver and the study runner
int run_demo(const Args& args);
int run_list(const Args& args);
int run_run(const Args& args);
int run_all(const Args& args);
int run_plan(const Args& args);
int run_status(const Args& args);
int run_submit(const Args& args);

// command_analysis.cpp: the analysis library on any solver's files
int run_umf(const Args& args);
int run_bubbles(const Args& args);
int run_mixing(const Args& args);
int run_metrics(const Args& args);

// command_report.cpp: verdicts, plots and pages of finished results
int run_report(const Args& args);
int run_compare(const Args& args);
int run_history(const Args& args);
int run_findings(const Args& args);

// The report step of `all` and `report`: analyses the results folder, judges the bands,
// draws the plots, writes the report; prints the verdict table, the report's path and the
// summary. Returns the exit status (0 no FAIL, 1 any FAIL).
int report_and_summarize(const reports::ReportRequest& request);

// --mesh of `all` and `report`.
inline constexpr const char* kMeshHelp =
    "a mesh study of these runs (preset mesh-fine: the same scenarios and seeds at m = 1 on finer gas cells): the\n"
    "report then shows the mesh effect at m = 1 beside SPA's error at m = 3 and 6 (reports/mesh_effect.hpp)";

}  // namespace spa::app
