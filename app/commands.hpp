#pragma once
// The commands of spa-validate, one function each: it parses its own arguments, prints its
// --help, and returns the process exit status; bad input throws spa::ParameterError or
// std::runtime_error, which main maps to status 2. main.cpp's table lists them.

#include <string>
#include <vector>

namespace spa::app {

using Args = std::vector<std::string>;

// command_study.cpp: the solver and the study runner
int run_demo(const Args& args);
int run_list(const Args& args);
int run_run(const Args& args);
int run_all(const Args& args);

// command_analysis.cpp: the analysis library on any solver's files
int run_umf(const Args& args);
int run_bubbles(const Args& args);
int run_mixing(const Args& args);
int run_metrics(const Args& args);

// command_report.cpp: verdicts, plots and pages of finished results
int run_report(const Args& args);
int run_compare(const Args& args);
int run_findings(const Args& args);

// The report step of `all` and `report`: analyses the results folder, judges the bands,
// draws the plots, writes the report; prints the verdict table, the report's path and the
// summary. Returns the exit status (0 no FAIL, 1 any FAIL).
int report_and_summarize(const std::string& results_dir, const std::string& preset, const std::string& junit_file,
                         bool strict, const std::string& bands_file = "");

}  // namespace spa::app
