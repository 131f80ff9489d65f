#pragma once
// `spa-validate report` and `spa-validate compare`, and the report step of `all`.

#include <string>
#include <vector>

namespace spa::studies {

int run_report(const std::vector<std::string>& args);
int run_compare(const std::vector<std::string>& args);

// Analyses the results folder, judges the bands, draws the plots, writes the report;
// prints the verdict table, the report's path and the summary. Returns the exit status
// (0 no FAIL, 1 any FAIL).
int report_and_summarize(const std::string& results_dir, const std::string& preset, const std::string& junit_file,
                         const std::string& bands_file = "");

}  // namespace spa::studies
