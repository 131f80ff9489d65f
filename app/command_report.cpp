#include "app/commands.hpp"

#include <boost/program_options.hpp>
#include <algorithm>
#include <cstdio>
#include <map>

#include "app/cli.hpp"
#include "reports/findings.hpp"
#include "reports/report.hpp"
#include "reports/sensitivity.hpp"
#include "solver/params.hpp"
#include "studies/settings.hpp"

namespace po = boost::program_options;

namespace spa::app {

namespace {

// --preset must name a preset that exists, even where DIR's study.json names the runs' own
// and the flag goes unused: a misspelt name must not pass silently.
void check_preset_option(const std::string& preset) {
  if (!preset.empty()) studies::preset_file(preset);
}

}  // namespace

int report_and_summarize(const reports::ReportRequest& request) {
  std::printf("analysing %s and drawing the plots...\n", request.results_dir.c_str());
  std::fflush(stdout);
  const reports::ReportResult r = reports::build_report(request);
  if (!r.mixed_builds.empty()) std::printf("%s\n", r.mixed_builds.c_str());
  std::printf("\n%s\n", reports::verdict_table(r.verdicts).c_str());
  std::map<reports::Status, int> n;
  std::map<reports::Sensitivity, int> controls;
  for (const reports::Verdict& v : r.verdicts)
    if (!v.control()) ++n[v.status];
  for (const reports::SensitivityRow& row : reports::sensitivity(r.verdicts)) ++controls[row.kind];
  std::printf("report: %s\nverdicts: %s%s%s\n", r.html.c_str(), r.verdicts_json.c_str(),
              request.junit_file.empty() ? "" : "\nJUnit: ", request.junit_file.c_str());
  std::printf("summary: %d PASS, %d FAIL, %d INCONCLUSIVE, %d NOT-RUN%s -> exit status %d\n", n[reports::Status::pass],
              n[reports::Status::fail], n[reports::Status::inconclusive], n[reports::Status::not_run],
              r.strict ? " (strict: INCONCLUSIVE fails)" : "", r.exit_status);
  if (!controls.empty())
    std::printf("negative control (not in the exit status): %d bands sensitive, %d INSENSITIVE, %d fail both, %d pass "
                "the control and fail SPA, %d undecided\n",
                controls[reports::Sensitivity::sensitive], controls[reports::Sensitivity::insensitive],
                controls[reports::Sensitivity::both_fail], controls[reports::Sensitivity::control_closer],
                controls[reports::Sensitivity::undecided]);
  return r.exit_status;
}

int run_report(const std::vector<std::string>& args) {
  reports::ReportRequest q;
  po::options_description opts(
      "spa-validate report DIR: rebuild the report of a results folder from its outputs (no run is started):\n"
      "analysis, verdicts against reference/bands.ini, plots, DIR/report/index.html and verdicts.json");
  opts.add_options()("help,h", "show this help")
      ("preset", po::value(&q.preset), "preset the runs used, when DIR has no study.json")
      ("junit", po::value(&q.junit_file), "also write the verdicts as a JUnit XML file")
      ("bands", po::value(&q.bands_file), "band file (default: reference/bands.ini)")
      ("strict", po::bool_switch(&q.strict), "INCONCLUSIVE fails too (the default when DIR was run with --strict)")
      ("mesh", po::value(&q.mesh_dir), kMeshHelp);
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "dir", 1, po::value(&q.results_dir))) return 0;
  if (q.results_dir.empty()) throw ParameterError("give the results folder (see --help)");
  check_preset_option(q.preset);
  check_mesh_option(q.mesh_dir);
  return report_and_summarize(q);
}

int run_history(const std::vector<std::string>& args) {
  std::vector<std::string> dirs;
  std::string out = "history";
  po::options_description opts(
      "spa-validate history DIR...: the verdicts of several result sets over time (each DIR a results folder\n"
      "with report/ and study.json, or a folder of them): OUT/index.html, a column per set oldest first and\n"
      "a row per band, arm and m, and a plot per band of its measured value with the band drawn in.\n"
      "Reads what each report judged (report/verdicts.json); judges nothing again");
  opts.add_options()("help,h", "show this help")("out", po::value(&out)->default_value(out), "output folder");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "dirs", -1, po::value(&dirs))) return 0;
  if (dirs.empty()) throw ParameterError("give one or more results folders (see --help)");
  const reports::HistoryResult r = reports::build_history(dirs, out);
  std::printf("history: %zu sets, %zu series -> %s\n", r.sets, r.series, r.html.c_str());
  return 0;
}

int run_compare(const std::vector<std::string>& args) {
  std::vector<std::string> dirs;
  reports::CompareRequest q;
  po::options_description opts(
      "spa-validate compare DIR_A DIR_B: two result sets side by side (say, the default drag and a new\n"
      "one): every verdict, every metric, the plots overlaid (A solid, B dashed), in OUT/index.html. Per band\n"
      "and metric, B - A over the seeds (seed by seed where both hold the same seeds, which pour the same beds)\n"
      "with its 95% interval: changed (the interval excludes 0), no change\n"
      "detected (with the smallest change these seeds would find), or cannot tell (fewer than 2 seeds a side).\n"
      "A band's value is SPA's accuracy; the metrics at m = 1 say whether the original bed changed.\n"
      "Exit status 1 when a band that PASSed in A FAILs in B");
  opts.add_options()("help,h", "show this help")
      ("out", po::value(&q.out_dir), "output folder (default: compare_<name of DIR_A>_<name of DIR_B> beside DIR_A)")
      ("preset", po::value(&q.preset), "preset of folders without study.json")
      ("bands", po::value(&q.bands_file), "band file (default: reference/bands.ini)");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "dirs", 2, po::value(&dirs))) return 0;
  if (dirs.size() != 2) throw ParameterError("give two results folders (see --help)");
  check_preset_option(q.preset);
  q.dir_a = dirs[0];
  q.dir_b = dirs[1];
  const reports::CompareResult r = reports::build_comparison(q);
  std::printf("%-42s %-9s %-12s %-14s %-12s %-14s %s\n", "band", "m", "A", "A value", "B", "B value", "B - A over the seeds");
  int lost = 0;
  for (const reports::BandChange& c : r.bands) {
    const reports::Verdict &a = *c.a, &b = *c.b;
    lost += c.lost_pass;
    std::printf("%-42s %-9s %-12s %-14s %-12s %-14s %s%s%s\n", a.band.id.c_str(), reports::arm_label(a).c_str(),
                reports::status_name(a.status), reports::value_text(a).c_str(), reports::status_name(b.status),
                reports::value_text(b).c_str(), c.lost_pass ? "LOST ITS PASS; " : "", reports::change_text(c.value).c_str(),
                reports::verdicts_differ(a, b) ? "  <- differs" : "");
  }
  std::printf("\n%-20s %2s  %-32s %s\n", "scenario", "m", "metric", "B - A over the seeds (m = 1: the original bed)");
  for (const reports::QuantityChange& c : r.metrics)
    std::printf("%-20s %2d  %-32s %s\n", c.scenario.c_str(), c.m, c.name.c_str(), reports::change_text(c).c_str());
  std::printf("%d of %zu verdicts differ in status or value; %d band(s) PASS in A and FAIL in B%s\n", r.differ,
              std::min(r.a.size(), r.b.size()), lost, lost ? " -> exit status 1" : "");
  std::printf("comparison: %s\n", r.html.c_str());
  return r.exit_status;
}

int run_findings(const std::vector<std::string>& args) {
  std::vector<std::string> dirs;
  std::string preset;
  po::options_description opts(
      "spa-validate findings DIR...: per results folder, a Markdown table of u_mf for each scenario with a\n"
      "defluidization branch and each m: both estimators (fitted plateau, weight line), SPA's error against the\n"
      "same seed's m = 1 as mean +- 95% interval over the seeds, the seeds' spread, the packing (eps_0 poured,\n"
      "eps_mf and eps at u_mf/2 from the bed height at the original's u_mf and half of it, eps_end of the defluidized\n"
      "bed's bulk and its hexagonal order: psi6, the share with six neighbours), for viscous (Group A) beds the\n"
      "static bed's line below u_mf / 2 (slope: permeability; intercept: gas a compacting bed pushes out),\n"
      "tau/t_g' (drag relaxation time over the representative's free-fall time), W/d', gas cells across and bandwidth.\n"
      "A stepped run's branch is its holds (holds.csv). Folders that differ in one confounder (mesh, bandwidth,\n"
      "width, spring, bridge gap, hold time) side by side show\n"
      "what it does (studies/findings.md)");
  bool collapse = false;
  opts.add_options()("help,h", "show this help")("preset", po::value(&preset), "preset of folders without study.json")(
      "collapse", po::bool_switch(&collapse),
      "also the bulk voidage, the contacts per particle Z and the particles' velocity fluctuation, over d' "
      "(v'/d', own diameters per second) and about the local mean (v', mm/s, cells 12 d wide at every m), in "
      "eps_0's window at every particle snapshot from the end of the hold on (stepped runs: at each hold's last "
      "snapshot, one row per u0 step), "
      "per m: when on the way down the packings part, when a bed's contact network forms, how long its particles "
      "still rearrange, and whether a bed still settles at u0 = 0");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "dirs", -1, po::value(&dirs))) return 0;
  if (dirs.empty()) throw ParameterError("give one or more results folders (see --help)");
  check_preset_option(preset);
  for (const std::string& dir : dirs) {
    const analysis::Study st = analysis::analyse_study(dir, preset);
    std::printf("%s\n", reports::umf_findings_markdown(st, reports::umf_findings(st)).c_str());
    if (collapse) std::printf("%s\n", reports::collapse_markdown(st, reports::collapse_findings(st)).c_str());
  }
  return 0;
}

}  // namespace spa::app
