#include "report.hpp"

#include <algorithm>
#include <chrono>
#include <tuple>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "reports/findings.hpp"
#include "reports/history.hpp"
#include "reports/markup.hpp"
#include "reports/mesh_effect.hpp"
#include "reports/quantities.hpp"
#include "reports/sensitivity.hpp"
#include "solver/params.hpp"
#include "studies/plan.hpp"
#include "studies/scenario.hpp"
#include "studies/settings.hpp"
#include "solver/io/atomic_file.hpp"
#include "analysis/run_record.hpp"

namespace spa::reports {

namespace fs = std::filesystem;

namespace {


std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; margin: 2em; max-width: 1400px; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eee; }
.PASS { background: #d9f2d9; } .FAIL { background: #f7d4d4; }
.INCONCLUSIVE { background: #fbeec9; } .NOT-RUN { background: #eeeeee; color: #666; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
pre { background: #f6f6f6; padding: 0.5em; font-size: 0.8em; overflow-x: auto; }
.stamp td:first-child { font-weight: bold; }
.grid { font-size: 0.8em; } .grid td, .grid th { padding: 0.1em 0.4em; white-space: nowrap; }
.grid th { font-weight: normal; text-align: left; } .grid details[open] { white-space: normal; max-width: 40em; }
.grid tr > th:first-child { white-space: normal; min-width: 16em; max-width: 24em; }
.grid td.none { background: #fff; } summary { cursor: pointer; }
td.change { min-width: 22em; } td.arm { white-space: nowrap; }
</style>
)";

// The models the runs used, from their recorded inputs; for the wet runs also the gap their
// bridges saw (solver/spa/scaling.hpp's BridgeGap), which the paper leaves open.
std::string models_of(const analysis::Study& st) {
  std::set<std::string> drag, cohesion, gap, walls, pairs, mobility;
  for (const analysis::RunAnalysis& r : st.runs) {
    studies::Settings in(studies::scenario_schema());
    try {
      in = recorded_inputs(r);
    } catch (const ParameterError&) {  // a record today's schema refuses: its models are not stated
      continue;
    }
    drag.insert(in.text("coupling.drag"));
    const std::string model = in.text("cohesion.model");
    cohesion.insert(model);
    if (model != "none") {
      gap.insert(in.text("cohesion.gap"));
      walls.insert(in.text("cohesion.walls"));
      pairs.insert(in.text("cohesion.pair_bridges"));
    }
    // The mobility experiment, where a run has it on (issue 28 §5).
    if (in.real("mobility.rate") != 0.0) {
      char m[96];
      std::snprintf(m, sizeof m, "rate %g 1/s, noise %g m/s, from %g s", in.real("mobility.rate"), in.real("mobility.noise"),
                    in.real("mobility.from"));
      mobility.insert(m);
    }
  }
  const auto list = [](const std::set<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += n + " ";
    return out;
  };
  return "drag: " + list(drag) + "; cohesion: " + list(cohesion) +
         (gap.empty() ? "" : "; liquid-bridge gap: " + list(gap)) + (walls.empty() ? "" : "; walls: " + list(walls)) +
         (pairs.empty() ? "" : "; pair bridges: " + list(pairs)) + (mobility.empty() ? "" : "; mobility: " + list(mobility));
}

// Particle-steps of each run of the study's matrix (studies/plan.hpp), by run folder;
// empty when the matrix is unknown.
std::map<std::string, double> particle_steps(const analysis::Study& st) {
  std::map<std::string, double> out;
  try {
    for (const studies::PlannedRun& p : studies::plan_matrix(studies::matrix_of_study(st.dir, st.record), 1).runs)
      out[p.outline.id.path()] = p.particle_steps;
  } catch (const ParameterError&) {
  }
  return out;
}

// One line per run: what its bed and mesh were, and what it cost.
std::string run_line(const analysis::RunAnalysis& r, double particle_steps) {
  const auto num = [](double v, const char* fmt) {
    if (!std::isfinite(v) || v <= 0.0) return std::string("n/a");
    char b[32];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  std::string cells = "n/a";
  try {
    cells = std::to_string(gas_cells_across(r));
  } catch (const ParameterError&) {  // inputs that do not make a run (hand-made studies): no mesh to state
  }
  return r.scenario + ", m = " + std::to_string(r.m) + ", seed " + std::to_string(r.seed) + ": " +
         std::to_string(r.particles) + " particles; φ " + num(r.packing.area_fraction, "%.4f") +
         (analysis::packing_flag(r).empty() ? "" : " (above the hexagonal limit: not measured, see the top)") + ", ε_0 " +
         num(r.packing.voidage, "%.4f") + ", ε_mf " + num(r.eps_mf, "%.4f") + "; W/d' " +
         num(r.bed_width / (r.m * r.d), "%.0f") + "; " + cells + " gas cells across; " +
         num(r.wall_s, "%.0f") + " s on " + std::to_string(r.threads) + " thread(s), " +
         num(particle_steps / r.wall_s, "%.3g") + " particle-steps/s; build " + r.build;
}

std::string verdict_rows(const std::vector<Verdict>& verdicts, const std::set<std::string>& plot_ids) {
  std::ostringstream h;
  for (const Verdict& v : verdicts) {
    std::string measured = value_text(v);
    if (std::isfinite(v.ci_low)) {
      measured += std::string(" (95%: ").append(format_value(v.ci_low, "-"));
      measured += std::string(" to ").append(format_value(v.ci_high, "-")).append(")");
    }
    if (v.seeds.size() > 1) measured += ", seeds " + analysis::seeds_text(v.seeds) + (v.across_seeds ? " pooled" : "");
    const std::string status = status_name(v.status);
    h << "<tr class=\"" << status << "\"><td><b>" << status << "</b></td><td>" << escape_markup(v.band.id)
      << "</td><td>" << escape_markup(v.band.scenario) << "</td><td>" << (v.control() ? std::string(mode_name(v.arm)) + " " : "") << v.m << "</td><td>"
      << escape_markup(v.band.quantity) << (v.band.eps_bcl ? " at ε<sub>bcl</sub> = " : "")
      << (v.band.eps_bcl ? format_value(*v.band.eps_bcl, "-") : "")
      << "</td><td>" << escape_markup(measured) << "</td><td>" << escape_markup(v.band.describe())
      << (v.band.units == "-" ? "" : " ") << (v.band.units == "-" ? "" : escape_markup(v.band.units)) << "</td><td>"
      << escape_markup(v.band.paper)
      << "</td><td>" << escape_markup(v.band.source) << "</td><td>"
      << (v.note.empty() ? "" : "<details><summary>note</summary>" + escape_markup(v.note) + "</details>") << "</td><td>"
      << (plot_ids.count(v.plot) ? "<a href=\"#" : "") << (plot_ids.count(v.plot) ? v.plot + "\">plot</a>" : "")
      << "</td></tr>\n";
  }
  return h.str();
}

// What would decide an INCONCLUSIVE interval, in its cell: " · ~8 seeds decide".
std::string decide_text(const Verdict& v) {
  if (v.status != Status::inconclusive || v.seeds_to_decide == 0) return "";
  return v.seeds_to_decide > 0 ? " <small>· ~" + std::to_string(v.seeds_to_decide) + " seeds decide</small>"
                               : " <small>· no seeds decide</small>";
}

// A verdict's place in the summary grid (the tests find a verdict's cell by it).
std::string cell_id(const Verdict& v) {
  std::string arm = arm_label(v);
  std::replace(arm.begin(), arm.end(), ' ', '_');
  return "cell-" + v.band.id + "-" + arm;
}

// The matrix at a glance, the page's first screen: a row per band, a column per arm and m
// (SPA's first, then each control's). A cell is the verdict and its value, the value links
// to the band's plot and the note opens with a click; the band's own words open from its name.
std::string summary_grid(const std::vector<Verdict>& verdicts, const std::set<std::string>& plot_ids) {
  std::vector<const Band*> bands;  // in the verdicts' order
  std::set<std::tuple<bool, std::string, int>> columns;  // (control, arm, m)
  std::map<std::pair<std::string, std::tuple<bool, std::string, int>>, const Verdict*> cells;
  for (const Verdict& v : verdicts) {
    if (std::none_of(bands.begin(), bands.end(), [&](const Band* b) { return b->id == v.band.id; })) bands.push_back(&v.band);
    const auto column = std::make_tuple(v.control(), std::string(mode_name(v.arm)), v.m);
    columns.insert(column);
    cells[{v.band.id, column}] = &v;
  }
  std::ostringstream h;
  h << "<table class=\"grid\" id=\"grid\"><tr><th>band</th>";
  for (const auto& [control, arm, m] : columns) h << "<th>" << (control ? escape_markup(arm) + " " : "") << "m = " << m << "</th>";
  h << "</tr>\n";
  for (const Band* band : bands) {
    const Band& b = *band;
    // The band in words first (what is measured, where); its id on hover and when opened.
    const std::string words = b.scenario + ": " + std::string(find_quantity(b.quantity).description) +
                              (b.eps_bcl ? " at ε_bcl = " + format_value(*b.eps_bcl, "-") : "");
    h << "<tr><th title=\"" << escape_markup(b.id) << "\"><details><summary>" << escape_markup(words) << "</summary>"
      << escape_markup(b.id) << ": " << escape_markup(b.quantity) << "; band " << escape_markup(b.describe())
      << (b.units == "-" ? "" : " " + escape_markup(b.units)) << "; paper: " << escape_markup(b.paper) << " ("
      << escape_markup(b.source) << ")</details></th>";
    for (const auto& column : columns) {
      const auto it = cells.find({b.id, column});
      if (it == cells.end()) {
        h << "<td class=\"none\"></td>";
        continue;
      }
      const Verdict& v = *it->second;
      const std::string status = status_name(v.status), value = escape_markup(value_text(v));
      h << "<td class=\"" << status << "\" id=\"" << escape_markup(cell_id(v)) << "\"><details><summary><b>" << status
        << "</b> " << (plot_ids.count(v.plot) ? "<a href=\"#" + escape_markup(v.plot) + "\">" + value + "</a>" : value)
        << decide_text(v) << "</summary>" << escape_markup(v.note.empty() ? "no note" : v.note) << "</details></td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

constexpr const char* kVerdictHeader =
    "<tr><th>verdict</th><th>band</th><th>scenario</th><th>m</th><th>quantity</th><th>ours</th><th>passes within</th>"
    "<th>paper</th><th>source</th><th>note</th><th></th></tr>\n";

// The negative control: every control verdict beside SPA's, with what the pair shows.
std::string control_section(const std::vector<Verdict>& verdicts, const std::set<std::string>& plot_ids) {
  const std::vector<SensitivityRow> rows = sensitivity(verdicts);
  if (rows.empty()) return "";
  std::map<Sensitivity, int> n;
  for (const SensitivityRow& r : rows) ++n[r.kind];
  std::vector<Verdict> controls;
  for (const Verdict& v : verdicts)
    if (v.control()) controls.push_back(v);
  std::ostringstream h;
  h << "<h2 id=\"controls\">Negative control: what the bands can detect</h2>\n<p>The naive coarse bed (big particles "
       "with their own physics, d' for everything) runs beside SPA at every m &gt; 1 and is judged by the same bands "
       "against the same m = 1. A band should fail it. These verdicts never change the exit status.</p>\n<p><b>"
    << n[Sensitivity::sensitive] << " sensitive</b> (fail the control, pass SPA), <b>" << n[Sensitivity::insensitive]
    << " INSENSITIVE</b> (pass both: cannot tell a good coarse graining from a bad one), " << n[Sensitivity::both_fail]
    << " fail both, " << n[Sensitivity::control_closer] << " pass the control and fail SPA, "
    << n[Sensitivity::undecided] << " undecided.</p>\n<table><tr><th>band</th><th>scenario</th><th>m</th><th>SPA</th>"
       "<th>SPA value</th><th>control</th><th>control value</th><th>what it shows</th></tr>\n";
  for (const SensitivityRow& r : rows)
    h << "<tr><td>" << escape_markup(r.spa->band.id) << "</td><td>" << escape_markup(r.spa->band.scenario) << "</td><td>"
      << r.spa->m << "</td><td class=\"" << status_name(r.spa->status) << "\">" << status_name(r.spa->status) << "</td><td>"
      << escape_markup(value_text(*r.spa)) << "</td><td class=\"" << status_name(r.control->status) << "\">"
      << escape_markup(arm_label(*r.control)) << ": " << status_name(r.control->status) << "</td><td>"
      << escape_markup(value_text(*r.control)) << "</td><td><b>" << sensitivity_name(r.kind) << "</b>: "
      << escape_markup(sensitivity_text(r.kind)) << "</td></tr>\n";
  h << "</table>\n<h3>Control verdicts</h3>\n<table>" << kVerdictHeader << verdict_rows(controls, plot_ids) << "</table>\n";
  return h.str();
}

// The plots with their captions; `verdicts`, when given, adds the bands each plot supports.
std::string figures(const std::vector<Plot>& plots, const std::string& plot_dir, const std::string& link_prefix,
                    const std::vector<Verdict>& verdicts = {}) {
  std::ostringstream h;
  for (const Plot& p : plots) {
    std::set<std::string> bands;
    for (const Verdict& v : verdicts)
      if (v.plot == p.id) bands.insert(v.band.id);
    h << "<figure id=\"" << escape_markup(p.id) << "\"><img alt=\"" << escape_markup(p.title)
      << "\" src=\"data:image/png;base64," << base64(read_bytes(fs::path(plot_dir) / p.png)) << "\"><figcaption><b>"
      << escape_markup(p.title) << "</b>. " << escape_markup(p.caption);
    if (!bands.empty()) {
      h << " Supports:";
      for (const std::string& b : bands) h << " <code>" << escape_markup(b) << "</code>";
      h << ".";
    }
    if (!p.svg.empty()) h << " <a href=\"" << escape_markup(link_prefix + p.svg) << "\">SVG</a>";
    h << "</figcaption></figure>\n";
  }
  return h.str();
}

// The verdicts of two sets paired by band, m and arm; a verdict one set lacks (say, a
// control arm only B ran) is paired with a NOT-RUN that says so.
std::pair<std::vector<Verdict>, std::vector<Verdict>> align(const std::vector<Verdict>& a, const std::vector<Verdict>& b) {
  auto same = [](const Verdict& x, const Verdict& y) { return x.band.id == y.band.id && x.m == y.m && x.arm == y.arm; };
  auto absent = [](const Verdict& x, const char* set) {
    Verdict v = judge(x.band, x.m, {});
    v.arm = x.arm;
    v.note = std::string("not in ") + set;
    return v;
  };
  std::vector<Verdict> out_a, out_b;
  for (const Verdict& x : a) {
    const auto y = std::find_if(b.begin(), b.end(), [&](const Verdict& v) { return same(x, v); });
    out_a.push_back(x);
    out_b.push_back(y == b.end() ? absent(x, "B") : *y);
  }
  for (const Verdict& y : b)
    if (std::none_of(a.begin(), a.end(), [&](const Verdict& v) { return same(v, y); }))
      out_a.push_back(absent(y, "A")), out_b.push_back(y);
  return {out_a, out_b};
}

}  // namespace

std::string mixed_builds_warning(const analysis::Study& st) {
  const std::vector<std::string> builds = st.builds();
  if (builds.size() < 2) return "";
  std::string names;
  for (const std::string& b : builds) {
    int n = 0;
    for (const std::vector<analysis::RunAnalysis>* set : {&st.runs, &st.other_runs})
      for (const analysis::RunAnalysis& r : *set) n += r.build == b;
    names += (names.empty() ? "" : ", ") + b + " (" + std::to_string(n) + (n == 1 ? " run)" : " runs)");
  }
  return "WARNING: this result set mixes " + std::to_string(builds.size()) + " builds: " + names +
         ". Its verdicts compare runs of different code; run `spa-validate all` with the same --out to rerun the "
         "stale ones with this build.";
}

std::string matrix_status_html(const analysis::Study& st) {
  studies::MatrixPlan plan;
  try {
    plan = studies::plan_matrix(studies::matrix_of_study(st.dir, st.record), 1);
  } catch (const ParameterError& e) {
    return "<p class=\"INCONCLUSIVE\" id=\"status\">The matrix of this folder is unknown (" + escape_markup(e.what()) + ").</p>\n";
  }
  std::ostringstream missing;
  int complete = 0;
  for (const studies::PlannedRun& p : plan.runs) {
    if (p.outline.state == studies::FolderState::complete) {
      ++complete;
      continue;
    }
    missing << "<br>" << escape_markup(p.outline.id.path() + ": " + studies::state_text(p.outline));
  }
  std::ostringstream h;
  h << "<p id=\"status\"" << (studies::all_finished(plan) ? "" : " class=\"INCONCLUSIVE\"") << ">Matrix (<code>spa-validate status "
    << escape_markup(st.dir) << "</code>): " << complete << " of " << plan.runs.size() << " runs complete for this build"
    << missing.str() << "</p>\n";
  return h.str();
}

std::string report_html(const analysis::Study& st, const std::vector<Verdict>& verdicts, const std::vector<Plot>& plots,
                        const std::vector<analysis::MetricRow>& metrics, const std::string& plot_dir,
                        const PageSections& sections) {
  std::map<Status, int> count;
  std::vector<Verdict> spa;
  for (const Verdict& v : verdicts)
    if (!v.control()) ++count[v.status], spa.push_back(v);
  std::set<std::string> ids;
  for (const Plot& p : plots) ids.insert(p.id);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>spa-validate report: " << escape_markup(st.record.preset)
    << "</title>\n" << kStyle << "</head><body>\n<h1>spa-validate: does SPA at m = 3 and 6 reproduce m = 1?</h1>\n";
  if (const std::string w = mixed_builds_warning(st); !w.empty())
    h << "<p class=\"FAIL\" id=\"mixed-builds\"><b>" << escape_markup(w) << "</b></p>\n";
  if (!sections.banner.empty()) h << "<p class=\"INCONCLUSIVE\" id=\"banner\"><b>" << escape_markup(sections.banner) << "</b></p>\n";
  h << "<p><b>" << count[Status::pass] << " PASS, " << count[Status::fail] << " FAIL, "
    << count[Status::inconclusive] << " INCONCLUSIVE, " << count[Status::not_run] << " NOT-RUN</b> of "
    << spa.size() << " verdicts (bands: reference/bands.ini; a verdict per band and m)"
    << (spa.size() < verdicts.size() ? "; the <a href=\"#controls\">negative control</a> in its own columns, never in the exit status" : "")
    << ". Click a verdict for its note, a value for its plot, a band for its words.</p>\n"
    << summary_grid(verdicts, ids) << sections.status;
  h << "<table class=\"stamp\">"
    << "<tr><td>results</td><td>" << escape_markup(fs::absolute(st.dir).string()) << "</td></tr>"
    << "<tr><td>preset</td><td>" << escape_markup(st.record.preset) << "</td></tr>"
    << "<tr><td>revision</td><td>" << escape_markup(st.record.revision) << "</td></tr>"
    << "<tr><td>build</td><td>" << escape_markup(st.record.build) << "</td></tr>"
    << "<tr><td>report written</td><td>" << analysis::now_iso() << "</td></tr>"
    << "<tr><td>runs</td><td>" << escape_markup(st.record.started) << (st.record.finished.empty() ? "" : " to " + escape_markup(st.record.finished))
    << "</td></tr><tr><td>host</td><td>" << escape_markup(st.record.host) << "</td></tr>"
    << "<tr><td>threads</td><td>" << st.record.threads << (st.record.jobs ? " (" + std::to_string(st.record.jobs) + " jobs)" : "")
    << "</td></tr><tr><td>seeds</td><td>" << analysis::seeds_text(st.record.seeds)
    << (st.record.control_seeds.empty() || st.record.controls.empty() ? "" : " (controls: " + analysis::seeds_text(st.record.control_seeds) + ")")
    << "</td></tr>"
    << "<tr><td>models</td><td>" << escape_markup(models_of(st)) << "</td></tr>";
  std::string sets;
  for (const std::string& s : st.record.sets) sets += s + " ";
  if (!sets.empty()) h << "<tr><td>--set</td><td>" << escape_markup(sets) << "</td></tr>";
  h << "</table>\n";
  std::string flags;
  for (const std::vector<analysis::RunAnalysis>* arm : {&st.runs, &st.other_runs})
    for (const analysis::RunAnalysis& r : *arm)
      if (const std::string f = analysis::packing_flag(r); !f.empty()) flags += escape_markup(r.id.path() + ": " + f) + "<br>";
  if (!flags.empty()) h << "<p class=\"INCONCLUSIVE\" id=\"packing-flags\">Settled beds whose packing is not measured: " << flags << "</p>\n";
  if (!st.failed.empty()) {
    h << "<p class=\"INCONCLUSIVE\">Runs the solver could not go on with (failed.json): ";
    for (const analysis::FailedRun& f : st.failed) h << escape_markup(f.dir + ": " + f.error) << "<br>";
    h << "</p>\n";
  }
  h << "<h2>Verdicts</h2>\n<table>" << kVerdictHeader << verdict_rows(spa, ids) << "</table>\n"
    << control_section(verdicts, ids) << sections.mesh;
  h << "<h2>Plots</h2>\n" << figures(plots, plot_dir, "plots/", verdicts);
  h << "<h2>Metrics</h2>\n<p>SPA metrics are against the same seed's m = 1 run; n/a: not measurable, +inf: not "
       "reached within the run.</p>\n<table><tr><th>scenario</th><th>m</th><th>seed</th><th>metric</th><th>value</th></tr>\n";
  for (const analysis::MetricRow& r : metrics)
    h << "<tr><td>" << escape_markup(r.scenario) << "</td><td>" << r.m << "</td><td>" << r.seed << "</td><td>"
      << escape_markup(r.name) << "</td><td>" << escape_markup(format_value(r.value, r.units)) << "</td></tr>\n";
  h << "</table>\n<h2>Runs and their inputs</h2>\n<p>Per run: the settled bed's area fraction φ and voidage ε_0, ε at "
       "u_mf on the way down (ε_mf), bed width over d', gas cells across, wall time and rate, build; click for its "
       "inputs.</p>\n";
  const std::map<std::string, double> steps = particle_steps(st);
  for (const analysis::RunAnalysis& r : st.runs) {
    const auto n = steps.find(r.id.path());
    h << "<details><summary>" << escape_markup(run_line(r, n == steps.end() ? NAN : n->second)) << "</summary><pre>"
      << escape_markup(r.inputs) << "</pre></details>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

ReportResult build_report(const ReportRequest& q) {
  const analysis::Study st = analysis::analyse_study(q.results_dir, q.preset);
  const std::vector<Band> bands = load_bands(q.bands_file.empty() ? default_bands_file() : q.bands_file);
  ReportResult out;
  out.verdicts = evaluate(bands, st);
  out.strict = q.strict || st.record.strict;
  out.exit_status = exit_status(out.verdicts, out.strict);
  out.mixed_builds = mixed_builds_warning(st);
  const fs::path dir = fs::path(q.results_dir) / "report", plot_dir = dir / "plots";
  fs::create_directories(plot_dir);
  // Verdicts first: a plot that cannot be drawn must not cost the nightly job its verdicts.
  out.verdicts_json = (dir / "verdicts.json").string();
  io::write_file_atomically(out.verdicts_json, verdicts_json(out.verdicts, st, out.strict));
  if (!q.junit_file.empty())
    io::write_file_atomically(q.junit_file, junit_xml(out.verdicts, "spa-validate " + st.record.preset, out.strict));
  PageSections sections{.status = matrix_status_html(st), .mesh = "", .banner = ""};
  try {
    sections.banner = studies::read_study_options(studies::preset_file(st.record.preset)).banner;
  } catch (const ParameterError&) {  // a preset this tree does not have: no banner to say
  }
  if (!q.mesh_dir.empty()) {
    const analysis::Study mesh = analysis::analyse_study(q.mesh_dir, q.preset);
    sections.mesh = mesh_effect_html(mesh, mesh_effects(st, mesh));
  }
  const std::vector<Plot> plots = draw_plots(st, plot_dir.string());
  out.html = (dir / "index.html").string();
  io::write_file_atomically(out.html, report_html(st, out.verdicts, plots, analysis::study_metrics(st), plot_dir.string(), sections));
  return out;
}

HistoryResult build_history(const std::vector<std::string>& dirs, const std::string& out_dir) {
  const std::vector<HistorySet> sets = load_history(dirs);
  const std::vector<Series> series = history_series(sets);
  const fs::path dir(out_dir), plot_dir = dir / "plots";
  const std::vector<Plot> plots = draw_history_plots(sets, series, plot_dir.string());
  std::set<std::string> ids;
  for (const Plot& p : plots) ids.insert(p.id);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>spa-validate history</title>\n" << kStyle
    << "</head><body>\n<h1>spa-validate: the verdicts over time</h1>\n<p>Each column is one result set, oldest first, "
       "as its own report judged it (report/verdicts.json). A regression is a cell that turns red and stays red; "
       "click a band for its trend.</p>\n<table><tr><th>set</th><th>finished (UTC)</th><th>revision</th><th>folder</th></tr>\n";
  for (std::size_t k = 0; k < sets.size(); ++k)
    h << "<tr><td>" << k + 1 << "</td><td>" << escape_markup(sets[k].when) << "</td><td>" << escape_markup(sets[k].revision)
      << "</td><td>" << escape_markup(sets[k].dir) << "</td></tr>\n";
  h << "</table>\n<table class=\"grid\" id=\"grid\"><tr><th>band</th><th>arm</th><th>band range</th>";
  for (const HistorySet& set : sets) h << "<th>" << escape_markup(set_label(set)) << "</th>";
  h << "</tr>\n";
  for (const Series& s : series) {
    const std::string plot = "history_" + s.band;
    h << "<tr><th>" << (ids.count(plot) ? "<a href=\"#" + escape_markup(plot) + "\">" + escape_markup(s.band) + "</a>" : escape_markup(s.band))
      << "</th><th>" << (s.arm == "spa" ? "" : escape_markup(s.arm) + " ") << "m = " << s.m << "</th><th>"
      << escape_markup(s.band_text) << "</th>";
    for (const RecordedVerdict* v : s.points) {
      if (!v) {
        h << "<td class=\"none\">absent</td>";
        continue;
      }
      h << "<td class=\"" << escape_markup(v->status) << "\"><b>" << escape_markup(v->status) << "</b> "
        << escape_markup((v->lower_bound ? "> " : "") + format_value(v->value, v->units)) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<h2>Trends</h2>\n" << figures(plots, plot_dir.string(), "plots/") << "</body></html>\n";
  HistoryResult out;
  out.html = (dir / "index.html").string();
  out.sets = sets.size();
  out.series = series.size();
  io::write_file_atomically(out.html, h.str());
  return out;
}

bool verdicts_differ(const Verdict& a, const Verdict& b) { return a.status != b.status || value_text(a) != value_text(b); }

CompareResult build_comparison(const CompareRequest& q) {
  const analysis::Study a = analysis::analyse_study(q.dir_a, q.preset), b = analysis::analyse_study(q.dir_b, q.preset);
  const std::vector<Band> bands = load_bands(q.bands_file.empty() ? default_bands_file() : q.bands_file);
  CompareResult out;
  std::tie(out.a, out.b) = align(evaluate(bands, a), evaluate(bands, b));
  out.metrics_a = analysis::study_metrics(a);
  out.metrics_b = analysis::study_metrics(b);
  const std::string name_a = fs::path(q.dir_a).lexically_normal().filename().string(),
                    name_b = fs::path(q.dir_b).lexically_normal().filename().string();
  // Beside the compared folders, not inside one: a results folder holds its own runs and report.
  const fs::path dir = q.out_dir.empty()
                           ? fs::absolute(q.dir_a).lexically_normal().parent_path() / ("compare_" + name_a + "_" + name_b)
                           : fs::path(q.out_dir);
  const std::size_t pairs = std::min(out.a.size(), out.b.size());
  for (std::size_t k = 0; k < pairs; ++k) out.differ += verdicts_differ(out.a[k], out.b[k]);
  out.bands = band_changes(out.a, out.b);
  out.metrics = metric_changes(out.metrics_a, out.metrics_b);
  out.exit_status = compare_exit_status(out.bands);
  int lost = 0, changed = 0;
  for (const BandChange& c : out.bands) lost += c.lost_pass, changed += c.value.change == Change::changed;
  const auto counts = [](const std::vector<Verdict>& v) {
    std::map<Status, int> n;
    for (const Verdict& x : v)
      if (!x.control()) ++n[x.status];
    return std::to_string(n[Status::pass]) + " PASS, " + std::to_string(n[Status::fail]) + " FAIL, " +
           std::to_string(n[Status::inconclusive]) + " INCONCLUSIVE, " + std::to_string(n[Status::not_run]) + " NOT-RUN";
  };
  const fs::path plot_dir = dir / "plots";
  fs::create_directories(plot_dir);
  const std::vector<Plot> plots = draw_comparison_plots(a, b, "A: " + name_a, "B: " + name_b, plot_dir.string());

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>spa-validate compare</title>\n" << kStyle
    << "</head><body>\n<h1>spa-validate: A against B</h1>\n<table class=\"stamp\"><tr><td>A</td><td>"
    << escape_markup(fs::absolute(q.dir_a).string()) << " (preset " << escape_markup(a.record.preset) << ", " << escape_markup(models_of(a))
    << ", revision " << escape_markup(a.record.revision) << ")</td></tr><tr><td>B</td><td>" << escape_markup(fs::absolute(q.dir_b).string())
    << " (preset " << escape_markup(b.record.preset) << ", " << escape_markup(models_of(b)) << ", revision " << escape_markup(b.record.revision)
    << ")</td></tr><tr><td>written</td><td>" << analysis::now_iso() << "</td></tr></table>\n";
  h << "<p id=\"summary\"><b>" << out.differ << " of " << pairs << " verdicts differ in status or value</b> (marked ≠ below); "
    << "<b>" << lost << " band(s) PASS in A and FAIL in B</b>" << (lost ? " (compare exits with status 1)" : "") << "; " << changed
    << " band value(s) changed beyond the seeds' 95% interval. SPA arm, A: " << counts(out.a) << "; B: " << counts(out.b)
    << ".</p>\n<p>A band's value is SPA's accuracy (its error against the original, or its distance from it); "
       "the metrics below at m = 1 say whether the original bed itself changed. \"changed\": the 95% interval of B − A "
       "over the seeds excludes 0; \"no change detected\": it does not, with the smallest change these seeds would "
       "find at 80% power; \"cannot tell\": too few seeds (reports/change.hpp).</p>\n";
  h << "<h2>Verdicts</h2>\n<table><tr><th></th><th>band</th><th>scenario</th><th>m</th><th>A</th><th>A value</th><th>B</th>"
       "<th>B value</th><th>B − A over the seeds</th><th>passes within</th><th>paper</th></tr>\n";
  for (std::size_t k = 0; k < pairs; ++k) {
    const Verdict &va = out.a[k], &vb = out.b[k];
    h << "<tr><td>" << (verdicts_differ(va, vb) ? "≠" : "") << "</td><td>" << escape_markup(va.band.id) << "</td><td>" << escape_markup(va.band.scenario) << "</td><td class=\"arm\">"
      << escape_markup(arm_label(va)) << "</td><td class=\"" << status_name(va.status) << "\">" << status_name(va.status)
      << "</td><td>" << escape_markup(value_text(va)) << "</td><td class=\"" << status_name(vb.status) << "\">"
      << status_name(vb.status) << "</td><td>" << escape_markup(value_text(vb)) << "</td><td class=\"change "
      << (out.bands[k].lost_pass ? "FAIL" : "") << "\">" << (out.bands[k].lost_pass ? "<b>lost its PASS</b>; " : "")
      << escape_markup(change_text(out.bands[k].value)) << "</td><td>" << escape_markup(va.band.describe()) << "</td><td>"
      << escape_markup(va.band.paper) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Metrics over the seeds</h2>\n<table><tr><th>scenario</th><th>m</th><th>metric</th><th>A (seeds)</th>"
       "<th>B (seeds)</th><th>B − A</th></tr>\n";
  for (const QuantityChange& c : out.metrics)
    h << "<tr><td>" << escape_markup(c.scenario) << "</td><td>" << c.m << "</td><td>" << escape_markup(c.name) << "</td><td>"
      << escape_markup(format_value(c.a, c.units)) << " (" << c.seeds_a << ")</td><td>" << escape_markup(format_value(c.b, c.units))
      << " (" << c.seeds_b << ")</td><td class=\"change " << (c.change == Change::changed ? "INCONCLUSIVE" : "") << "\">"
      << escape_markup(change_text(c)) << "</td></tr>\n";
  h << "</table>\n<h2>Plots (A solid, B dashed)</h2>\n" << figures(plots, plot_dir.string(), "plots/") << "</body></html>\n";
  out.html = (dir / "index.html").string();
  io::write_file_atomically(out.html, h.str());
  return out;
}

}  // namespace spa::reports
