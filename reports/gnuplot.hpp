#pragma once
// Runs gnuplot on a script file. The report's plots are gnuplot scripts next to their data
// so that a person can rerun or restyle one plot by hand; this is the one place that starts
// gnuplot for them.

#include <string>

namespace spa::reports {

// Runs `gnuplot script_path` as a child process (posix_spawnp with an argv array, so no
// shell ever parses the path), with its stdout and stderr in script_path + ".log", and
// waits for it. Throws std::runtime_error when gnuplot is not installed, or when it fails,
// naming the script and quoting the last lines of the log.
void run_gnuplot(const std::string& script_path);

}  // namespace spa::reports
