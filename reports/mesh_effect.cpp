#include "mesh_effect.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/metrics.hpp"
#include "markup.hpp"
#include "solver/params.hpp"

namespace spa::reports {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double u_mf(const analysis::RunAnalysis& r) { return r.umf ? r.umf->u_mf : kNaN; }

// The study's SPA metric `name` at m over its seeds (the verdicts' numbers, analysis/study.hpp).
SeedMean spa_metric(const std::vector<analysis::MetricRow>& metrics, const std::string& scenario, int m,
                    const std::string& name) {
  std::vector<double> values;
  for (const analysis::MetricRow& row : metrics)
    if (row.scenario == scenario && row.m == m && row.name == name) values.push_back(row.value);
  return seed_mean(values);
}

}  // namespace

std::vector<MeshEffect> mesh_effects(const analysis::Study& study, const analysis::Study& mesh_study) {
  const std::vector<analysis::MetricRow> metrics = analysis::study_metrics(study);
  std::vector<MeshEffect> rows;
  for (const std::string& scenario : study.scenarios()) {
    std::vector<double> d_umf, d_HL;
    int cells_common = 0, cells_fine = 0;
    bool has_branch = false;  // the scenario measures u_mf at all
    for (int seed : mesh_study.seeds_of(scenario, 1)) {
      const analysis::RunAnalysis *common = study.find(scenario, 1, seed), *fine = mesh_study.find(scenario, 1, seed);
      if (!common || !fine) continue;
      has_branch = has_branch || !common->defluidization.empty();
      cells_common = gas_cells_across(*common);
      cells_fine = gas_cells_across(*fine);
      if (cells_fine == cells_common)
        throw ParameterError(mesh_study.dir + " ran " + scenario + " on the mesh of " + study.dir + " (" +
                             std::to_string(cells_common) + " gas cells across): it measures no mesh effect");
      d_umf.push_back(std::isfinite(u_mf(*fine) / u_mf(*common)) ? analysis::relative_error(u_mf(*fine), u_mf(*common)) : kNaN);
      d_HL.push_back(analysis::mean_relative_error(fine->t, fine->H_L, common->t, common->H_L));
    }
    if (d_HL.empty()) continue;
    if (has_branch)
      rows.push_back({scenario, "u_mf", cells_common, cells_fine, seed_mean(d_umf),
                      spa_metric(metrics, scenario, 3, "u_mf error vs m=1"), spa_metric(metrics, scenario, 6, "u_mf error vs m=1")});
    rows.push_back({scenario, "H_L", cells_common, cells_fine, seed_mean(d_HL),
                    spa_metric(metrics, scenario, 3, "H_L error vs m=1"), spa_metric(metrics, scenario, 6, "H_L error vs m=1")});
  }
  if (rows.empty())
    throw ParameterError(mesh_study.dir + " holds no m = 1 run of a scenario and seed that " + study.dir +
                         " ran: no mesh effect to show");
  return rows;
}

std::string mesh_effect_html(const analysis::Study& mesh_study, const std::vector<MeshEffect>& rows) {
  std::ostringstream h;
  h << "<h2 id=\"mesh\">Mesh effect beside the SPA effect</h2>\n<p>The original bed (m = 1) on the finer gas mesh of "
    << escape_markup(mesh_study.dir) << " against the common mesh, next to SPA's error at m = 3 and 6 on the common mesh "
    << "(as the paper's Fig 4 sets the original bed on a finer mesh beside its SPA beds). u_mf: relative difference; "
       "H_L: mean |relative difference| over time, which has no sign. Means over the seeds ± 95% interval. An SPA error no larger than the "
       "mesh effect is below what the common mesh resolves.</p>\n<table><tr><th>scenario</th><th>quantity</th>"
       "<th>gas cells across (common → fine)</th><th>mesh effect at m = 1</th><th>SPA at m = 3</th><th>SPA at m = 6</th></tr>\n";
  for (const MeshEffect& r : rows)
    h << "<tr><td>" << escape_markup(r.scenario) << "</td><td>" << r.quantity << "</td><td>" << r.cells_common << " → "
      << r.cells_fine << "</td><td>" << percent(r.mesh) << "</td><td>" << percent(r.spa_m3) << "</td><td>"
      << percent(r.spa_m6) << "</td></tr>\n";
  h << "</table>\n";
  return h.str();
}

}  // namespace spa::reports
