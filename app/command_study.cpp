// `spa-validate demo`, `list`, `run` and `all`: the solver and the study runner from the
// command line. `all` ends in the report step of command_report.cpp.

#include <boost/program_options.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/run_record.hpp"
#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/slurm.hpp"
#include "app/threads.hpp"
#include "solver/bed.hpp"
#include "solver/cohesion/cohesion_model.hpp"
#include "solver/drag/drag_model.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/params.hpp"
#include "studies/plan.hpp"
#include "studies/progress.hpp"
#include "studies/runner.hpp"
#include "studies/scenario.hpp"
#include "studies/settings.hpp"

namespace po = boost::program_options;

namespace spa::app {

namespace {

void request_stop(int) { studies::g_stop_requested = true; }

// Progress lines redrawn in place on a terminal; plain periodic lines in a log or a pipe.
bool live_progress() { return studies::ProgressBoard::is_terminal(stdout); }
constexpr const char* kProgressHelp =
    "wall time between progress lines when the output is not a terminal, s (a terminal shows live lines)";

// OUT/study.json: what the matrix was asked to do, for `report` to read back.
void write_study_json(const studies::MatrixRequest& q, const std::string& preset, const std::string& started,
                      const std::string& finished) {
  const analysis::StudyRecord record{.preset = preset,
                                     .drag = q.drag,
                                     .cohesion = q.cohesion,
                                     .host = analysis::host_name(),
                                     .revision = studies::git_revision(),
                                     .build = studies::build_identity(),
                                     .started = started,
                                     .finished = finished,
                                     .sets = q.sets,
                                     .jobs = q.jobs,
                                     .seeds = q.seeds,
                                     .control_seeds = q.control_seeds,
                                     .threads = q.threads_per_run > 0 ? q.threads_per_run * q.jobs : omp_get_max_threads(),
                                     .strict = q.strict,
                                     .controls = q.controls,
                                     .scenarios = q.scenarios.empty() ? studies::scenario_names(q.scenario_dir) : q.scenarios,
                                     .magnifications = q.magnifications};
  std::filesystem::create_directories(q.out_dir);
  io::write_file_atomically((std::filesystem::path(q.out_dir) / "study.json").string(), analysis::study_json(record));
}

}  // namespace

int run_demo(const std::vector<std::string>& args) {
  DemConfig cfg;
  BedSpec bed{.n = 30000, .d = 3e-3, .rho_p = 2650.0};
  double dt_over_tc = 0.05;
  int threads = 0;
  std::string save;
  po::options_description opts("spa-validate demo: pour and settle a bed of equal spheres (SI units)");
  opts.add_options()
      ("help,h", "show this help")
      ("n", with_default(&bed.n), "number of particles")
      ("d", with_default(&bed.d), "particle diameter, m")
      ("rho-p", with_default(&bed.rho_p), "particle density, kg/m^3")
      ("width", with_default(&cfg.width), "box width W, m")
      ("height", with_default(&cfg.height), "box height H, m")
      ("k", with_default(&cfg.material.k_n), "normal spring stiffness, N/m")
      ("e", with_default(&cfg.material.e), "restitution coefficient, (0, 1]")
      ("mu", with_default(&cfg.material.mu), "friction coefficient, >= 0")
      ("dt-over-tc", with_default(&dt_over_tc), "time step as a fraction of the contact time")
      ("seed", with_default(&bed.seed), "random seed of the initial placement")
      ("threads", po::value(&threads)->default_value(0), "OpenMP threads (0: OMP_NUM_THREADS, else the cores this process may use)")
      ("save", po::value(&save), "write the settled bed as a checkpoint to this file");
  po::variables_map vm;
  if (!parse_command(args, opts, vm)) return 0;
  require_in("threads", threads, "", non_negative());
  omp_set_num_threads(choose_threads(1, threads).per_run);

  // The step is a fraction of the contact time of the pair of bed particles.
  cfg.material.validate();
  bed.validate();
  const double m = sphere_mass(bed.rho_p, bed.d);
  cfg.dt = dt_over_tc * HookeContact(cfg.material).contact_time(0.5 * m);
  const TimestepReport ts = check_timestep(cfg, m);

  std::printf("demo: N = %d, d = %g m, rho_p = %g kg/m^3, box %g x %g m, k = %g N/m, e = %g, mu = %g, %d thread(s)\n",
              bed.n, bed.d, bed.rho_p, cfg.width, cfg.height, cfg.material.k_n, cfg.material.e, cfg.material.mu,
              omp_get_max_threads());
  std::printf("time step: dt = %g s; %s\n", cfg.dt, ts.text().c_str());
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  auto progress = [&](double t, double v_max) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::seconds(2)) return;
    last = now;
    const double wall = std::chrono::duration<double>(now - t0).count();
    std::printf("  settling: t = %.3f s simulated, largest speed %.3g m/s, %.3g particle-steps/s\n", t, v_max,
                bed.n * (t / cfg.dt) / wall);
    std::fflush(stdout);
  };
  DemSystem s = pour_bed(cfg, bed, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const BedStats st = measure_bed(s);

  std::printf("settled after %.3f s simulated (%lld steps) in %.1f s wall, %.3g particle-steps/s\n", s.time(),
              static_cast<long long>(s.steps()), wall, bed.n * static_cast<double>(s.steps()) / wall);
  std::printf("bed height               %.4f m\n", st.height);
  std::printf("packing fraction (2D)    %.4f\n", st.packing_fraction);
  std::printf("coordination number      %.3f\n", st.coordination);
  std::printf("bottom-wall force        %.5g N\n", st.bottom_force);
  std::printf("all walls, vertical      %.5g N\n", st.wall_vertical);
  std::printf("weight                   %.5g N\n", st.weight);
  std::printf("bottom force / weight    %.4f\n", st.bottom_force / st.weight);
  std::printf("side-wall friction       %.5g N (%.2f%% of the weight; Janssen effect)\n",
              st.wall_vertical - st.bottom_force, 100.0 * (st.wall_vertical - st.bottom_force) / st.weight);
  if (!save.empty()) {
    s.save_checkpoint(save);
    std::printf("checkpoint written to %s\n", save.c_str());
  }
  return 0;
}


int run_list(const std::vector<std::string>& args) {
  std::string dir = SPA_SCENARIO_DIR;
  po::options_description opts("spa-validate list: scenarios, presets, drag and cohesion models");
  opts.add_options()("help,h", "show this help")("scenarios", po::value(&dir)->default_value(dir), "scenario folder");
  po::variables_map vm;
  if (!parse_command(args, opts, vm)) return 0;
  if (!std::filesystem::is_directory(dir))
    throw ParameterError("--scenarios: folder '" + dir + "' does not exist (the shipped scenarios are in " +
                         SPA_SCENARIO_DIR + ")");

  std::cout << "scenarios (" << dir << "):\n";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".ini") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    studies::Settings s(studies::scenario_schema());
    s.load_file(f.string());
    std::printf("  %-22s %s\n", s.text("scenario.name").c_str(), s.text("scenario.description").c_str());
  }
  // A preset's description is its first line, "# <name>: <what it is>".
  std::cout << "presets (" << SPA_PRESET_DIR << ", --preset):\n";
  for (const std::string& name : studies::scenario_names(SPA_PRESET_DIR)) {
    std::ifstream in(std::string(SPA_PRESET_DIR) + "/" + name + ".ini");
    std::string first;
    std::getline(in, first);
    const auto colon = first.find(": ");
    std::printf("  %-22s %s\n", name.c_str(), colon == std::string::npos ? "" : first.substr(colon + 2).c_str());
  }
  std::cout << "drag models (coupling.drag):\n";
  for (const auto& m : drag::drag_models())
    std::printf("  %-22s %s [%s]\n", std::string(m.name).c_str(), std::string(m.description).c_str(),
                std::string(m.reference).c_str());
  std::cout << "cohesion models (cohesion.model):\n";
  for (const auto& m : cohesion::cohesion_models())
    std::printf("  %-22s %s [%s]\n", std::string(m.name).c_str(), std::string(m.description).c_str(),
                std::string(m.reference).c_str());
  return 0;
}

int run_run(const std::vector<std::string>& args) {
  std::string scenario, rotation = "original", out = "results";
  studies::RunRequest q;
  int m = 1, grid_m = 0, threads = 0;
  bool naive = false;
  double progress_every = 10.0;
  po::options_description opts(
      "spa-validate run SCENARIO: one scenario at one magnification and seed (outputs in\n"
      "OUT/SCENARIO/<mode>_m<M>_seed<S>/: timeseries.csv, meta.json; state.ckpt while running).\n"
      "SCENARIO is a name from `spa-validate list` or a path to an .ini file. Ctrl-C writes a\n"
      "checkpoint; the same command resumes; a finished run with the same inputs is skipped");
  opts.add_options()("help,h", "show this help")
      ("m", po::value(&m)->default_value(1), "SPA magnification (1: the original bed)")
      ("naive", po::bool_switch(&naive), "naive coarse graining (big particles, own physics) instead of SPA")
      ("rotation", po::value(&rotation)->default_value(rotation), "SPA rotation from the original or representative d")
      ("seed", po::value(&q.seed)->default_value(1), "random seed of the initial packing")
      ("preset", po::value(&q.preset_file), "preset name or .ini file (default: the paper's values)")
      ("out", po::value(&out)->default_value(out), "results folder")
      ("set", po::value(&q.sets)->composing(), "override a scenario key: --set section.key=value (repeatable)")
      ("threads", po::value(&threads)->default_value(0),
       "OpenMP threads (0: OMP_NUM_THREADS, else the cores this process may use; two runs side by side need 1 each)")
      ("output-interval", po::value(&q.output_interval)->default_value(q.output_interval, "0.01"),
       "simulated time between time-series rows, s")
      ("checkpoint-every", po::value(&q.checkpoint_wall)->default_value(q.checkpoint_wall, "60"),
       "wall time between checkpoints, s (0: after every gas step)")
      ("progress-every", po::value(&progress_every)->default_value(progress_every, "10"), kProgressHelp)
      ("grid-m", po::value(&grid_m),
       "the largest m that shares this run's grids (default: the top of the preset's [study] magnifications; "
       "`submit` passes the matrix's, as `all` has it)")
      ("kill-after-checkpoints", po::value(&q.kill_after_checkpoints),
       "for tests of the resume: after N checkpoints, die by SIGKILL halfway through writing the next");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "scenario", 1, po::value(&scenario))) return 0;
  if (scenario.empty()) throw ParameterError("give a scenario (spa-validate list shows them)");
  if (rotation != "original" && rotation != "representative")
    throw ParameterError("--rotation = '" + rotation + "'; allowed: original, representative");
  require_in("--output-interval", q.output_interval, "s", positive());
  require_in("--checkpoint-every", q.checkpoint_wall, "s", non_negative());
  require_in("--progress-every", progress_every, "s", non_negative());
  q.scenario_file = scenario.find(".ini") != std::string::npos ? scenario : std::string(SPA_SCENARIO_DIR) + "/" + scenario + ".ini";
  if (!std::filesystem::exists(q.scenario_file))
    throw ParameterError("no scenario '" + scenario + "' (" + q.scenario_file + " does not exist; spa-validate list shows them)");
  q.spa = {.m = m, .mode = naive ? SpaMode::naive : SpaMode::spa,
           .rotation = rotation == "original" ? RotationFrom::original : RotationFrom::representative};
  q.out_dir = out;
  q.preset_file = studies::preset_file(q.preset_file);
  const std::vector<int> ladder = studies::read_study_options(q.preset_file).magnifications;
  q.largest_m = *std::max_element(ladder.begin(), ladder.end());
  if (vm.count("grid-m")) {
    require_in("--grid-m", grid_m, "", Interval{1.0, 1000.0, true, true});
    q.largest_m = grid_m;
  }
  require_in("--threads", threads, "", non_negative());
  const ThreadChoice choice = choose_threads(1, threads);
  omp_set_num_threads(choice.per_run);
  std::printf("%s\n%s", threads_line(choice).c_str(), threads_warning(choice).c_str());
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  studies::RunReport r;
  {
    studies::ProgressBoard board(stdout, 1, live_progress(), progress_every);
    const std::string label = studies::run_label(q);
    r = studies::run_scenario(q, [&](const studies::RunState& st) { board.update(0, label, st); });
  }
  for (const std::string& n : r.notices) std::printf("%s\n", n.c_str());
  switch (r.status) {
    case studies::RunStatus::skipped:
      std::printf("%s: already complete with these inputs (skipped)\n", r.dir.c_str());
      return 0;
    case studies::RunStatus::locked:
      std::fprintf(stderr, "spa-validate run: %s is being run by %s (its run.lock); wait for it, or use another --out\n",
                   r.dir.c_str(), r.holder.empty() ? "another process" : r.holder.c_str());
      return 2;
    case studies::RunStatus::interrupted:
      std::printf("%s: interrupted; checkpoint written, run the same command to resume\n", r.dir.c_str());
      return 130;
    case studies::RunStatus::failed:
      std::fprintf(stderr, "spa-validate run: %s (recorded in %s/failed.json)\n", r.error.c_str(), r.dir.c_str());
      return 2;
    case studies::RunStatus::completed:
      break;
  }
  std::printf("%s: complete%s (timeseries.csv, meta.json)\n", r.dir.c_str(), r.resumed ? " (resumed)" : "");
  return 0;
}

// The options that say which matrix, shared by `all` and `plan` so that both name the same runs.
struct MatrixOptions {
  std::string preset, controls, scenarios, magnifications, seeds;
};

// Every preset with what `plan` estimates for its own matrix (its seeds, one thread per run,
// nothing run yet): the choice a missing --preset asks for, with its cost.
std::string preset_menu() {
  std::ostringstream s;
  s << "give --preset: a name from " << SPA_PRESET_DIR << " or an .ini file. Each preset's matrix as `plan` estimates it "
    << "(one seed, one thread per run, from scratch):";
  for (const std::string& name : studies::scenario_names(SPA_PRESET_DIR)) {
    studies::MatrixRequest q;
    q.scenario_dir = SPA_SCENARIO_DIR;
    q.out_dir = "";
    q.preset_file = studies::preset_file(name);
    const studies::StudyOptions options = studies::read_study_options(q.preset_file);
    q.controls = options.controls;
    q.scenarios = options.scenarios;
    q.magnifications = options.magnifications;
    q.seeds = options.seeds;
    q.control_seeds = options.control_seeds;
    const studies::MatrixPlan plan = studies::plan_matrix(q, 1);
    char line[160];
    std::snprintf(line, sizeof line, "\n  %-16s %3zu runs, %s", name.c_str(), plan.runs.size(),
                  studies::format_duration(plan.wall_left_s).c_str());
    s << line;
  }
  return s.str();
}

void add_matrix_options(po::options_description& opts, studies::MatrixRequest& q, MatrixOptions& m) {
  opts.add_options()
      ("preset", po::value(&m.preset),
       "preset name or .ini file, required (smoke: minutes; nightly: about 2 h; paper: weeks; without it the error lists "
       "every preset with its estimate)")
      ("out", po::value(&q.out_dir)->default_value(q.out_dir), "results folder")
      ("seeds", po::value(&m.seeds),
       "random initial packings per scenario and m: a count N (seeds 1..N), a range A-B or a list A,B,C (default: the "
       "preset's [study] seeds, else 1; nightly: 3; the control arms keep the preset's control_seeds)")
      ("drag", po::value(&q.drag), "drag law for every run (spa-validate list)")
      ("cohesion", po::value(&q.cohesion), "cohesion law for the runs that have one (spa-validate list)")
      ("set", po::value(&q.sets)->composing(), "override a scenario key in every run: --set section.key=value")
      ("controls", po::value(&m.controls),
       "control arms run beside SPA at m = 3 and 6 and judged by the same bands, never changing the exit status:\n"
       "naive (big particles with their own physics), or none (default: the preset's [study] controls; nightly: naive)")
      ("scenarios", po::value(&m.scenarios),
       "only these scenarios, comma-separated (default: the preset's [study] scenarios, else every one)")
      ("magnifications", po::value(&m.magnifications),
       "only these m of 1, 3, 6, comma-separated (default: the preset's [study] magnifications, else all)");
}

// The matrix options into q, after the preset's [study] defaults; checks that every scenario
// exists before anything runs. Returns the preset's study options.
studies::StudyOptions resolve_matrix_options(const po::variables_map& vm, const MatrixOptions& m, studies::MatrixRequest& q) {
  if (!q.drag.empty()) drag::find_drag_model(q.drag);
  if (!q.cohesion.empty()) cohesion::find_cohesion_model(q.cohesion);
  if (m.preset.empty()) throw ParameterError(preset_menu());
  q.preset_file = studies::preset_file(m.preset);
  const studies::StudyOptions options = studies::read_study_options(q.preset_file);
  q.controls = vm.count("controls") ? studies::parse_controls(m.controls, "--controls") : options.controls;
  q.seeds = vm.count("seeds") ? studies::parse_seeds(m.seeds, "--seeds") : options.seeds;
  // The control arms run at the preset's control seeds that this matrix runs, else at all of its seeds.
  q.control_seeds.clear();
  for (int s : options.control_seeds)
    if (std::find(q.seeds.begin(), q.seeds.end(), s) != q.seeds.end()) q.control_seeds.push_back(s);
  if (q.control_seeds.empty()) q.control_seeds = q.seeds;
  q.scenarios = vm.count("scenarios") ? studies::parse_scenario_list(m.scenarios) : options.scenarios;
  q.magnifications =
      vm.count("magnifications") ? studies::parse_magnifications(m.magnifications, "--magnifications") : options.magnifications;
  studies::matrix_runs(q);
  return options;
}

int run_plan(const std::vector<std::string>& args) {
  studies::MatrixRequest q;
  q.scenario_dir = SPA_SCENARIO_DIR;
  int threads = 0, jobs = 1;
  bool json = false;
  po::options_description opts(
      "spa-validate plan: the runs `all` would start with the same options, in its order, one line each: run\n"
      "folder, particles, particle-steps, wall time (measured for a complete run, else estimated on --threads\n"
      "threads, marked ~), and its state in --out (complete, partial with its simulated time, failed, stale: of\n"
      "other inputs or another build, not started; running, with the process that holds it). Nothing runs. The\n"
      "rate is measured on the complete one-thread runs in --out, else a default (studies/plan.hpp). Left out of\n"
      "the estimate: the pours (each bed not yet in OUT/beds adds its own) and the report");
  opts.add_options()("help,h", "show this help");
  MatrixOptions matrix;
  add_matrix_options(opts, q, matrix);
  opts.add_options()
      ("jobs", po::value(&jobs)->default_value(jobs), "runs at a time, as all --jobs: the wall time left divides by them")
      ("threads", po::value(&threads), "threads per run for the estimate (default: the cores over --jobs, as all)")
      ("json", po::bool_switch(&json), "the plan as JSON");
  po::variables_map vm;
  if (!parse_command(args, opts, vm)) return 0;
  require_in("--jobs", jobs, "", Interval{1.0, 64.0, true, true});
  if (!vm.count("threads")) threads = choose_threads(jobs).per_run;
  require_in("--threads", threads, "", Interval{1.0, 1024.0, true, true});
  resolve_matrix_options(vm, matrix, q);
  const studies::MatrixPlan plan = studies::plan_matrix(q, threads, jobs);
  std::fputs((json ? studies::plan_json(plan) : studies::plan_table(plan)).c_str(), stdout);
  // A folder that holds another preset's study: `all` there would rewrite its study.json
  // and judge its runs as this preset's (they are stale for it, and rerun).
  if (const std::optional<analysis::StudyRecord> held = analysis::read_study_record(q.out_dir);
      held && !json && studies::preset_file(held->preset) != q.preset_file)
    std::printf("warning: %s holds a study of preset '%s'; `all --preset %s` there would rerun its runs as this preset's and "
                "replace its study.json (give another --out)\n",
                q.out_dir.c_str(), held->preset.c_str(), matrix.preset.c_str());
  return 0;
}

namespace {

// Runs a command line and returns its standard output; throws naming it when it fails.
std::string command_output(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run `" + command + "`");
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = ::pclose(pipe);
  if (status != 0) throw std::runtime_error("`" + command + "` failed: " + out);
  return out;
}

// The partition's largest node, when sinfo is at hand and answers; else nothing known.
SlurmNodes partition_nodes(const std::string& partition) {
  if (std::system("command -v sinfo >/dev/null 2>&1") != 0) return {};
  try {
    return parse_sinfo(command_output("sinfo -h -N -o '%c %m'" + (partition.empty() ? "" : " -p " + shell_quote(partition))));
  } catch (const std::runtime_error&) {
    return {};  // no controller to ask: a dry run on a login node without one, say
  }
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
std::string sbatch(const std::string& args) {
  const std::string out = command_output("sbatch --parsable " + args);
  return out.substr(0, out.find_first_of(";\n"));
}

}  // namespace

int run_status(const std::vector<std::string>& args) {
  std::string dir;
  bool json = false;
  po::options_description opts(
      "spa-validate status DIR: every run of the matrix in DIR, as `all` recorded it (DIR/study.json), and how far it\n"
      "is: complete, partial (simulated time of its checkpoint), failed (the solver's diagnosis), stale (another\n"
      "build's or other inputs': `all` runs it again), not started; and the time left at the measured rate");
  opts.add_options()("help,h", "show this help")("json", po::bool_switch(&json), "the runs as JSON");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "dir", 1, po::value(&dir))) return 0;
  if (dir.empty()) throw ParameterError("give the results folder (see --help)");
  const std::optional<analysis::StudyRecord> record = analysis::read_study_record(dir);
  if (!record)
    throw ParameterError(dir + " has no study.json: not a results folder of `spa-validate all` (`spa-validate plan --out " +
                         dir + "` lists the runs of any matrix there)");
  const studies::MatrixPlan plan =
      studies::plan_matrix(studies::matrix_of_study(dir, *record), std::max(1, record->threads / std::max(1, record->jobs)),
                           record->jobs);
  // Submitted to Slurm: what the queue says of each task, when squeue is at hand.
  std::map<std::string, std::string> slurm;
  if (std::filesystem::exists(std::filesystem::path(dir) / "slurm/jobs") && std::system("command -v squeue >/dev/null 2>&1") == 0)
    slurm = slurm_states(dir, command_output("squeue -h -r -o '%i %T %r'"));
  if (json) {
    std::fputs(studies::plan_json(plan).c_str(), stdout);
  } else {
    std::fputs(studies::plan_table(plan, slurm).c_str(), stdout);
    if (slurm.count("report")) std::printf("report job: %s\n", slurm["report"].c_str());
  }
  return studies::all_finished(plan) ? 0 : 1;
}


int run_submit(const std::vector<std::string>& args) {
  studies::MatrixRequest q;
  q.scenario_dir = SPA_SCENARIO_DIR;
  SlurmOptions o;
  std::string engine;
  double max_time_h = 24.0;
  bool dry_run = false;
  po::options_description opts(
      "spa-validate submit --engine slurm: the runs of the matrix that are not complete in --out, as Slurm job\n"
      "arrays (one per m and time class: the tasks of an array share -c, --time and --mem), each task one\n"
      "`spa-validate run`, and a report job after them all (afterany). Scripts and task lists go to OUT/slurm/.\n"
      "A task stopped at its time limit checkpoints and requeues itself; submitting again submits only what is\n"
      "still not complete.\n"
      "Then: spa-validate status OUT (app/slurm.hpp says how the scripts work)");
  opts.add_options()("help,h", "show this help")("engine", po::value(&engine), "the scheduler: slurm");
  MatrixOptions matrix;
  add_matrix_options(opts, q, matrix);
  opts.add_options()
      ("partition", po::value(&o.partition), "Slurm partition (default: the cluster's)")
      ("account", po::value(&o.account), "Slurm account (default: yours)")
      ("cpus-per-task", po::value(&o.cpus_per_task)->default_value(o.cpus_per_task),
       "threads of an m = 1 run, at most the CPUs of the partition's largest node (sinfo; the default is capped "
       "there, a larger value asked for is refused); m > 1 runs get this / m^2 (at least 1)")
      ("time-factor", po::value(&o.time_factor)->default_value(o.time_factor, "1.5"),
       "--time of an array: its longest estimate (spa-validate plan) times this, plus 10 min")
      ("max-time", po::value(&max_time_h)->default_value(24.0, "24"),
       "--time of any array at most this many hours (the partition's limit, say): longer runs continue in segments")
      ("signal-margin", po::value(&o.signal_margin_s)->default_value(o.signal_margin_s),
       "s before the time limit at which a run is told to checkpoint and stop")
      ("sbatch-line", po::value(&o.sbatch_lines)->composing(),
       "an sbatch option for every script, repeatable: --sbatch-line=--qos=long becomes #SBATCH --qos=long")
      ("setup", po::value(&o.setup)->composing(),
       "a shell line every script runs first, repeatable: --setup 'module load gcc/12'")
      ("junit", po::value(&o.junit), "the report job also writes its verdicts as a JUnit XML file")
      ("dry-run", po::bool_switch(&dry_run), "print the scripts and the sbatch commands; submit and write nothing");
  po::variables_map vm;
  if (!parse_command(args, opts, vm)) return 0;
  if (engine != "slurm") throw ParameterError("--engine: give slurm (the one scheduler supported), not '" + engine + "'");
  require_in("--cpus-per-task", o.cpus_per_task, "", Interval{1.0, 4096.0, true, true});
  require_in("--time-factor", o.time_factor, "", Interval{1.0, 100.0, true, true});
  require_in("--signal-margin", o.signal_margin_s, "s", Interval{10.0, 86400.0, true, true});
  require_in("--max-time", max_time_h, "h", Interval{0.25, 10000.0, true, true});
  o.max_time_s = 3600.0 * max_time_h;
  check_site_lines(o);
  if (o.signal_margin_s * 2.0 > o.max_time_s)
    throw ParameterError("--signal-margin: at most half of --max-time, or a segment has no time to run");
  resolve_matrix_options(vm, matrix, q);
  o.executable = std::filesystem::read_symlink("/proc/self/exe").string();
  o.preset = matrix.preset;
  o.cpus_given = !vm["cpus-per-task"].defaulted();
  o.nodes = partition_nodes(o.partition);
  const SlurmSubmission sub = slurm_submission(q, o);
  if (o.nodes.cpus == 0) std::printf("note: sinfo lists no node here: -c and --mem are not checked against the cluster\n");
  for (const std::string& note : sub.notes) std::printf("note: %s\n", note.c_str());
  if (sub.arrays.empty()) {
    std::printf("every run of the matrix is complete in %s: nothing to submit (spa-validate report %s)\n", q.out_dir.c_str(),
                q.out_dir.c_str());
    return 0;
  }
  std::string dependency;
  for (const SlurmArray& a : sub.arrays) dependency += ":<" + a.name + ">";
  if (dry_run) {
    for (const SlurmArray& a : sub.arrays)
      std::printf("==> %s (%d tasks)\n%s==> %s\n%s", a.script_file.c_str(), a.tasks, a.script.c_str(), a.runs_file.c_str(),
                  a.runs.c_str());
    std::printf("==> %s\n%s", sub.report_file.c_str(), sub.report_script.c_str());
    for (const SlurmArray& a : sub.arrays) std::printf("sbatch --parsable %s   # -> <%s>\n", a.script_file.c_str(), a.name.c_str());
    std::printf("sbatch --parsable --dependency=afterany%s %s\n", dependency.c_str(), sub.report_file.c_str());
    std::printf("dry run: %d runs to submit, %d complete; nothing submitted\n",
                static_cast<int>(studies::matrix_runs(q).size()) - sub.complete, sub.complete);
    return 0;
  }
  std::filesystem::create_directories(std::filesystem::path(q.out_dir) / "slurm");
  write_study_json(q, matrix.preset, analysis::now_iso(), "");
  std::string jobs;
  dependency.clear();
  for (const SlurmArray& a : sub.arrays) {
    io::write_file_atomically(a.runs_file, a.runs);
    io::write_file_atomically(a.script_file, a.script);
    const std::string id = sbatch(shell_quote(a.script_file));
    std::printf("submitted %s: job array %s, %d tasks, -c %d, --time %s, --mem %.0fM\n", a.name.c_str(), id.c_str(), a.tasks,
                a.cpus, slurm_time(a.time_limit_s).c_str(), a.memory_mb);
    dependency += ":" + id;
    jobs += a.name + " " + id + "\n";
  }
  io::write_file_atomically(sub.report_file, sub.report_script);
  const std::string report = sbatch("--dependency=afterany" + dependency + " " + shell_quote(sub.report_file));
  jobs += "report " + report + "\n";
  io::write_file_atomically((std::filesystem::path(q.out_dir) / "slurm/jobs").string(), jobs);
  std::printf("submitted the report: job %s, after all of them\nfollow it with: spa-validate status %s\n", report.c_str(),
              q.out_dir.c_str());
  return 0;
}

int run_all(const std::vector<std::string>& args) {
  studies::MatrixRequest q;
  q.scenario_dir = SPA_SCENARIO_DIR;
  std::string junit, mesh;
  double progress_every = 10.0;
  bool no_report = false;
  po::options_description opts(
      "spa-validate all: every scenario x m = 1, 3, 6 x seeds, each run as `spa-validate run` (resumable,\n"
      "finished runs skipped), then the analysis, the verdicts against reference/bands.ini, the plots and\n"
      "OUT/report/index.html. Presets: paper (Table 1 as printed; hours per run), nightly (a documented\n"
      "reduction, three seeds at every m: about 2 h on 2 cores with --jobs 2), smoke (the pipeline in well under a minute, for CI);\n"
      "`spa-validate list` shows every preset");
  opts.add_options()("help,h", "show this help");
  MatrixOptions matrix;
  add_matrix_options(opts, q, matrix);
  opts.add_options()
      ("jobs", po::value(&q.jobs)->default_value(1), "runs side by side (the threads are split among them)")
      ("progress-every", po::value(&progress_every)->default_value(progress_every, "10"), kProgressHelp)
      ("junit", po::value(&junit), "also write the verdicts as a JUnit XML file")
      ("strict", po::bool_switch(&q.strict), "a band that applies and is INCONCLUSIVE fails (on in the nightly preset)")
      ("mesh", po::value(&mesh), kMeshHelp)
      ("no-report", po::bool_switch(&no_report), "run the matrix only (build the report later with `report`)");
  po::variables_map vm;
  if (!parse_command(args, opts, vm)) return 0;
  require_in("--progress-every", progress_every, "s", non_negative());
  require_in("--jobs", q.jobs, "", Interval{1.0, 64.0, true, true});
  check_mesh_option(mesh);
  const studies::StudyOptions options = resolve_matrix_options(vm, matrix, q);
  const std::string& preset = matrix.preset;
  q.strict = q.strict || options.strict;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  int complete = 0, skipped = 0, interrupted = 0, locked = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = analysis::now_iso();
  const ThreadChoice threads = choose_threads(q.jobs);
  q.threads_per_run = threads.per_run;
  std::printf("%s\n%s", threads_line(threads).c_str(), threads_warning(threads).c_str());
  write_study_json(q, preset, started, "");
  // What is ahead, from the same list the matrix runs (`spa-validate plan` shows it run by run).
  const studies::MatrixPlan plan = studies::plan_matrix(q, threads.per_run, q.jobs);
  const auto complete_before = std::count_if(plan.runs.begin(), plan.runs.end(), [](const studies::PlannedRun& p) {
    return p.outline.state == studies::FolderState::complete;
  });
  std::printf("plan: %zu runs, %ld complete; about %s of work left, about %s wall with %d job(s) (estimate, pours not "
              "counted: spa-validate plan)\n",
              plan.runs.size(), static_cast<long>(complete_before), studies::format_duration(plan.wall_left_s).c_str(),
              studies::format_duration(plan.wall_left_jobs_s).c_str(), q.jobs);
  studies::ProgressBoard board(stdout, q.jobs, live_progress(), progress_every);
  studies::run_matrix(
      q,
      [&](int slot, const studies::RunRequest& r, const studies::RunReport& rep) {
        using studies::RunStatus;
        const std::string what = rep.status == RunStatus::completed ? "complete"
                                 : rep.status == RunStatus::skipped ? "skipped (already complete)"
                                 : rep.status == RunStatus::locked  ? "skipped (another process runs it: " + rep.holder + ")"
                                 : rep.status == RunStatus::failed  ? "failed, a control: reported, not fatal: " + rep.error
                                                                    : "interrupted (checkpoint written)";
        (rep.status == RunStatus::completed ? complete
         : rep.status == RunStatus::skipped ? skipped
         : rep.status == RunStatus::locked  ? locked
         : rep.status == RunStatus::failed  ? failed
                                            : interrupted)++;
        char line[1024];
        std::snprintf(line, sizeof line, "  %s: %s [%s, %s]", studies::run_label(r).c_str(), what.c_str(),
                      rep.dir.c_str(),
                      studies::format_duration(
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
                          .c_str());
        board.finish(slot, line);
        for (const std::string& n : rep.notices) board.finish(slot, "    " + n);
      },
      [&](int slot, const studies::RunRequest& r, const studies::RunState& st) {
        board.update(slot, studies::run_label(r), st);
      });
  std::printf("matrix: %d complete, %d skipped, %d interrupted, %d run by another process, %d control runs failed; results in %s\n",
              complete, skipped, interrupted, locked, failed, q.out_dir.c_str());
  if (interrupted) return 130;
  if (locked) {
    std::printf("not reporting a matrix that another process is still running: rerun when it ends\n");
    return 2;
  }
  write_study_json(q, preset, started, analysis::now_iso());
  if (no_report) return 0;
  // The analysis has no checkpoint to write: Ctrl-C and SIGTERM end it at once, as they
  // end `report` (every output is written atomically, so nothing is left half-written).
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return report_and_summarize({.results_dir = q.out_dir, .preset = preset, .bands_file = "", .junit_file = junit, .strict = q.strict,
                               .mesh_dir = mesh});
}

}  // namespace spa::app
