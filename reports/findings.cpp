#include "findings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "analysis/seed_statistics.hpp"
#include "analysis/vtk_particles.hpp"
#include "solver/constants.hpp"
#include "solver/drag/drag_model.hpp"
#include "solver/params.hpp"
#include "studies/scenario.hpp"
#include "studies/settings.hpp"
#include "verdicts.hpp"

namespace spa::reports {

using analysis::t_quantile_975;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "0.77 ± 0.05": the mean in `format`, the half-width in `half_format` (none for one seed).
std::string cell(const SeedMean& v, const char* format, const char* half_format) {
  if (!std::isfinite(v.mean)) return "n/a";
  char buf[96];
  std::snprintf(buf, sizeof buf, format, v.mean);
  std::string out = buf;
  if (std::isfinite(v.half95)) {
    std::snprintf(buf, sizeof buf, half_format, v.half95);
    out += std::string(" ± ") + buf;
  }
  return out;
}

const drag::DragModel& drag_law(const analysis::RunAnalysis& r) {
  return drag::find_drag_model(recorded_inputs(r).text("coupling.drag"));
}

double tau_over_tg(const analysis::RunAnalysis& r) {
  if (!(r.packing.voidage > 0.0)) return kNaN;
  const drag::DragModel& law = drag_law(r);
  const double tau = drag::relaxation_time(law, r.packing.voidage, r.d, r.rho_p, r.mu_f, r.rho_f);
  return tau / std::sqrt(r.m * r.d / kGravity);
}

// Below this share of Ergun's inertial term in β at u_mf, a bed at rest reads a line.
constexpr double kViscousShare = 0.05;

std::optional<analysis::FixedBedLine> static_line(const analysis::RunAnalysis& r) {
  if (!r.umf || !(r.packing.voidage > 0.0)) return std::nullopt;
  const drag::DragModel& law = drag_law(r);
  drag::DragInput in{.eps = r.packing.voidage, .d_p = r.d, .mu_f = r.mu_f, .rho_f = r.rho_f, .slip = 0.0};
  const double beta_0 = law.beta(in);
  in.slip = r.umf->u_mf / r.packing.voidage;  // interstitial, at the superficial u_mf
  if (law.beta(in) > (1.0 + kViscousShare) * beta_0) return std::nullopt;
  try {
    return analysis::fixed_bed_line(r.defluidization, 0.5 * r.umf->u_mf);
  } catch (const ParameterError&) {
    return std::nullopt;
  }
}

// The time the inlet starts to fall for good: the last sample at the run's largest u0.
double hold_end(const analysis::RunAnalysis& r) {
  double t = r.t.front();
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.u0[k] >= r.u0_max) t = r.t[k];
  return t;
}

// u0 at time t, linear between the series' samples.
double inlet_at(const analysis::RunAnalysis& r, double t) {
  const auto k = static_cast<std::size_t>(std::lower_bound(r.t.begin(), r.t.end(), t) - r.t.begin());
  if (k == 0) return r.u0.front();
  if (k == r.t.size()) return r.u0.back();
  const double w = (t - r.t[k - 1]) / (r.t[k] - r.t[k - 1]);
  return r.u0[k - 1] + w * (r.u0[k] - r.u0[k - 1]);
}

// The snapshots the bulk on the way down reads, each with its row's key: on a ramp every
// one from the end of the hold on, by its time in ms; in steps the last one of each hold's
// steady part (the bed settled at that u0), by -u0 in µm/s.
std::vector<std::pair<long, const analysis::Snapshot*>> collapse_snapshots(const analysis::RunAnalysis& r) {
  std::vector<std::pair<long, const analysis::Snapshot*>> out;
  if (r.holds.empty()) {
    const double t_fall = hold_end(r);
    for (const analysis::Snapshot& snap : r.particle_snapshots)
      if (snap.t >= t_fall) out.emplace_back(std::lround(snap.t * 1e3), &snap);
    return out;
  }
  for (const analysis::Hold& h : r.holds) {
    const analysis::Snapshot* last = nullptr;
    for (const analysis::Snapshot& snap : r.particle_snapshots)
      if (snap.t >= h.t_steady && snap.t <= h.t_end) last = &snap;
    if (last) out.emplace_back(-std::lround(h.u0 * 1e6), last);
  }
  return out;
}

}  // namespace

studies::Settings recorded_inputs(const analysis::RunAnalysis& r) {
  studies::Settings s(studies::scenario_schema());
  s.load_text(r.inputs, r.dir + "/meta.json inputs");
  return s;
}

int gas_cells_across(const analysis::RunAnalysis& r) {
  return studies::make_run_setup(recorded_inputs(r), SpaScaling{.m = r.m}, static_cast<std::uint64_t>(r.seed), r.m).gas.nx;
}

double coupling_bandwidth(const analysis::RunAnalysis& r) { return recorded_inputs(r).real("coupling.bandwidth"); }

std::string percent(const SeedMean& v) {
  const SeedMean p{100.0 * v.mean, 100.0 * v.half95, 100.0 * v.sd, v.n};
  return std::isfinite(p.mean) ? cell(p, "%+.1f", "%.1f") + "%" : "n/a";
}

SeedMean seed_mean(const std::vector<double>& values) {
  std::vector<double> x;
  for (double v : values)
    if (std::isfinite(v)) x.push_back(v);
  SeedMean s{kNaN, kNaN, kNaN, static_cast<int>(x.size())};
  if (x.empty()) return s;
  const double n = static_cast<double>(x.size());
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  if (x.size() < 2) return s;
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (n - 1.0));
  s.half95 = t_quantile_975(static_cast<int>(x.size()) - 1) * s.sd / std::sqrt(n);
  return s;
}

std::vector<UmfFinding> umf_findings(const analysis::Study& study) {
  std::vector<UmfFinding> rows;
  for (const std::string& scenario : study.scenarios())
    for (int m : kPaperMagnifications) {
      UmfFinding f;
      f.scenario = scenario;
      f.m = m;
      std::vector<double> fit, weight, slope, intercept, over_law, err_fit, err_weight, eps_0, eps_mf, eps_half, eps_end, psi6, six, tau;
      const auto u = [](const std::optional<analysis::UmfFit>& x) { return x ? x->u_mf : kNaN; };
      bool has_branch = false;
      for (int seed : study.seeds_of(scenario, m)) {
        const analysis::RunAnalysis* r = study.find(scenario, m, seed);
        if (!r) continue;
        has_branch = has_branch || !r->defluidization.empty();
        ++f.seeds;
        f.W_over_d = r->bed_width / (m * r->d);
        f.gas_cells = gas_cells_across(*r);
        f.bandwidth = coupling_bandwidth(*r);
        f.mobility_rate = recorded_inputs(*r).real("mobility.rate");
        f.mobility_noise = recorded_inputs(*r).real("mobility.noise");
        fit.push_back(u(r->umf));
        weight.push_back(u(r->umf_weight_line));
        const std::optional<analysis::FixedBedLine> line = static_line(*r);
        slope.push_back(line ? line->slope : kNaN);
        intercept.push_back(line ? line->intercept : kNaN);
        over_law.push_back(r->fixed_bed_over_law);
        eps_0.push_back(r->packing.voidage > 0.0 ? r->packing.voidage : kNaN);
        eps_mf.push_back(r->eps_mf);
        eps_half.push_back(r->eps_half);
        eps_end.push_back(r->eps_end);
        psi6.push_back(r->psi6_end);
        six.push_back(r->six_end);
        tau.push_back(tau_over_tg(*r));
        const analysis::RunAnalysis* ref = m == 1 ? nullptr : study.find(scenario, 1, seed);
        err_fit.push_back(ref ? (u(r->umf) - u(ref->umf)) / u(ref->umf) : kNaN);
        err_weight.push_back(ref ? (u(r->umf_weight_line) - u(ref->umf_weight_line)) / u(ref->umf_weight_line) : kNaN);
      }
      if (f.seeds == 0 || !has_branch) continue;
      f.umf_fit = seed_mean(fit);
      f.umf_weight = seed_mean(weight);
      f.static_slope = seed_mean(slope);
      f.static_intercept = seed_mean(intercept);
      f.fixed_bed_over_law = seed_mean(over_law);
      f.error_fit = seed_mean(err_fit);
      f.error_weight = seed_mean(err_weight);
      f.eps_0 = seed_mean(eps_0);
      f.eps_mf = seed_mean(eps_mf);
      f.eps_half = seed_mean(eps_half);
      f.eps_end = seed_mean(eps_end);
      f.psi6_end = seed_mean(psi6);
      f.six_end = seed_mean(six);
      f.tau_over_tg = seed_mean(tau);
      rows.push_back(f);
    }
  return rows;
}

std::vector<CollapsePoint> collapse_findings(const analysis::Study& study) {
  constexpr std::size_t n_m = std::size(kPaperMagnifications);
  std::vector<CollapsePoint> rows;
  for (const std::string& scenario : study.scenarios()) {
    struct Seeds {
      double u0 = 0.0;
      std::vector<std::vector<double>> eps = std::vector<std::vector<double>>(n_m);
      std::vector<std::vector<double>> Z = std::vector<std::vector<double>>(n_m);
      std::vector<std::vector<double>> v_over_d = std::vector<std::vector<double>>(n_m);
      std::vector<std::vector<double>> v_prime = std::vector<std::vector<double>>(n_m);
    };
    // A ramp's rows by the snapshot's time in ms (the same u0 in every run); a stepped run's
    // by its hold's u0 in µm/s, negated so the rows run down the steps, since its holds end
    // at other times at every m.
    std::map<long, Seeds> at;
    for (std::size_t j = 0; j < n_m; ++j)
      for (int seed : study.seeds_of(scenario, kPaperMagnifications[j])) {
        const analysis::RunAnalysis* r = study.find(scenario, kPaperMagnifications[j], seed);
        if (!r || r->defluidization.empty()) continue;
        for (const auto& [key, snap] : collapse_snapshots(*r)) {
          Seeds& point = at[key];
          point.u0 = r->holds.empty() ? inlet_at(*r, snap->t) : -1e-6 * static_cast<double>(key);
          const analysis::Bulk bulk =
              analysis::measure_bulk(analysis::read_particles_vtk(snap->file), r->bed_width, window_diameter(r->d));
          point.eps[j].push_back(bulk.voidage);
          point.Z[j].push_back(bulk.coordination);
          point.v_over_d[j].push_back(bulk.v_over_d);
          point.v_prime[j].push_back(bulk.v_prime);
        }
      }
    for (const auto& [key, point] : at) {
      const double t = key < 0 ? kNaN : 1e-3 * static_cast<double>(key);
      CollapsePoint p{scenario, t, point.u0, {}, {}, {}, {}};
      for (const std::vector<double>& eps : point.eps) p.eps.push_back(seed_mean(eps));
      for (const std::vector<double>& Z : point.Z) p.Z.push_back(seed_mean(Z));
      for (const std::vector<double>& v : point.v_over_d) p.v_over_d.push_back(seed_mean(v));
      for (const std::vector<double>& v : point.v_prime) p.v_prime.push_back(seed_mean(v));
      rows.push_back(p);
    }
  }
  return rows;
}

std::string collapse_markdown(const analysis::Study& study, const std::vector<CollapsePoint>& rows) {
  std::ostringstream s;
  s << "### " << study.dir << ": the bulk on the way down\n\n"
    << "Bulk voidage, contacts per particle (Z), the particles' velocity fluctuation over d' (v'/d', 1/s: its own diameters a particle moves per second; "
       "m times smaller by construction at one fluctuation in m/s) and about the local mean in mm/s (v': cells 12 d wide, the same at every m) in "
       "eps_0's window at each particle snapshot from the end of the hold on (a stepped run: the last snapshot of each "
       "hold's steady half, t = hold); means over the seeds ± the half-width of their 95% interval.\n\n| scenario | t (s) | u0 (m/s) |";
  for (int m : kPaperMagnifications) s << " eps m = " << m << " |";
  for (int m : kPaperMagnifications) s << " Z m = " << m << " |";
  for (int m : kPaperMagnifications) s << " v'/d' m = " << m << " |";
  for (int m : kPaperMagnifications) s << " v' (mm/s) m = " << m << " |";
  s << "\n|---|---|---|";
  for (std::size_t j = 0; j < 4 * std::size(kPaperMagnifications); ++j) s << "---|";
  s << "\n";
  for (const CollapsePoint& p : rows) {
    char head[96];
    if (std::isnan(p.t))
      std::snprintf(head, sizeof head, "| %s | hold | %.5g |", p.scenario.c_str(), p.u0);
    else
      std::snprintf(head, sizeof head, "| %s | %.2f | %.4f |", p.scenario.c_str(), p.t, p.u0);
    s << head;
    for (const SeedMean& e : p.eps) s << " " << cell(e, "%.4f", "%.4f") << " |";
    for (const SeedMean& z : p.Z) s << " " << cell(z, "%.2f", "%.2f") << " |";
    for (const SeedMean& v : p.v_over_d) s << " " << cell(v, "%.3g", "%.2g") << " |";
    for (const SeedMean& v : p.v_prime) s << " " << cell({1e3 * v.mean, 1e3 * v.half95, 1e3 * v.sd, v.n}, "%.3g", "%.2g") << " |";
    s << "\n";
  }
  return s.str();
}

std::string umf_findings_markdown(const analysis::Study& study, const std::vector<UmfFinding>& rows) {
  std::ostringstream s;
  s << "### " << study.dir << " (preset " << study.record.preset << ", revision " << study.record.revision << ")\n\n"
    << "Means over the seeds ± the half-width of their 95% interval; errors against the same seed's m = 1.\n\n"
    << "| scenario | m | seeds | W/d' | gas cells across | bandwidth (mm) | u_mf fit (m/s) | SPA error (fit) | u_mf weight line (m/s) "
       "| SPA error (weight line) | sd over seeds (fit / weight line, m/s) | static slope (Pa s/m) | static intercept (Pa) | fixed-bed slope / drag law's | eps_0 | eps_mf | eps at u_mf/2 | eps_end "
       "| psi6_end | six neighbours (end) | tau/t_g' | mobility rate (1/s) | mobility noise (mm/s) |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const UmfFinding& f : rows) {
    char sd[64];
    std::snprintf(sd, sizeof sd, "%.3g / %.3g", f.umf_fit.sd, f.umf_weight.sd);
    s << "| " << f.scenario << " | " << f.m << " | " << f.seeds << " | " << static_cast<int>(std::lround(f.W_over_d))
      << " | " << f.gas_cells << " | " << f.bandwidth * 1e3 << " | " << cell(f.umf_fit, "%.4g", "%.4g") << " | " << (f.m == 1 ? "-" : percent(f.error_fit))
      << " | " << cell(f.umf_weight, "%.4g", "%.4g") << " | " << (f.m == 1 ? "-" : percent(f.error_weight)) << " | "
      << (f.seeds > 1 ? sd : "-") << " | " << cell(f.static_slope, "%.0f", "%.0f") << " | "
      << cell(f.static_intercept, "%.2f", "%.2f") << " | " << cell(f.fixed_bed_over_law, "%.3g", "%.2g") << " | "
      << cell(f.eps_0, "%.4f", "%.4f")
      << " | " << cell(f.eps_mf, "%.3f", "%.3f") << " | " << cell(f.eps_half, "%.3f", "%.3f") << " | "
      << cell(f.eps_end, "%.4f", "%.4f") << " | " << cell(f.psi6_end, "%.3f", "%.3f") << " | "
      << cell(f.six_end, "%.3f", "%.3f") << " | "
      << cell(f.tau_over_tg, "%.2f", "%.2f") << " | " << f.mobility_rate << " | " << 1e3 * f.mobility_noise << " |\n";
  }
  return s.str();
}

}  // namespace spa::reports
