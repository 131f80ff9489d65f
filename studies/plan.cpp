#include "plan.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/json.hpp"
#include "analysis/run_record.hpp"
#include "progress.hpp"
#include "settings.hpp"

namespace spa::studies {

namespace {

namespace fs = std::filesystem;

// The share of a run still to do: all of it unless its checkpoint got somewhere.
double left_fraction(const RunOutline& o) {
  switch (o.state) {
    case FolderState::complete: return 0.0;
    case FolderState::partial: return 1.0 - o.t_done / o.t_end;
    default: return 1.0;
  }
}

}  // namespace

double amdahl_speedup(int threads) { return 1.0 / (kSerialShare + (1.0 - kSerialShare) / threads); }

double memory_estimate_bytes(std::int64_t particles) { return 32.0 * (1 << 20) + 1024.0 * static_cast<double>(particles); }

MatrixPlan plan_matrix(const MatrixRequest& q, int threads, int jobs) {
  MatrixPlan plan;
  plan.threads = threads;
  plan.jobs = std::max(1, jobs);
  double measured_steps = 0.0, measured_wall = 0.0;
  for (const RunRequest& r : matrix_runs(q)) {
    PlannedRun p{.outline = outline_run(r)};
    p.particle_steps = static_cast<double>(p.outline.particles) * static_cast<double>(p.outline.dem_steps);
    p.memory_bytes = memory_estimate_bytes(p.outline.particles);
    if (p.outline.state == FolderState::complete)
      p.wall_s = analysis::read_meta((fs::path(p.outline.dir) / "meta.json").string()).wall_s;
    plan.runs.push_back(p);
    if (p.outline.state != FolderState::complete) continue;
    const analysis::RunMeta meta = analysis::read_meta((fs::path(p.outline.dir) / "meta.json").string());
    if (meta.threads != 1 || meta.wall_s <= 0.0) continue;
    measured_steps += static_cast<double>(meta.particles) * static_cast<double>(meta.dem_steps);
    measured_wall += meta.wall_s;
    ++plan.rate_runs;
  }
  if (plan.rate_runs > 0) plan.rate = measured_steps / measured_wall;
  double longest_left = 0.0;
  for (PlannedRun& p : plan.runs) {
    p.wall_estimate_s = p.particle_steps / (plan.rate * amdahl_speedup(threads));
    const double left = p.wall_estimate_s * left_fraction(p.outline);
    plan.wall_left_s += left;
    longest_left = std::max(longest_left, left);
  }
  plan.wall_left_jobs_s = std::max(plan.wall_left_s / plan.jobs, longest_left);
  return plan;
}

MatrixRequest matrix_of_study(const std::string& dir, const analysis::StudyRecord& record) {
  MatrixRequest q;
  q.scenario_dir = SPA_SCENARIO_DIR;
  q.preset_file = preset_file(record.preset);
  const StudyOptions preset = read_study_options(q.preset_file);
  q.sets = record.sets;
  q.out_dir = dir;
  if (!record.seeds.empty()) q.seeds = record.seeds;
  q.control_seeds = record.control_seeds;
  q.jobs = std::max(1, record.jobs);
  q.drag = record.drag;
  q.cohesion = record.cohesion;
  q.strict = record.strict;
  q.controls = record.controls;
  q.scenarios = record.scenarios.empty() ? preset.scenarios : record.scenarios;
  q.magnifications = record.magnifications.empty() ? preset.magnifications : record.magnifications;
  return q;
}

std::string state_text(const RunOutline& o) {
  std::string state = folder_state_name(o.state);
  if (o.state == FolderState::partial) {
    char done[64];
    std::snprintf(done, sizeof done, " (%.3g / %.3g s)", o.t_done, o.t_end);
    state += done;
  }
  if (o.state == FolderState::failed) state += (o.id.mode == SpaMode::spa ? "" : " (a control: its result)") + (": " + o.error);
  if (!o.running.empty()) state += ", running (" + o.running + ")";
  return state;
}

bool all_finished(const MatrixPlan& plan) {
  return std::all_of(plan.runs.begin(), plan.runs.end(), [](const PlannedRun& p) {
    return p.outline.state == FolderState::complete ||
           (p.outline.state == FolderState::failed && p.outline.id.mode != SpaMode::spa);
  });
}

std::string plan_table(const MatrixPlan& plan, const std::map<std::string, std::string>& notes) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-48s %9s %14s %12s  %s\n", "run", "particles", "particle-steps", "wall", "state");
  s << line;
  int complete = 0, running = 0;
  for (const PlannedRun& p : plan.runs) {
    const RunOutline& o = p.outline;
    std::string state = state_text(o);
    if (const auto note = notes.find(o.id.path()); note != notes.end()) state += " [" + note->second + "]";
    complete += o.state == FolderState::complete;
    running += !o.running.empty();
    // A complete run shows the wall time it took; the others the estimate, marked ~.
    const std::string wall = o.state == FolderState::complete && p.wall_s > 0.0 ? format_duration(p.wall_s)
                                                                                : "~" + format_duration(p.wall_estimate_s);
    std::snprintf(line, sizeof line, "%-48s %9ld %14.3g %12s  ", o.id.path().c_str(), o.particles, p.particle_steps, wall.c_str());
    s << line << state << '\n';
  }
  std::snprintf(line, sizeof line, "%zu runs, %d complete, %d running; %s of work left on %d thread(s) per run", plan.runs.size(),
                complete, running, format_duration(plan.wall_left_s).c_str(), plan.threads);
  s << line;
  if (plan.jobs > 1)
    s << ", about " << format_duration(plan.wall_left_jobs_s) << " with " << plan.jobs << " jobs at a time";
  std::snprintf(line, sizeof line, "; pours not counted (wall: measured, ~ estimated; rate %.3g particle-steps/s per thread, ",
                plan.rate);
  s << line
    << (plan.rate_runs ? "measured on " + std::to_string(plan.rate_runs) + " complete one-thread run(s))\n"
                       : std::string("the default: no complete one-thread run to measure it on)\n"));
  return s.str();
}

std::string plan_json(const MatrixPlan& plan) {
  using analysis::json_escape, analysis::json_number;
  std::ostringstream s;
  s << "{\"threads\": " << plan.threads << ", \"jobs\": " << plan.jobs << ", \"rate\": " << json_number(plan.rate)
    << ", \"rate_runs\": " << plan.rate_runs << ", \"wall_left_s\": " << json_number(plan.wall_left_s)
    << ", \"wall_left_jobs_s\": " << json_number(plan.wall_left_jobs_s) << ", \"runs\": [\n";
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const PlannedRun& p = plan.runs[k];
    const RunOutline& o = p.outline;
    s << "  {\"run\": \"" << json_escape(o.id.path()) << "\", \"dir\": \"" << json_escape(o.dir) << "\", \"input_hash\": \""
      << o.input_hash << "\", \"particles\": " << o.particles << ", \"dem_steps\": " << o.dem_steps
      << ", \"particle_steps\": " << json_number(p.particle_steps) << ", \"t_end\": " << json_number(o.t_end)
      << ", \"wall_estimate_s\": " << json_number(p.wall_estimate_s)
      << ", \"wall_s\": " << (o.state == FolderState::complete ? json_number(p.wall_s) : std::string("null"))
      << ", \"state\": \"" << folder_state_name(o.state) << "\", \"running\": \"" << json_escape(o.running)
      << "\", \"t_done\": " << json_number(o.t_done) << ", \"error\": \"" << json_escape(o.error) << "\"}"
      << (k + 1 < plan.runs.size() ? ",\n" : "\n");
  }
  s << "]}\n";
  return s.str();
}

}  // namespace spa::studies
