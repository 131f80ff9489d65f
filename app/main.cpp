// spa-validate: the command line. Its main job is `all`: the study matrix, its analysis,
// the verdicts against the paper's bands and the report; `run` is one run of it, `report`
// and `compare` work on finished results, the analysis commands on any solver's files.
// main parses the command name, dispatches through the table and maps errors to exit
// status 2; each command lives in one of the command_*.cpp files.

#include <Eigen/Core>
#include <boost/program_options.hpp>
#include <boost/version.hpp>
#include <opencv2/core/version.hpp>
#include <algorithm>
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
  std::string_view example;      // one command line, printed under its --help
  std::string_view exit_status;  // what each exit status means, printed under its --help
};

constexpr Command kCommands[] = {
    {"demo", "pour and settle a DEM bed and report height, packing fraction,\n"
             "coordination number and bottom-wall force against weight",
     &spa::app::run_demo, "spa-validate demo --n 2000 --width 0.1 --height 0.2", "0 the bed settled, 2 bad input"},
    {"list", "the shipped scenarios, presets, drag and cohesion models", &spa::app::run_list, "spa-validate list",
     "0, 2 a --scenarios folder that does not exist"},
    {"run", "one scenario at one magnification and seed: pour, fluidize, write outputs", &spa::app::run_run,
     "spa-validate run group_d_dry --preset nightly --m 3 --seed 2 --out results",
     "0 complete (or already complete with these inputs), 2 bad input, a failed run (its failed.json) or a folder "
     "another run holds, 130 interrupted (checkpoint written: the same command resumes)"},
    {"all", "the matrix: every scenario x m = 1, 3, 6 x seeds, then the report (--preset, below)", &spa::app::run_all,
     "spa-validate all --preset nightly --jobs 2 --junit results/junit.xml",
     "0 no FAIL, 1 any FAIL (or, with --strict, any INCONCLUSIVE), 2 error, 130 interrupted (rerun to resume)"},
    {"plan", "the runs `all` would start, their cost and how far each is in --out (nothing runs)", &spa::app::run_plan,
     "spa-validate plan --preset nightly --seeds 3 --out results", "0, 2 bad input"},
    {"submit", "the matrix as Slurm job arrays and a report job after them (--engine slurm)", &spa::app::run_submit,
     "spa-validate submit --engine slurm --preset nightly --out /scratch/nightly --dry-run",
     "0 submitted (or nothing left to submit), 2 bad input or sbatch refused"},
    {"status", "how far every run of a results folder's matrix is; exit 0 when all are finished", &spa::app::run_status,
     "spa-validate status results",
     "0 every run finished (complete, or a control arm that failed: that is its result), 1 otherwise, 2 error"},
    {"report", "rebuild the report (verdicts, plots, HTML) of a results folder", &spa::app::run_report,
     "spa-validate report results --junit results/junit.xml",
     "0 no FAIL, 1 any FAIL (or, with --strict, any INCONCLUSIVE), 2 error"},
    {"compare", "two results folders side by side: what changed, with the seeds' intervals", &spa::app::run_compare,
     "spa-validate compare nightly_ergun nightly_di_felice --out ergun_against_di_felice",
     "0 written and no band lost its PASS, 1 a band that PASSed in A FAILs in B, 2 error"},
    {"history", "the verdicts of several nightly result folders over time: a trend page and plots",
     &spa::app::run_history, "spa-validate history nightlies --out trend", "0 written, 2 error"},
    {"findings", "the u_mf table of results folders: SPA error with 95% intervals, packing, W/d', mesh",
     &spa::app::run_findings, "spa-validate findings results", "0, 2 error"},
    {"umf", "minimum fluidization velocity from a u0, dP defluidization record (CSV)", &spa::app::run_umf,
     "spa-validate umf results/group_d_dry/spa_m1_seed1/timeseries.csv",
     "0 a u_mf, 2 no fit (it says why) or bad input"},
    {"bubbles", "bubble sizes and rise velocities from voidage snapshots (VTK)", &spa::app::run_bubbles,
     "spa-validate bubbles results/group_d_dry/spa_m1_seed1/voidage_*.vtk", "0, 2 a file it cannot read or bad input"},
    {"mixing", "mixing breakthrough and fully mixed times from an H_L(t) record (CSV)", &spa::app::run_mixing,
     "spa-validate mixing results/group_a_bubbling/spa_m1_seed1/timeseries.csv", "0, 2 error"},
    {"metrics", "distances of a result from its reference (bubble tables or H_L records)", &spa::app::run_metrics,
     "spa-validate metrics results/group_d_dry/spa_m3_seed1/bubbles.csv results/group_d_dry/spa_m1_seed1/bubbles.csv",
     "0, 2 error"},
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
      if (c.name == name) {
        const int status = c.run(args);
        if (std::find(args.begin(), args.end(), "--help") != args.end() || std::find(args.begin(), args.end(), "-h") != args.end())
          std::cout << "example:\n  " << c.example << "\nexit status: " << c.exit_status << "\n";
        return status;
      }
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
