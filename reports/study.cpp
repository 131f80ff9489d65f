#include "study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "analysis/csv.hpp"
#include "analysis/metrics.hpp"
#include "analysis/vtk.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/json.hpp"
#include "solver/params.hpp"
#include "studies/settings.hpp"

namespace spa::reports {

namespace fs = std::filesystem;

double wen_yu_umf(double d, double rho_p, double rho_f, double mu_f) {
  constexpr double g = 9.81;
  const double ar = d * d * d * rho_f * (rho_p - rho_f) * g / (mu_f * mu_f);
  const double re_mf = std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7;
  return re_mf * mu_f / (rho_f * d);
}

const BubbleLevel* RunAnalysis::level(double eps_bcl) const {
  for (const BubbleLevel& l : bubbles)
    if (std::abs(l.eps_bcl - eps_bcl) < 1e-9) return &l;
  return nullptr;
}

std::vector<double> diameters(const BubbleLevel& level) {
  std::vector<double> d;
  for (const auto& b : level.bubbles) d.push_back(b.D_b);
  return d;
}

std::vector<std::string> Study::scenarios() const {
  std::set<std::string> names;
  for (const RunAnalysis& r : runs) names.insert(r.scenario);
  return {names.begin(), names.end()};
}

std::vector<int> Study::seeds_of(const std::string& scenario, int m) const {
  std::vector<int> seeds;
  for (const RunAnalysis& r : runs)
    if (r.scenario == scenario && r.m == m) seeds.push_back(r.seed);
  return seeds;
}

const RunAnalysis* Study::find(const std::string& scenario, int m, int seed) const {
  for (const RunAnalysis& r : runs)
    if (r.scenario == scenario && r.m == m && r.seed == seed) return &r;
  return nullptr;
}

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw ParameterError("cannot read '" + p.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Files NAME_NNNN.vtk of a run folder, in index order, with the TIME each one holds.
std::vector<Snapshot> snapshots(const fs::path& dir, const std::string& prefix) {
  std::vector<Snapshot> out;
  const std::regex pattern(prefix + "_([0-9]+)\\.vtk");
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, pattern)) files.emplace_back(std::stol(m[1]), e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& [k, path] : files) out.push_back({path.string(), 0.0});
  return out;
}

// TIME of a particle snapshot: the line after "TIME 1 1 double" near the top.
double particle_snapshot_time(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int k = 0; k < 10 && std::getline(in, line); ++k)
    if (line.rfind("TIME ", 0) == 0 && std::getline(in, line)) return std::stod(line);
  throw ParameterError(path + ": no TIME field in the first lines");
}

RunAnalysis analyse_run(const fs::path& dir, const std::string& scenario, int m, int seed) {
  RunAnalysis r;
  r.scenario = scenario;
  r.dir = dir.string();
  r.m = m;
  r.seed = seed;
  const std::string meta = read_text(dir / "meta.json");
  r.inputs = io::json_string_field(meta, "inputs").value_or("");
  r.revision = io::json_string_field(meta, "revision").value_or("unknown");
  r.host = io::json_string_field(meta, "host").value_or("unknown");
  r.threads = static_cast<int>(io::json_number_field(meta, "threads").value_or(0));
  r.wall_s = io::json_number_field(meta, "wall_s").value_or(0.0);
  r.particles = static_cast<long>(io::json_number_field(meta, "particles").value_or(0));

  studies::Settings s(studies::scenario_schema());
  s.load_text(r.inputs, (dir / "meta.json").string() + " inputs");
  s.validate();
  r.d = s.real("bed.d");
  r.rho_p = s.real("bed.rho_p");
  r.rho_f = s.real("gas.rho_f");
  r.mu_f = s.real("gas.mu_f");
  r.bed_width = s.real("bed.width");
  r.umf_wen_yu = wen_yu_umf(r.d, r.rho_p, r.rho_f, r.mu_f);

  const analysis::CsvColumns c =
      analysis::read_csv_columns((dir / "timeseries.csv").string(), {"t", "u0", "dP", "H_L", "bed_height"});
  r.t = c.values.at("t");
  r.u0 = c.values.at("u0");
  r.dP = c.values.at("dP");
  r.H_L = c.values.at("H_L");
  r.bed_height = c.values.at("bed_height");
  if (c.rows == 0) throw ParameterError((dir / "timeseries.csv").string() + ": no data rows");

  // u_mf only where u0 falls after its maximum: a run that never defluidizes has no branch.
  std::vector<analysis::UmfSample> series(c.rows);
  for (std::size_t k = 0; k < c.rows; ++k) series[k] = {r.t[k], r.u0[k], r.dP[k]};
  const auto peak = std::max_element(r.u0.begin(), r.u0.end());
  if (r.u0.back() < 0.5 * *peak) {
    r.defluidization = analysis::defluidization_branch(series);
    if (r.defluidization.size() > analysis::UmfOptions{}.max_points)
      r.defluidization = analysis::bin_by_u0(r.defluidization, analysis::UmfOptions{}.max_points);
    try {
      r.umf = analysis::fit_umf_curve(r.defluidization);
    } catch (const ParameterError& e) {
      r.umf_error = e.what();
    }
  }

  // Mixing on H_L / H_bed: an expanding bed lifts H_L and H_bed together, which is not
  // mixing; the ratio starts near 1/4 and reaches 1/2 when the lower half is spread over the bed.
  std::vector<analysis::MixingSample> mixing(c.rows);
  for (std::size_t k = 0; k < c.rows; ++k) mixing[k] = {r.t[k], r.H_L[k] / r.bed_height[k]};
  r.mixing = analysis::mixing_times_to_level(mixing, kBreakthroughMargin, 0.5);

  r.voidage = snapshots(dir, "voidage");
  r.particle_snapshots = snapshots(dir, "particles");
  for (Snapshot& p : r.particle_snapshots) p.t = particle_snapshot_time(p.file);
  std::vector<analysis::ScalarField> fields;
  std::vector<double> times;
  for (Snapshot& v : r.voidage) {
    fields.push_back(analysis::read_vtk_scalar(v.file, "voidage"));
    if (!fields.back().time) throw ParameterError(v.file + ": no TIME field");
    v.t = *fields.back().time;
    times.push_back(v.t);
  }
  std::vector<double> levels;
  std::stringstream eps(s.text("analysis.eps_bcl"));
  for (std::string item; std::getline(eps, item, ',');) levels.push_back(std::stod(item));
  if (!fields.empty()) {
    r.bubbles = analysis::analyse_snapshots(fields, times, levels, r.bed_width / kBubbleBinsPerWidth, r.bed_width);
    io::write_file_atomically((dir / "bubbles.csv").string(), analysis::bubbles_csv(r.bubbles));
    io::write_file_atomically((dir / "histogram.csv").string(), analysis::histogram_csv(r.bubbles));
  }
  return r;
}

}  // namespace

Study analyse_study(const std::string& dir, const std::string& preset) {
  if (!fs::is_directory(dir)) throw ParameterError("results folder '" + dir + "' does not exist");
  Study st;
  st.dir = dir;
  st.preset = preset;
  const fs::path study_json = fs::path(dir) / "study.json";
  if (fs::exists(study_json)) {
    const std::string js = read_text(study_json);
    st.preset = io::json_string_field(js, "preset").value_or(preset);
    st.drag = io::json_string_field(js, "drag").value_or("");
    st.cohesion = io::json_string_field(js, "cohesion").value_or("");
    st.revision = io::json_string_field(js, "revision").value_or("unknown");
    st.host = io::json_string_field(js, "host").value_or("unknown");
    st.started = io::json_string_field(js, "started").value_or("");
    st.finished = io::json_string_field(js, "finished").value_or("");
    st.threads = static_cast<int>(io::json_number_field(js, "threads").value_or(0));
    st.jobs = static_cast<int>(io::json_number_field(js, "jobs").value_or(0));
    st.seeds = static_cast<int>(io::json_number_field(js, "seeds").value_or(0));
    st.sets = io::json_string_array_field(js, "sets");
  }
  if (st.preset.empty())
    throw ParameterError(dir + ": no study.json (written by `spa-validate all`); say which preset the runs used with --preset");

  const std::regex run_name("spa_m([0-9]+)_seed([0-9]+)");
  std::vector<std::tuple<std::string, int, int, fs::path>> found;
  for (const auto& scenario : fs::directory_iterator(dir)) {
    if (!scenario.is_directory() || scenario.path().filename() == "beds" || scenario.path().filename() == "report") continue;
    for (const auto& run : fs::directory_iterator(scenario.path())) {
      std::smatch m;
      const std::string name = run.path().filename().string();
      if (!run.is_directory() || !std::regex_match(name, m, run_name)) continue;
      if (!fs::exists(run.path() / "meta.json")) {
        st.unfinished.push_back(run.path().string());
        continue;
      }
      found.emplace_back(scenario.path().filename().string(), std::stoi(m[1]), std::stoi(m[2]), run.path());
    }
  }
  std::sort(found.begin(), found.end());
  std::sort(st.unfinished.begin(), st.unfinished.end());
  if (found.empty() && st.unfinished.empty()) throw ParameterError(dir + ": no runs found (expected <scenario>/spa_m<m>_seed<s>/)");
  for (const auto& [scenario, m, seed, path] : found) st.runs.push_back(analyse_run(path, scenario, m, seed));
  if (st.revision.empty() && !st.runs.empty()) st.revision = st.runs.front().revision;
  if (st.host.empty() && !st.runs.empty()) st.host = st.runs.front().host;
  return st;
}

std::vector<MetricRow> study_metrics(const Study& st) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<MetricRow> rows;
  for (const RunAnalysis& r : st.runs) {
    auto add = [&](const std::string& name, const std::string& units, double v) {
      rows.push_back({r.scenario, r.m, r.seed, name, units, v});
    };
    const RunAnalysis* ref = r.m == 1 ? nullptr : st.find(r.scenario, 1, r.seed);
    if (!r.defluidization.empty()) {
      add("u_mf", "m/s", r.umf ? r.umf->u_mf : nan);
      add("u_mf/Wen-Yu", "-", r.umf ? r.umf->u_mf / r.umf_wen_yu : nan);
      if (ref) add("u_mf error vs m=1", "-", r.umf && ref->umf ? analysis::relative_error(r.umf->u_mf, ref->umf->u_mf) : nan);
    }
    add("t_breakthrough", "s", r.mixing.t_breakthrough.value_or(inf));
    add("t_mixed", "s", r.mixing.t_mixed.value_or(inf));
    if (ref) add("H_L error vs m=1", "-", analysis::mean_relative_error(r.t, r.H_L, ref->t, ref->H_L));
    for (const BubbleLevel& l : r.bubbles) {
      char eps[16];
      std::snprintf(eps, sizeof eps, " at %.2g", l.eps_bcl);
      const std::vector<double> d = diameters(l);
      double u_sum = 0.0;
      int u_n = 0;
      for (const auto& b : l.bubbles)
        if (std::isfinite(b.u_b)) u_sum += b.u_b, ++u_n;
      add(std::string("bubbles") + eps, "-", static_cast<double>(d.size()));
      add(std::string("mean u_b") + eps, "m/s", u_n ? u_sum / u_n : nan);
      if (!ref) continue;
      const BubbleLevel* l1 = ref->level(l.eps_bcl);
      const std::vector<double> d1 = l1 ? diameters(*l1) : std::vector<double>{};
      const bool both = !d.empty() && !d1.empty();
      add(std::string("bubble count ratio vs m=1") + eps, "-",
          d1.empty() ? nan : static_cast<double>(d.size()) / static_cast<double>(d1.size()));
      add(std::string("D_b W1 vs m=1") + eps, "m", both ? analysis::wasserstein1(d, d1) : nan);
      add(std::string("D_b KS vs m=1") + eps, "-", both ? analysis::ks_statistic(d, d1) : nan);
    }
    add("wall time", "s", r.wall_s);
  }
  return rows;
}

}  // namespace spa::reports
