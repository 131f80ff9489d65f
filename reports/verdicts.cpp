#include "verdicts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include "reports/markup.hpp"
#include "reports/quantities.hpp"
#include "reports/sensitivity.hpp"
#include "analysis/json.hpp"
#include "analysis/seed_statistics.hpp"
#include "solver/params.hpp"

#include <nlohmann/json.hpp>

namespace spa::reports {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using analysis::t_quantile_975;

std::string plot_for(const Band& b) { return std::string(find_quantity(b.quantity).plot) + "_" + b.scenario; }

}  // namespace

const char* status_name(Status s) {
  switch (s) {
    case Status::pass: return "PASS";
    case Status::fail: return "FAIL";
    case Status::inconclusive: return "INCONCLUSIVE";
    case Status::not_run: return "NOT-RUN";
  }
  return "?";
}

namespace {

// Samples that are infinite or only lower bounds: each seed judged alone.
void judge_each_seed(Verdict& v, const Band& band) {
  int inside = 0, outside = 0;
  for (std::size_t k = 0; k < v.samples.size(); ++k) {
    const double x = v.samples[k];
    if (v.lower_bound && v.lower_bounds[k]) outside += x > band.high;  // a bound below the top decides nothing
    else band.contains(x) ? ++inside : ++outside;
  }
  const int n = static_cast<int>(v.samples.size());
  v.status = inside == n ? Status::pass : outside == n ? Status::fail : Status::inconclusive;
  if (v.status != Status::inconclusive) return;
  if (n == 1) v.note = "only a lower bound, and it lies below the band's top: it decides nothing";
  else v.note = "seeds disagree or only bound the value (" + std::to_string(inside) + " inside the band, " +
                std::to_string(outside) + " outside, of " + std::to_string(n) + ")";
}

// Seeds a side that would decide an interval across an edge: a value outside the band is
// decided (FAIL) once the interval leaves the edge between them; a value inside (PASS) once
// it leaves every edge it holds.
std::optional<int> seeds_to_decide(const Verdict& v, int seeds_per_side, bool student) {
  const Band& band = v.band;
  std::vector<double> edges;
  if (v.value < band.low) edges = {band.low};
  else if (v.value > band.high) edges = {band.high};
  else
    for (double e : {band.low, band.high})
      if (v.ci_low <= e && e <= v.ci_high) edges.push_back(e);
  int most = 0;
  for (double e : edges) {
    const std::optional<int> n = analysis::seeds_to_decide(v.value, v.ci_low, v.ci_high, e, seeds_per_side, student);
    if (!n) return std::nullopt;
    most = std::max(most, *n);
  }
  return most;
}

// The interval against the band; an interval across an edge gets the seeds that would decide it.
void decide_on_interval(Verdict& v, int seeds_per_side, bool student) {
  const Band& band = v.band;
  if (band.contains(v.ci_low) && band.contains(v.ci_high)) {
    v.status = Status::pass;
    return;
  }
  if (v.ci_high < band.low || v.ci_low > band.high) {
    v.status = Status::fail;
    return;
  }
  v.status = Status::inconclusive;
  const std::optional<int> n = seeds_to_decide(v, seeds_per_side, student);
  v.seeds_to_decide = n ? *n : -1;
  char at[64];
  std::snprintf(at, sizeof at, "%d seeds", seeds_per_side);
  v.note = "the 95% interval (" + std::string(at) + (v.across_seeds ? " a side" : "") + ") straddles the band's edge: " +
           (n ? "about " + std::to_string(*n) + " seeds" + (v.across_seeds ? " a side" : "") + " would decide it at the observed spread"
              : std::string("no number of seeds would decide it at this value (on the edge, or over 200 seeds)"));
}

}  // namespace

Verdict judge(const Band& band, int m, const std::vector<double>& samples, const std::vector<bool>& lower_bounds) {
  Verdict v;
  v.band = band;
  v.m = m;
  v.samples = samples;
  v.lower_bounds = lower_bounds;
  v.lower_bound = std::find(lower_bounds.begin(), lower_bounds.end(), true) != lower_bounds.end();
  v.value = v.ci_low = v.ci_high = kNaN;
  v.plot = plot_for(band);
  if (samples.empty()) {
    v.status = Status::not_run;
    return v;
  }
  const bool finite = std::all_of(samples.begin(), samples.end(), [](double x) { return std::isfinite(x); });
  const double n = static_cast<double>(samples.size());
  v.value = std::accumulate(samples.begin(), samples.end(), 0.0) / n;
  if (v.lower_bound || !finite) {
    judge_each_seed(v, band);
    return v;
  }
  if (samples.size() == 1) {
    v.status = band.contains(samples[0]) ? Status::pass : Status::fail;
    return v;
  }
  double ss = 0.0;
  for (double x : samples) ss += (x - v.value) * (x - v.value);
  const double half = t_quantile_975(static_cast<int>(samples.size()) - 1) * std::sqrt(ss / (n - 1.0)) / std::sqrt(n);
  v.ci_low = v.value - half;
  v.ci_high = v.value + half;
  decide_on_interval(v, static_cast<int>(samples.size()), true);
  return v;
}

std::string arm_label(const Verdict& v) {
  return (v.control() ? std::string(mode_name(v.arm)) + " " : "") + "m = " + std::to_string(v.m);
}

namespace {

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : b.empty() ? a : a + "; " + b; }

// A quantity measured on every seed at once: its interval judged, or a p-value as it is.
Verdict judge_across(const Band& b, int m, const analysis::Study& st, const Measured& x) {
  Verdict v = judge(b, m, {});
  v.arm = st.arm;
  v.seeds = x.seeds;
  v.across_seeds = true;
  if (x.kind == Measured::missing || x.kind == Measured::unmeasurable) {
    v.status = x.kind == Measured::missing ? Status::not_run : Status::inconclusive;
    v.note = join(x.kind == Measured::missing ? x.why : "not measurable: " + x.why, x.detail);
    return v;
  }
  v.value = x.value;
  v.ci_low = x.ci_low, v.ci_high = x.ci_high;
  if (std::isfinite(v.ci_low) && std::isfinite(v.ci_high) && std::isfinite(v.value)) decide_on_interval(v, x.seeds_per_side, x.student);
  else if (!std::isnan(x.ci_low) || !std::isnan(x.ci_high)) {
    v.status = Status::inconclusive;  // a bootstrap with too few finite draws
    v.note = "the seeds' resamples rarely give a value: no interval";
  } else {
    v.status = b.contains(v.value) ? Status::pass : Status::fail;
  }
  v.note = join(x.detail, v.note);
  return v;
}

// One band at one m, measured on every seed of the study (or of a control's view of it).
Verdict evaluate_one(const Band& b, int m, const analysis::Study& st) {
  if (!b.applies_to(st.record.preset)) {
    Verdict v = judge(b, m, {});
    v.arm = st.arm;
    v.applies = false;
    std::string presets;
    for (const std::string& p : b.presets) presets += (presets.empty() ? "" : ", ") + p;
    v.note = "applies to the preset(s) " + presets + ", not " + st.record.preset;
    return v;
  }
  const Quantity& quantity = find_quantity(b.quantity);
  if (quantity.across_seeds)
    if (const std::optional<Measured> x = quantity.across_seeds(b, m, st)) return judge_across(b, m, st, *x);
  std::vector<double> samples;
  std::vector<bool> bounds;
  std::vector<int> seeds;
  std::string missing_why, unmeasurable_why, details;
  const std::vector<int> all_seeds = st.seeds_of(b.scenario, m);
  for (int seed : all_seeds) {
    const Measured x = quantity.measure(b, m, seed, st);
    const std::string per_seed = all_seeds.size() > 1 ? "seed " + std::to_string(seed) + ": " : "";
    details = join(details, x.detail.empty() ? "" : per_seed + x.detail);
    if (x.kind == Measured::ok || x.kind == Measured::lower_bound) {
      samples.push_back(x.value), bounds.push_back(x.kind == Measured::lower_bound), seeds.push_back(seed);
      details = join(details, x.kind == Measured::lower_bound ? per_seed + x.why : "");
    } else (x.kind == Measured::missing ? missing_why : unmeasurable_why) = x.why;
  }
  Verdict v = judge(b, m, samples, bounds);
  v.arm = st.arm;
  v.seeds = seeds;
  v.note = join(details, v.note);
  if (samples.empty()) {
    if (!unmeasurable_why.empty()) {
      v.status = Status::inconclusive;
      v.note = join("not measurable: " + unmeasurable_why, details);
    } else {
      v.note = missing_why.empty() ? "no run of " + b.scenario + " at " + arm_label(v) : missing_why;
    }
  } else if (!unmeasurable_why.empty() || !missing_why.empty()) {
    v.note = join(v.note, "some seeds left out: " + (unmeasurable_why.empty() ? missing_why : unmeasurable_why));
  }
  return v;
}

// The control arms of a study: those it asked for, and any it holds runs of.
std::vector<SpaMode> control_arms(const analysis::Study& st) {
  std::vector<SpaMode> arms = st.record.controls;
  for (const analysis::RunAnalysis& r : st.other_runs)
    if (r.id.mode != SpaMode::spa && std::find(arms.begin(), arms.end(), r.id.mode) == arms.end()) arms.push_back(r.id.mode);
  return arms;
}

}  // namespace

std::vector<Verdict> evaluate(const std::vector<Band>& bands, const analysis::Study& st) {
  std::vector<Verdict> out;
  for (const Band& b : bands)
    for (int m : b.m) out.push_back(evaluate_one(b, m, st));
  for (SpaMode arm : control_arms(st)) {
    const analysis::Study view = analysis::control_arm(st, arm);
    for (const Band& b : bands)
      for (int m : b.m)
        if (m != 1) out.push_back(evaluate_one(b, m, view));  // the control's m = 1 is the original bed, judged above
  }
  return out;
}

std::string format_value(double v, const std::string& units) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "+inf" : "-inf";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return units == "-" || units.empty() ? std::string(buf) : std::string(buf) + " " + units;
}

std::string value_text(const Verdict& v) { return (v.lower_bound ? "> " : "") + format_value(v.value, v.band.units); }

std::string verdicts_json(const std::vector<Verdict>& verdicts, const analysis::Study& st, bool strict) {
  using analysis::json_escape, analysis::json_number;
  std::ostringstream js;
  js << "{\n  \"results\": \"" << json_escape(st.dir) << "\",\n  \"preset\": \"" << json_escape(st.record.preset)
     << "\",\n  \"revision\": \"" << json_escape(st.record.revision) << "\",\n  \"builds\": [";
  const std::vector<std::string> builds = st.builds();
  for (std::size_t k = 0; k < builds.size(); ++k) js << (k ? ", " : "") << '"' << json_escape(builds[k]) << '"';
  js << "],\n  \"strict\": " << (strict ? "true" : "false") << ",\n  \"exit_status\": " << exit_status(verdicts, strict)
     << ",\n  \"verdicts\": [";
  for (std::size_t k = 0; k < verdicts.size(); ++k) {
    const Verdict& v = verdicts[k];
    js << (k ? "," : "") << "\n    {\"band\": \"" << json_escape(v.band.id) << "\", \"quantity\": \""
       << json_escape(v.band.quantity) << "\", \"scenario\": \"" << json_escape(v.band.scenario) << "\", \"m\": " << v.m
       << ", \"arm\": \"" << mode_name(v.arm) << "\", \"lower_bound\": " << (v.lower_bound ? "true" : "false")
       << ", \"eps_bcl\": " << (v.band.eps_bcl ? json_number(*v.band.eps_bcl) : "null") << ", \"status\": \""
       << status_name(v.status) << "\", \"value\": " << json_number(v.value) << ", \"ci\": [" << json_number(v.ci_low)
       << ", " << json_number(v.ci_high) << "], \"samples\": [";
    for (std::size_t s = 0; s < v.samples.size(); ++s)
      js << (s ? ", " : "") << (std::isinf(v.samples[s]) ? (v.samples[s] > 0 ? "\"+inf\"" : "\"-inf\"") : json_number(v.samples[s]));
    js << "], \"seeds\": [";
    for (std::size_t s = 0; s < v.seeds.size(); ++s) js << (s ? ", " : "") << v.seeds[s];
    js << "], \"low\": " << json_number(v.band.low) << ", \"high\": " << json_number(v.band.high) << ", \"band_text\": \""
       << json_escape(v.band.describe()) << "\", \"units\": \"" << json_escape(v.band.units) << "\", \"paper\": \""
       << json_escape(v.band.paper) << "\", \"source\": \"" << json_escape(v.band.source) << "\", \"across_seeds\": " << (v.across_seeds ? "true" : "false")
       << ", \"seeds_to_decide\": " << v.seeds_to_decide << ", \"note\": \""
       << json_escape(v.note) << "\", \"plot\": \"" << json_escape(v.plot) << "\"}";
  }
  js << "\n  ],\n  \"sensitivity\": [";
  const std::vector<SensitivityRow> rows = sensitivity(verdicts);
  for (std::size_t k = 0; k < rows.size(); ++k)
    js << (k ? "," : "") << "\n    {\"band\": \"" << json_escape(rows[k].spa->band.id) << "\", \"m\": " << rows[k].spa->m
       << ", \"arm\": \"" << mode_name(rows[k].control->arm) << "\", \"spa\": \"" << status_name(rows[k].spa->status)
       << "\", \"control\": \"" << status_name(rows[k].control->status) << "\", \"sensitivity\": \""
       << sensitivity_name(rows[k].kind) << "\"}";
  js << "\n  ]\n}\n";
  return js.str();
}

std::vector<RecordedVerdict> read_verdicts_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(path + ": cannot be read");
  // Numbers the writer could not write as JSON (NaN, ±inf) are null or quoted.
  const auto number = [](const nlohmann::json& j, double if_null) {
    if (j.is_number()) return j.get<double>();
    if (j.is_string()) return j.get<std::string>() == "-inf" ? -std::numeric_limits<double>::infinity()
                                                             : std::numeric_limits<double>::infinity();
    return if_null;
  };
  try {
    const nlohmann::json doc = nlohmann::json::parse(in);
    std::vector<RecordedVerdict> out;
    for (const nlohmann::json& v : doc.at("verdicts")) {
      RecordedVerdict r;
      r.band = v.at("band").get<std::string>();
      r.arm = v.at("arm").get<std::string>();
      r.status = v.at("status").get<std::string>();
      r.units = v.at("units").get<std::string>();
      r.band_text = v.at("band_text").get<std::string>();
      r.m = v.at("m").get<int>();
      r.value = number(v.at("value"), std::numeric_limits<double>::quiet_NaN());
      r.low = number(v.at("low"), -std::numeric_limits<double>::infinity());
      r.high = number(v.at("high"), std::numeric_limits<double>::infinity());
      r.lower_bound = v.at("lower_bound").get<bool>();
      out.push_back(r);
    }
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw ParameterError(path + ": not a verdicts.json of spa-validate (" + e.what() + ")");
  }
}

bool fails(const Verdict& v, bool strict) {
  return !v.control() && (v.status == Status::fail || (strict && v.status == Status::inconclusive));
}

std::string junit_xml(const std::vector<Verdict>& verdicts, const std::string& suite_name, bool strict) {
  auto skips = [&](const Verdict& v) { return !fails(v, strict) && (v.status != Status::pass || v.control()); };
  int failures = 0, skipped = 0;
  for (const Verdict& v : verdicts) failures += fails(v, strict), skipped += skips(v);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"" << escape_markup(suite_name)
    << "\" tests=\"" << verdicts.size() << "\" failures=\"" << failures << "\" errors=\"0\" skipped=\"" << skipped
    << "\">\n";
  for (const Verdict& v : verdicts) {
    const std::string detail = "measured " + value_text(v) + ", band " + v.band.describe() + ", paper: " + v.band.paper +
                               " (" + v.band.source + ")" + (v.note.empty() ? "" : "; " + v.note);
    x << "    <testcase classname=\"" << escape_markup(v.band.scenario) << "\" name=\"" << escape_markup(v.band.id)
      << " m=" << v.m << (v.control() ? " control=" + std::string(mode_name(v.arm)) : "") << "\"";
    if (!fails(v, strict) && !skips(v)) {
      x << "/>\n";
      continue;
    }
    x << ">\n      ";
    if (fails(v, strict))
      x << "<failure message=\"" << (v.status == Status::fail ? "" : "INCONCLUSIVE (strict): ") << escape_markup(detail) << "\"/>";
    else
      x << "<skipped message=\"" << (v.control() ? "control, not counted: " : "") << status_name(v.status) << ": "
        << escape_markup(detail) << "\"/>";
    x << "\n    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

std::string verdict_table(const std::vector<Verdict>& verdicts) {
  std::ostringstream t;
  char line[512];
  std::snprintf(line, sizeof line, "%-12s %-30s %-20s %2s  %-22s %-16s %s\n", "verdict", "band", "scenario", "m",
                "measured", "band", "paper");
  t << line;
  for (const Verdict& v : verdicts) {
    if (v.control()) continue;
    std::string measured = value_text(v);
    if (std::isfinite(v.ci_low))
      measured += " [" + format_value(v.ci_low, "-") + ", " + format_value(v.ci_high, "-") + "]";
    std::snprintf(line, sizeof line, "%-12s %-30s %-20s %2d  %-22s %-16s %s\n", status_name(v.status),
                  v.band.id.c_str(), v.band.scenario.c_str(), v.m, measured.c_str(), v.band.describe().c_str(),
                  v.band.paper.c_str());
    t << line;
    if (!v.note.empty() && v.applies) t << "             " << v.note << '\n';
  }
  const std::vector<SensitivityRow> rows = sensitivity(verdicts);
  if (rows.empty()) return t.str();
  t << "\nnegative control (the same bands on the control arms' beds; never part of the exit status):\n";
  for (const SensitivityRow& r : rows) {
    t << "  " << r.control->band.id << ": " << control_line(r) << '\n';
    if (!r.control->note.empty() && r.control->applies) t << "      " << r.control->note << '\n';
  }
  return t.str();
}

int exit_status(const std::vector<Verdict>& verdicts, bool strict) {
  return std::any_of(verdicts.begin(), verdicts.end(), [&](const Verdict& v) { return fails(v, strict); }) ? 1 : 0;
}

}  // namespace spa::reports
