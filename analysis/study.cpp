#include "study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <set>
#include <sstream>

#include "correlations.hpp"
#include "ini.hpp"
#include "metrics.hpp"
#include "run_record.hpp"
#include "solver/bed.hpp"
#include "solver/drag/drag_model.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/params.hpp"
#include "vtk.hpp"
#include "vtk_particles.hpp"

namespace spa::analysis {

namespace fs = std::filesystem;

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

std::vector<std::string> Study::builds() const {
  std::set<std::string> b;
  for (const std::vector<RunAnalysis>* set : {&runs, &other_runs})
    for (const RunAnalysis& r : *set) b.insert(r.build);
  for (const FailedRun& f : failed) b.insert(f.build);
  return {b.begin(), b.end()};
}

std::vector<std::string> Study::scenarios() const {
  std::set<std::string> names;
  for (const RunAnalysis& r : runs) names.insert(r.scenario);
  return {names.begin(), names.end()};
}

std::vector<int> Study::seeds_of(const std::string& scenario, int m) const {
  std::set<int> seeds;
  for (const RunAnalysis& r : runs)
    if (r.scenario == scenario && r.m == m) seeds.insert(r.seed);
  for (const FailedRun& f : failed)
    if (f.id.scenario == scenario && f.id.m == m && failure(scenario, m, static_cast<int>(f.id.seed)) == &f)
      seeds.insert(static_cast<int>(f.id.seed));
  return {seeds.begin(), seeds.end()};
}

const RunAnalysis* Study::find(const std::string& scenario, int m, int seed) const {
  for (const RunAnalysis& r : runs)
    if (r.scenario == scenario && r.m == m && r.seed == seed) return &r;
  return nullptr;
}

const FailedRun* Study::failure(const std::string& scenario, int m, int seed) const {
  for (const FailedRun& f : failed)
    if (f.id.scenario == scenario && f.id.m == m && f.id.seed == static_cast<std::uint64_t>(seed) &&
        f.id.mode == (m == 1 ? SpaMode::spa : arm) && f.id.rotation == RotationFrom::original)
      return &f;
  return nullptr;
}

Study control_arm(const Study& st, SpaMode mode) {
  Study view;
  view.dir = st.dir;
  view.record = st.record;
  view.failed = st.failed;
  view.unfinished = st.unfinished;
  view.arm = mode;
  for (const RunAnalysis& r : st.runs)
    if (r.m == 1) view.runs.push_back(r);
  for (const RunAnalysis& r : st.other_runs)
    if (r.id.mode == mode && r.id.rotation == RotationFrom::original && r.m > 1) view.runs.push_back(r);
  return view;
}

namespace {

// The few inputs the analysis needs, from the INI text a run recorded in its meta.json.
struct RecordedInputs {
  double d = 0.0, rho_p = 0.0, rho_f = 0.0, mu_f = 0.0, bed_width = 0.0;
  std::vector<double> eps_bcl;
  std::string drag;  // coupling.drag; empty in a record that does not name it
};

RecordedInputs recorded_inputs(const std::string& inputs, const std::string& origin) {
  std::map<std::string, IniValue> by_key;
  for (IniValue& v : read_ini_text(inputs, origin)) by_key[v.key] = std::move(v);
  auto text = [&](const std::string& key) -> const IniValue& {
    const auto it = by_key.find(key);
    if (it == by_key.end()) throw ParameterError(origin + ": no " + key);
    return it->second;
  };
  auto number = [&](const std::string& key) {
    const IniValue& v = text(key);
    char* end = nullptr;
    const double x = std::strtod(v.value.c_str(), &end);
    if (v.value.empty() || *end != '\0' || !std::isfinite(x))
      throw ParameterError(v.origin + ": " + key + " = '" + v.value + "' is not a number");
    return x;
  };
  RecordedInputs r{number("bed.d"), number("bed.rho_p"), number("gas.rho_f"), number("gas.mu_f"), number("bed.width"), {},
                   by_key.count("coupling.drag") ? text("coupling.drag").value : ""};
  std::stringstream eps(text("analysis.eps_bcl").value);
  for (std::string item; std::getline(eps, item, ',');) r.eps_bcl.push_back(std::stod(item));
  return r;
}

// Whether the gas ever carried the bed: dP averaged over the samples at the largest u0
// (within 1%: the hold) against the bed's weight per area (kFluidizedWeightFraction).
void check_fluidized(RunAnalysis& r) {
  r.u0_max = *std::max_element(r.u0.begin(), r.u0.end());
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < r.u0.size(); ++k)
    if (r.u0[k] >= 0.99 * r.u0_max) sum += r.dP[k], ++n;
  r.dP_hold = sum / n;
  r.never_fluidized = r.dP_weight > 0.0 && r.u0_max > 0.0 && r.dP_hold < kFluidizedWeightFraction * r.dP_weight;
}

// The first sample after the maximum of u0 where u0 has fallen to u (nullopt: never).
std::optional<std::size_t> crossing(const RunAnalysis& r, double u) {
  if (r.u0.empty()) return std::nullopt;
  const auto peak = static_cast<std::size_t>(std::max_element(r.u0.begin(), r.u0.end()) - r.u0.begin());
  for (std::size_t k = peak; k < r.u0.size(); ++k)
    if (r.u0[k] <= u) return k;
  return std::nullopt;
}

// The voidage from the bed height when u0 first falls to u (NaN: never, or no packing).
double voidage_at(const RunAnalysis& r, double u) {
  const std::optional<std::size_t> k = crossing(r, u);
  if (!k || !(r.packing.height > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - (1.0 - r.packing.voidage) * r.packing.height / r.bed_height[*k];
}

// eps_mf and eps_half at the scenario's u0_ref; eps_end and the order from the last particle snapshot.
void voidage_at_common_u0(RunAnalysis& r, double u0_ref) {
  if (!std::isfinite(u0_ref) || r.defluidization.empty()) return;
  r.u0_ref = u0_ref;
  r.eps_mf = voidage_at(r, u0_ref);
  r.eps_half = voidage_at(r, 0.5 * u0_ref);
  const std::optional<std::size_t> k = crossing(r, u0_ref);
  if (!k || r.particle_snapshots.empty() || r.particle_snapshots.back().t < r.t[*k]) return;
  const Bulk end = measure_bulk(read_particles_vtk(r.particle_snapshots.back().file), r.bed_width, spa::window_diameter(r.d));
  r.eps_end = end.voidage;
  r.psi6_end = end.psi6;
  r.six_end = end.six_share;
}

// The original's u_mf per scenario: the fit's mean over the SPA arm's m = 1 seeds.
std::map<std::string, double> original_umf(const std::vector<RunAnalysis>& runs) {
  std::map<std::string, std::pair<double, int>> sum;
  for (const RunAnalysis& r : runs)
    if (r.m == 1 && r.umf) {
      sum[r.scenario].first += r.umf->u_mf;
      ++sum[r.scenario].second;
    }
  std::map<std::string, double> u;
  for (const auto& [scenario, s] : sum) u[scenario] = s.first / s.second;
  return u;
}

// The fit's fixed-bed slope at u_mf over the drag law's for the poured bed at rest (the
// law at the diameter it sees: the original d under SPA, d' for a naive bed); NaN without
// a recorded law or packing.
double fixed_bed_over_law(const RunAnalysis& r, const UmfFit& f, const drag::DragModel* drag) {
  if (!drag || !(r.packing.height > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double d_law = r.id.mode == SpaMode::spa ? r.d : r.m * r.d;
  const double h = 1e-3 * f.u_mf;
  const auto dP = [&](double u0) {
    return r.packing.height * drag::static_bed_gradient(*drag, r.packing.voidage, d_law, r.mu_f, r.rho_f, u0);
  };
  return fixed_bed_slope(f, f.u_mf) / ((dP(f.u_mf + h) - dP(f.u_mf - h)) / (2.0 * h));
}

// Refuses a fixed-bed branch that is not a bed at rest (umf.hpp, kMaxFixedBedSlopeOverLaw).
void require_bed_at_rest(const RunAnalysis& r, double over_law, const char* what) {
  if (!std::isfinite(over_law) || (over_law <= kMaxFixedBedSlopeOverLaw && over_law >= 1.0 / kMaxFixedBedSlopeOverLaw))
    return;
  char why[400];
  std::snprintf(why, sizeof why,
                "%s: below u_mf dP rises %.3g times as steeply as the drag law gives this bed at rest (voidage %.3f, "
                "%.3g m high); a bed at rest lies within %g times of it, so these points are not a fixed bed "
                "(a plug falling back, or a bed still moving)",
                what, over_law, r.packing.voidage, r.packing.height, kMaxFixedBedSlopeOverLaw);
  throw ParameterError(why);
}

// u_mf only where u0 falls after its maximum: a run that never defluidizes has no branch.
// A stepped run's branch is its holds (holds.csv), one point each; a ramp's is the
// time series' falling part, binned.
void fit_defluidization(RunAnalysis& r, const fs::path& dir, const drag::DragModel* drag) {
  std::vector<UmfSample> series(r.t.size());
  for (std::size_t k = 0; k < r.t.size(); ++k) series[k] = {r.t[k], r.u0[k], r.dP[k]};
  if (r.u0.back() >= 0.5 * r.u0_max) return;
  if (fs::exists(dir / "holds.csv")) {
    r.holds = read_holds((dir / "holds.csv").string());
    r.defluidization = hold_points(r.holds);
  } else {
    r.defluidization = defluidization_branch(series);
    if (r.defluidization.size() > UmfOptions{}.max_points)
      r.defluidization = bin_by_u0(r.defluidization, UmfOptions{}.max_points);
  }
  if (r.never_fluidized) {
    char why[160];
    std::snprintf(why, sizeof why, "the bed never fluidized: at u0 = %.3g m/s the gas carried %.0f%% of its weight",
                  r.u0_max, 100.0 * r.dP_hold / r.dP_weight);
    r.umf_error = why;
    return;
  }
  try {
    const UmfFit f = fit_umf_curve(r.defluidization);
    r.fixed_bed_over_law = fixed_bed_over_law(r, f, drag);
    require_bed_at_rest(r, r.fixed_bed_over_law, "u_mf fit");
    r.umf = f;
  } catch (const ParameterError& e) {
    r.umf_error = e.what();
  }
  if (r.dP_weight <= 0.0) return;
  try {
    const UmfFit f = fit_umf_weight_line(r.defluidization, r.dP_weight);
    require_bed_at_rest(r, fixed_bed_over_law(r, f, drag), "u_mf by the weight line");
    r.umf_weight_line = f;
  } catch (const ParameterError& e) {
    r.umf_weight_line_error = e.what();
  }
}

// Bubbles of every voidage snapshot at the run's eps_bcl levels, written beside them.
void analyse_bubbles(RunAnalysis& r, const fs::path& dir, const RecordedInputs& in) {
  std::vector<ScalarField> fields;
  std::vector<double> times;
  for (Snapshot& v : r.voidage) {
    fields.push_back(read_vtk_scalar(v.file, "voidage"));
    if (!fields.back().time) throw ParameterError(v.file + ": no TIME field");
    v.t = *fields.back().time;
    times.push_back(v.t);
  }
  if (fields.empty()) return;
  r.bubbles = analyse_snapshots(fields, times, in.eps_bcl, in.bed_width / kBubbleBinsPerWidth, in.bed_width);
  io::write_file_atomically((dir / "bubbles.csv").string(), bubbles_csv(r.bubbles));
  io::write_file_atomically((dir / "histogram.csv").string(), histogram_csv(r.bubbles));
}

RunAnalysis analyse_run(const fs::path& dir, const RunId& id, const RunMeta& meta) {
  RunAnalysis r;
  r.id = id;
  r.scenario = id.scenario;
  r.dir = dir.string();
  r.m = id.m;
  r.seed = static_cast<int>(id.seed);
  r.build = meta.build;
  r.inputs = meta.inputs;
  r.revision = meta.revision;
  r.host = meta.host;
  r.threads = meta.threads;
  r.wall_s = meta.wall_s;
  r.particles = meta.particles;
  r.dP_weight = meta.dP_weight;
  r.packing = meta.packing;
  const RecordedInputs in = recorded_inputs(r.inputs, (dir / "meta.json").string() + " inputs");
  r.d = in.d;
  r.rho_p = in.rho_p;
  r.rho_f = in.rho_f;
  r.mu_f = in.mu_f;
  r.bed_width = in.bed_width;
  r.umf_wen_yu = wen_yu_umf(r.d, r.rho_p, r.rho_f, r.mu_f);

  for (const TimeseriesRow& row : read_timeseries((dir / "timeseries.csv").string())) {
    r.t.push_back(row.t);
    r.u0.push_back(row.u0);
    r.dP.push_back(row.dP);
    r.H_L.push_back(row.H_L);
    r.bed_height.push_back(row.bed_height);
  }
  for (const std::string& f : snapshot_files(dir.string(), "voidage")) r.voidage.push_back({f, 0.0});
  for (const std::string& f : snapshot_files(dir.string(), "particles")) r.particle_snapshots.push_back({f, particles_vtk_time(f)});
  check_fluidized(r);
  fit_defluidization(r, dir, in.drag.empty() ? nullptr : &drag::find_drag_model(in.drag));
  r.mixing = bed_mixing_times(r.t, r.H_L, r.bed_height);

  analyse_bubbles(r, dir, in);
  return r;
}

}  // namespace

Study analyse_study(const std::string& dir, const std::string& preset) {
  if (!fs::is_directory(dir)) throw ParameterError("results folder '" + dir + "' does not exist");
  Study st;
  st.dir = dir;
  st.record.preset = preset;
  if (const std::optional<StudyRecord> q = read_study_record(dir)) {
    st.record = *q;
    if (st.record.preset.empty()) st.record.preset = preset;
  }
  if (st.record.preset.empty())
    throw ParameterError(dir + ": no study.json (written by `spa-validate all`); say which preset the runs used with --preset");

  std::vector<std::tuple<std::string, int, std::uint64_t, std::string, RunId, RunMeta>> found;  // sort keys first
  for (const auto& scenario : fs::directory_iterator(dir)) {
    if (!scenario.is_directory() || scenario.path().filename() == "beds" || scenario.path().filename() == "report") continue;
    for (const auto& run : fs::directory_iterator(scenario.path())) {
      const std::optional<RunId> id = RunId::parse(scenario.path().filename().string(), run.path().filename().string());
      if (!run.is_directory() || !id) continue;
      if (!fs::exists(run.path() / "meta.json") && fs::exists(run.path() / "failed.json")) {
        const RunFailure f = read_failure((run.path() / "failed.json").string());
        st.failed.push_back({*id, run.path().string(), f.error, f.build});
        continue;
      }
      if (!fs::exists(run.path() / "meta.json")) {
        st.unfinished.push_back(run.path().string());
        continue;
      }
      try {
        found.emplace_back(id->scenario, id->m, id->seed, id->folder_name(), *id, read_meta((run.path() / "meta.json").string()));
      } catch (const ParameterError& e) {
        st.unfinished.push_back(run.path().string() + " (" + e.what() + ")");  // a record of another schema: stale
      }
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a), std::get<3>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b), std::get<3>(b));
  });
  std::sort(st.unfinished.begin(), st.unfinished.end());
  std::sort(st.failed.begin(), st.failed.end(), [](const FailedRun& a, const FailedRun& b) { return a.dir < b.dir; });
  if (found.empty() && st.unfinished.empty() && st.failed.empty()) throw ParameterError(dir + ": no runs found (expected <scenario>/spa_m<m>_seed<s>/)");
  for (const auto& [scenario, m, seed, name, id, meta] : found) {
    const bool spa = id.mode == SpaMode::spa && id.rotation == RotationFrom::original;
    // One run whose outputs cannot be read (an emptied timeseries.csv) is that run's
    // failure, listed with the reason, not the whole study's.
    try {
      (spa ? st.runs : st.other_runs).push_back(analyse_run(fs::path(dir) / id.path(), id, meta));
    } catch (const std::exception& e) {
      st.failed.push_back({id, (fs::path(dir) / id.path()).string(), std::string("its outputs cannot be read: ") + e.what(), meta.build});
    }
  }
  const std::map<std::string, double> u0_ref = original_umf(st.runs);
  for (std::vector<RunAnalysis>* arm : {&st.runs, &st.other_runs})
    for (RunAnalysis& r : *arm)
      if (const auto u = u0_ref.find(r.scenario); u != u0_ref.end()) voidage_at_common_u0(r, u->second);
  if (st.record.revision.empty() && !st.runs.empty()) st.record.revision = st.runs.front().revision;
  if (st.record.host.empty() && !st.runs.empty()) st.record.host = st.runs.front().host;
  return st;
}

std::string packing_flag(const RunAnalysis& r) {
  const double phi = r.packing.area_fraction;
  if (!(phi > kHexagonalAreaFraction)) return "";
  const double d_rep = r.id.m * r.d, d_w = spa::window_diameter(r.d);
  const double window = r.packing.height - 6.0 * d_w;  // 3 d_w above the floor and below the surface
  char text[400];
  std::snprintf(text, sizeof text,
                "area fraction %.4f is above the hexagonal limit %.4f: equal discs reach it only overlapping every "
                "neighbour by %.1f%% of d'. Its bulk window is %.2g d' tall (%.3g mm), where discs counted whole by their "
                "centres over-count: eps_0 of this bed is not measured",
                phi, kHexagonalAreaFraction, 100.0 * (1.0 - std::sqrt(kHexagonalAreaFraction / phi)), window / d_rep, 1e3 * window);
  return text;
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
      if (r.dP_weight > 0.0) add("u_mf (weight line)", "m/s", r.umf_weight_line ? r.umf_weight_line->u_mf : nan);
      if (!r.holds.empty()) {
        add("holds", "-", static_cast<double>(r.holds.size()));
        add("holds not steady", "-",
            static_cast<double>(std::count_if(r.holds.begin(), r.holds.end(), [](const Hold& h) { return !h.steady; })));
      }
      if (r.packing.height > 0.0) {
        add("eps_mf", "-", r.eps_mf);
        add("eps at u_mf/2", "-", r.eps_half);
        add("eps_end", "-", r.eps_end);
        add("psi6_end", "-", r.psi6_end);
        add("six-neighbour share (end)", "-", r.six_end);
      }
      if (std::isfinite(r.fixed_bed_over_law)) add("fixed-bed slope / drag law's at rest", "-", r.fixed_bed_over_law);
      add("u_mf/Wen-Yu", "-", r.umf ? r.umf->u_mf / r.umf_wen_yu : nan);
      if (ref) add("u_mf error vs m=1", "-", r.umf && ref->umf ? relative_error(r.umf->u_mf, ref->umf->u_mf) : nan);
    }
    add("t_breakthrough", "s", r.mixing.t_breakthrough.value_or(inf));
    add("t_mixed", "s", r.mixing.t_mixed.value_or(inf));
    if (ref) add("H_L error vs m=1", "-", mean_relative_error(r.t, r.H_L, ref->t, ref->H_L));
    for (const BubbleLevel& l : r.bubbles) {
      char eps[16];
      std::snprintf(eps, sizeof eps, " at %.2g", l.eps_bcl);
      const std::vector<double> d = diameters(l);
      const std::vector<double> u = rise_velocities(l);
      add(std::string("bubbles") + eps, "-", static_cast<double>(d.size()));
      add(std::string("mean u_b") + eps, "m/s", u.empty() ? nan : std::accumulate(u.begin(), u.end(), 0.0) / static_cast<double>(u.size()));
      if (!ref) continue;
      const BubbleLevel* l1 = ref->level(l.eps_bcl);
      const std::vector<double> d1 = l1 ? diameters(*l1) : std::vector<double>{};
      const SampleComparison c = compare_samples(d, d1);
      add(std::string("bubble count ratio vs m=1") + eps, "-", c.count_ratio);
      add(std::string("D_b W1 vs m=1") + eps, "m", c.wasserstein1);
      add(std::string("D_b KS vs m=1") + eps, "-", c.ks);
    }
    if (r.packing.height > 0.0) {
      add("eps_0 (settled bed)", "-", r.packing.voidage);
      add("area fraction (settled bed)", "-", r.packing.area_fraction);
      add("coordination (settled bed)", "-", r.packing.coordination);
    }
    add("wall time", "s", r.wall_s);
  }
  return rows;
}

}  // namespace spa::analysis
