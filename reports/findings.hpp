#pragma once
// The u_mf findings of a results folder, the table studies/findings.md is made of: for each
// scenario with a defluidization branch and each m of the ladder, over the seeds, u_mf by
// both estimators (analysis/umf.hpp: the fitted plateau and the weight line), SPA's error
// against the same seed's m = 1 with its 95% interval, the packing (eps_0 of the poured bed,
// eps_mf and eps at u_mf/2 from the bed height at the original's u_mf and half of it, the
// same u0 for every m, eps_end of the defluidized bed's bulk), the static
// bed's line below u_mf, the drag relaxation time over the representative's free-fall time, and
// what sets the harness's resolution: W/d', gas cells across and the coupling's bandwidth.
// `spa-validate findings DIR...` prints it; comparing the tables of results folders that
// differ in one confounder (mesh, width, spring, bridge gap) shows what that one does.

#include <string>
#include <vector>

#include "analysis/study.hpp"
#include "studies/settings.hpp"

namespace spa::reports {

// A mean over the seeds with the half-width of its 95% interval (Student t; NaN for one
// seed) and the seeds' standard deviation; NaN mean: no seed measured it.
struct SeedMean {
  double mean, half95, sd;
  int n;
};
SeedMean seed_mean(const std::vector<double>& values);
// "+10.0 ± 5.0%" (no interval for one seed; "n/a" when no seed measured it).
std::string percent(const SeedMean& v);

// Gas cells across the width, as the run set it up from its recorded inputs.
// The inputs a run recorded (meta.json), read against today's scenario schema (keys it
// did not record take their defaults). Throws ParameterError for text the schema refuses.
studies::Settings recorded_inputs(const analysis::RunAnalysis& r);

int gas_cells_across(const analysis::RunAnalysis& r);
// The coupling's averaging length the run recorded, m (0: the gas cell; also a run recorded
// before the bandwidth existed).
double coupling_bandwidth(const analysis::RunAnalysis& r);

struct UmfFinding {
  std::string scenario;
  int m = 1;
  int seeds = 0;            // runs of this scenario and m
  double W_over_d = 0.0;    // bed width over d'
  int gas_cells = 0;        // across the width
  double bandwidth = 0.0;   // the coupling's averaging length, m
  double mobility_rate = 0.0;  // the mobility experiment's rate (mobility.rate), 1/s; 0: off
  double mobility_noise = 0.0;  // its kicks' target fluctuation (mobility.noise), m/s; 0: none
  SeedMean umf_fit, umf_weight;  // m/s
  // The static bed's line below u_mf / 2 (analysis/umf.hpp fixed_bed_line), where the drag
  // law is viscous at u_mf: its slope is the defluidized bed's permeability (Pa s/m), its
  // intercept the gas a compacting bed pushes out (Pa). NaN for an inertial bed.
  SeedMean static_slope, static_intercept;
  // The fit's fixed-bed slope at u_mf over the drag law's for the poured bed at rest
  // (analysis::RunAnalysis::fixed_bed_over_law), -.
  SeedMean fixed_bed_over_law;
  SeedMean error_fit, error_weight;  // (u_mf(m) − u_mf(1)) / u_mf(1), same seed; none at m = 1
  SeedMean eps_0, eps_mf, eps_half, eps_end;  // eps_mf, eps_half at the original's u_mf and half of it
  SeedMean psi6_end, six_end;  // the defluidized bulk's hexagonal order (analysis::Bulk::psi6)
  // The drag relaxation time in the poured bed (at eps_0, the run's drag law) over the
  // representative's free-fall time sqrt(d'/g): SPA keeps the first, not the second.
  SeedMean tau_over_tg;
};
std::vector<UmfFinding> umf_findings(const analysis::Study& study);

// A Markdown table of the findings under a heading naming the folder.
std::string umf_findings_markdown(const analysis::Study& study, const std::vector<UmfFinding>& rows);

// The defluidizing bed's bulk (analysis/vtk_particles.hpp measure_bulk, eps_0's window:
// voidage, contacts per particle, v'/d') at every particle snapshot from the end of the
// hold on, over the seeds, per m:
// when on the way down the packings of the m part, and whether a bed still settles at
// u0 = 0. The fit reads u_mf from a bed that is still collapsing, so eps_end alone cannot
// say when the packing it shows was made.
struct CollapsePoint {
  std::string scenario;
  double t = 0.0;             // s, the snapshot's, the same in every run to 1 ms; NaN for a hold
  double u0 = 0.0;            // m/s, the inlet then (a stepped run's: the hold's)
  std::vector<SeedMean> eps;  // one per m of kPaperMagnifications
  std::vector<SeedMean> Z;         // contacts per particle in that window, one per m
  std::vector<SeedMean> v_over_d;  // velocity fluctuation over d' (1/s), one per m
  std::vector<SeedMean> v_prime;   // velocity fluctuation about the local mean (m/s), one per m
};
std::vector<CollapsePoint> collapse_findings(const analysis::Study& study);
std::string collapse_markdown(const analysis::Study& study, const std::vector<CollapsePoint>& rows);

}  // namespace spa::reports
