// spa-validate: the command line. Its main job is `all`: the study matrix, its analysis,
// the verdicts against the paper's bands and the report; `run` is one run of it, `report`
// and `compare` work on finished results, the analysis commands on any solver's files.
// main parses the command name, dispatches through the table and maps errors to exit
// status 2; each command lives in one of the command_*.cpp files.

#include <Eigen/Core>
#include <boost/program_options.hpp>
#include <boost/version.hpp>
#include <opencv2/core/version.hpp>
#include <cstdio>
#include <csignal>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "app/commands.hpp"
#include "solver/params.hpp"
#include "studies/runner.hpp"

namespace {

struct Command {
  std::string_view name;
  std::string_view summary;  // the usage text, continuation lines indented
  int (*run)(const spa::app::Args&);
};

constexpr Command kCommands[] = {
    {"demo", "pour and settle a DEM bed and report height, packing fraction,\n"
             "coordination number and bottom-wall force against weight",
     &spa::app::run_demo},
    {"list", "the shipped scenarios, presets, drag and cohesion models", &spa::app::run_list},
    {"run", "one scenario at one magnification and seed: pour, fluidize, write outputs", &spa::app::run_run},
    {"all", "the matrix: every scenario x m = 1, 3, 6 x seeds, then the report (--preset, below)",
     &spa::app::run_all},
    {"plan", "the runs `all` would start, their cost and how far each is in --out (nothing runs)", &spa::app::run_plan},
    {"submit", "the matrix as Slurm job arrays and a report job after them (--engine slurm)", &spa::app::run_submit},
    {"status", "how far every run of a results folder's matrix is; exit 0 when all are finished", &spa::app::run_status},
    {"report", "rebuild the report (verdicts, plots, HTML) of a results folder", &spa::app::run_report},
    {"compare", "two results folders side by side (verdicts, metrics, plots overlaid)", &spa::app::run_compare},
    {"history", "the verdicts of several nightly result folders over time: a trend page and plots",
     &spa::app::run_history},
    {"findings", "the u_mf table of results folders: SPA error with 95% intervals, packing, W/d', mesh",
     &spa::app::run_findings},
    {"umf", "minimum fluidization velocity from a u0, dP defluidization record (CSV)", &spa::app::run_umf},
    {"bubbles", "bubble sizes and rise velocities from voidage snapshots (VTK)", &spa::app::run_bubbles},
    {"mixing", "mixing breakthrough and fully mixed times from an H_L(t) record (CSV)", &spa::app::run_mixing},
    {"metrics", "distances of a result from its reference (bubble tables or H_L records)", &spa::app::run_metrics},
};

std::string usage() {
  std::string u = "usage: spa-validate <command> [options]\n\ncommands:\n";
  for (const Command& c : kCommands) {
    std::string name(c.name);
    name.resize(9, ' ');
    u += "  " + name;
    for (const char ch : c.summary) u += ch == '\n' ? std::string("\n           ") : std::string(1, ch);
    u += '\n';
  }
  u += "\npresets (--preset of all, plan and submit; `spa-validate list` says what each is):\n ";
  for (const std::string& p : spa::studies::scenario_names(SPA_PRESET_DIR)) u += " " + p;
  return u + "\n\nrun 'spa-validate <command> --help' for the options of a command;\n"
             "'spa-validate --version' for the build and its libraries.\n";
}

// The build identity and what it was built with, for a bug report or a results folder.
std::string version() {
  char text[512];
  std::snprintf(text, sizeof text,
                "spa-validate %s\ncompiler GCC %s, OpenMP %d\nEigen %d.%d.%d, OpenCV %s, Boost %d.%d.%d\n",
                spa::studies::git_revision(), __VERSION__, _OPENMP, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                EIGEN_MINOR_VERSION, CV_VERSION, BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::cout << version();
    return 0;
  }
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << usage();
    return argc < 2 ? 2 : 0;
  }
  // Past a file-size limit (ulimit -f, a batch system's quota) a write then fails with an
  // error naming the file, as on a full disk, instead of the signal killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  const std::string name = argv[1];
  const spa::app::Args args(argv + 2, argv + argc);
  try {
    for (const Command& c : kCommands)
      if (c.name == name) return c.run(args);
    std::cerr << "spa-validate: unknown command '" << name << "'\n" << usage();
    return 2;
  } catch (const boost::program_options::error& e) {
    std::cerr << "spa-validate " << name << ": " << e.what() << '\n';
    return 2;
  } catch (const spa::ParameterError& e) {
    std::cerr << "spa-validate " << name << ": invalid input: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spa-validate " << name << ": " << e.what() << '\n';
    return 2;
  }
}
