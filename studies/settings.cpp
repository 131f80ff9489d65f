#include "settings.hpp"

#include <boost/program_options.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace po = boost::program_options;

namespace spa::studies {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Line of each "section.key" in INI text, for error messages (Boost's parser keeps none).
std::map<std::string, int> key_lines(const std::string& text) {
  std::map<std::string, int> lines;
  std::istringstream in(text);
  std::string line, section;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line.substr(0, line.find('#')));
    if (t.empty()) continue;
    if (t.front() == '[' && t.back() == ']') {
      section = trim(t.substr(1, t.size() - 2));
      continue;
    }
    const auto eq = t.find('=');
    if (eq != std::string::npos) lines[section.empty() ? trim(t.substr(0, eq)) : section + "." + trim(t.substr(0, eq))] = n;
  }
  return lines;
}

bool parse_number(const std::string& text, ValueType type, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  if (type == ValueType::integer) {
    const long v = std::strtol(text.c_str(), &end, 10);
    out = static_cast<double>(v);
  } else {
    out = std::strtod(text.c_str(), &end);
  }
  return errno == 0 && end && *end == '\0';
}

}  // namespace

std::vector<IniValue> read_ini_text(const std::string& text, const std::string& name) {
  const auto lines = key_lines(text);
  std::istringstream in(text);
  po::options_description none;
  po::parsed_options parsed(&none);
  try {
    parsed = po::parse_config_file(in, none, /*allow_unregistered=*/true);
  } catch (const po::error& e) {
    throw ParameterError(name + ": " + e.what());
  }
  std::vector<IniValue> out;
  for (const po::option& o : parsed.options) {
    const auto it = lines.find(o.string_key);
    out.push_back({o.string_key, o.value.empty() ? std::string() : trim(o.value.front()),
                   name + ":" + (it == lines.end() ? std::string("?") : std::to_string(it->second))});
  }
  return out;
}

std::vector<IniValue> read_ini_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError("cannot open '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return read_ini_text(text.str(), path);
}

Settings::Settings(std::span<const KeyDecl> schema) : schema_(schema) {
  for (const KeyDecl& d : schema_)
    if (!d.default_value.empty()) values_[std::string(d.key)] = {std::string(d.default_value), "default"};
}

const KeyDecl& Settings::decl(std::string_view key, const std::string& origin) const {
  for (const KeyDecl& d : schema_)
    if (d.key == key) return d;
  const std::string section(key.substr(0, key.find('.')));
  std::string known;
  for (const KeyDecl& d : schema_)
    if (d.key.substr(0, d.key.find('.')) == section) known += (known.empty() ? "" : ", ") + std::string(d.key);
  throw ParameterError(origin + ": unknown key '" + std::string(key) + "'" +
                       (known.empty() ? " (no section [" + section + "])" : "; known in [" + section + "]: " + known));
}

void Settings::check(const KeyDecl& d, const Entry& e) const {
  if (d.type == ValueType::text) {
    if (e.value.empty()) throw ParameterError(e.origin + ": " + std::string(d.key) + " is empty");
    return;
  }
  double v = 0.0;
  if (!parse_number(e.value, d.type, v))
    throw ParameterError(e.origin + ": " + std::string(d.key) + " = '" + e.value + "' is not " +
                         (d.type == ValueType::integer ? "an integer" : "a number"));
  if (!d.range.contains(v)) {
    std::ostringstream s;
    s << e.origin << ": " << d.key << " = " << e.value;
    if (!d.unit.empty()) s << ' ' << d.unit;
    s << " is outside the allowed range " << d.range.describe();
    throw ParameterError(s.str());
  }
}

void Settings::load_file(const std::string& path) { load(read_ini_file(path)); }

void Settings::load_text(const std::string& text, const std::string& name) { load(read_ini_text(text, name)); }

void Settings::load(const std::vector<IniValue>& values) {
  for (const IniValue& v : values) {
    const KeyDecl& d = decl(v.key, v.origin);
    Entry e{v.value, v.origin};
    check(d, e);
    values_[std::string(d.key)] = std::move(e);
  }
}

void Settings::load_preset(const std::string& path, const std::string& scenario,
                           const std::vector<std::string>& scenarios) {
  std::vector<std::pair<std::string, std::string>> general, own;  // (assignment, origin)
  for (const IniValue& v : read_ini_file(path)) {
    const std::string& origin = v.origin;
    const auto dot = v.key.find('.');
    const std::string target = v.key.substr(0, dot);
    const std::string assignment = v.key.substr(dot + 1) + "=" + v.value;
    if (target == "all") general.emplace_back(assignment, origin);
    else if (target == scenario) own.emplace_back(assignment, origin);
    else if (std::find(scenarios.begin(), scenarios.end(), target) == scenarios.end()) {
      std::string known;
      for (const std::string& n : scenarios) known += ", " + n;
      throw ParameterError(origin + ": '" + v.key + "' names no scenario; use all" + known);
    }
  }
  for (const auto& [a, origin] : general) set(a, origin);
  for (const auto& [a, origin] : own) set(a, origin);
}

void Settings::set(const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ParameterError(origin + " '" + assignment + "': expected section.key=value");
  const std::string key = trim(assignment.substr(0, eq));
  const KeyDecl& d = decl(key, origin + " " + key);
  Entry e{trim(assignment.substr(eq + 1)), origin};
  check(d, e);
  values_[key] = std::move(e);
}

void Settings::validate() const {
  for (const KeyDecl& d : schema_) {
    const auto it = values_.find(d.key);
    if (it == values_.end())
      throw ParameterError("required key " + std::string(d.key) + " (" + std::string(d.description) + ") is not set");
    check(d, it->second);
  }
}

const Settings::Entry& Settings::entry(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw ParameterError("key " + std::string(key) + " is not set");
  return it->second;
}

double Settings::real(std::string_view key) const {
  double v = 0.0;
  parse_number(entry(key).value, ValueType::real, v);
  return v;
}

long Settings::integer(std::string_view key) const {
  double v = 0.0;
  parse_number(entry(key).value, ValueType::integer, v);
  return static_cast<long>(v);
}

const std::string& Settings::text(std::string_view key) const { return entry(key).value; }
const std::string& Settings::origin(std::string_view key) const { return entry(key).origin; }

std::string Settings::write() const {
  std::ostringstream out;
  std::string section;
  for (const KeyDecl& d : schema_) {
    const std::string sec(d.key.substr(0, d.key.find('.')));
    if (sec != section) {
      out << (section.empty() ? "" : "\n") << '[' << sec << "]\n";
      section = sec;
    }
    out << "# " << d.description;
    if (!d.unit.empty()) out << ", " << d.unit;
    if (d.type != ValueType::text) out << ", range " << d.range.describe();
    out << '\n';
    const auto it = values_.find(d.key);
    out << d.key.substr(d.key.find('.') + 1) << " = " << (it == values_.end() ? "" : it->second.value) << '\n';
  }
  return out.str();
}

namespace {

constexpr Interval kPositive{0.0, kInf, false, false};
constexpr Interval kNonNegative{0.0, kInf, true, false};
constexpr Interval kAny{};

// Defaults are the paper's common values (Table 1); scenario files set the rest.
constexpr KeyDecl kScenarioKeys[] = {
    {"scenario.name", ValueType::text, "", "", kAny, "scenario name"},
    {"scenario.description", ValueType::text, "", "", kAny, "one-line description"},
    {"bed.width", ValueType::real, "m", "", kPositive, "bed width W"},
    {"bed.height", ValueType::real, "m", "", kPositive, "bed height H"},
    {"bed.d", ValueType::real, "m", "", kPositive, "original particle diameter d_p"},
    {"bed.rho_p", ValueType::real, "kg/m^3", "", kPositive, "particle density rho_p"},
    {"bed.n_particles", ValueType::integer, "", "270000", Interval{1.0, 1e9, true, true},
     "particles of the original bed (m = 1); an SPA bed at m has n/m^2"},
    {"contact.k_n", ValueType::real, "N/m", "800", kPositive, "spring constant K"},
    {"contact.e", ValueType::real, "", "0.9", Interval{0.0, 1.0, false, true}, "restitution coefficient e"},
    {"contact.mu", ValueType::real, "", "0.3", kNonNegative, "friction coefficient mu"},
    {"contact.kt_over_kn", ValueType::real, "", "0.2857142857", Interval{0.0, 1.0, false, true},
     "tangential over normal stiffness"},
    {"gas.rho_f", ValueType::real, "kg/m^3", "1.15", kPositive, "gas density rho_f"},
    {"gas.mu_f", ValueType::real, "Pa s", "1.75e-5", kPositive, "gas viscosity mu_f"},
    {"gas.cell_over_d", ValueType::real, "", "4", Interval{1.0, 100.0, true, true},
     "gas cell size over the representative diameter d'"},
    {"gas.walls", ValueType::text, "", "no_slip", kAny, "side walls: no_slip or free_slip"},
    {"inlet.u0", ValueType::text, "m/s", "", kAny,
     "superficial inlet velocity u0(t): piecewise-linear 't:u0' points, comma separated (s:m/s)"},
    {"coupling.drag", ValueType::text, "", "ergun_wen_yu", kAny, "drag law (spa-validate list)"},
    {"coupling.dt_over_tc", ValueType::real, "", "0.05", Interval{0.0, 0.1, false, true},
     "DEM time step over the contact time t_c"},
    {"coupling.dem_substeps", ValueType::integer, "", "20", Interval{1.0, 1000.0, true, true},
     "DEM steps per gas step"},
    {"cohesion.model", ValueType::text, "", "none", kAny, "cohesion law (spa-validate list)"},
    {"cohesion.V_hat", ValueType::real, "", "0.01", Interval{1e-4, 0.1, true, true},
     "liquid bridge volume over r^3, V_hat"},
    {"cohesion.gamma", ValueType::real, "N/m", "0.073", kPositive, "surface tension gamma_c"},
    {"cohesion.theta", ValueType::real, "rad", "0", Interval{0.0, 0.873, true, true}, "contact angle theta_c"},
    {"run.t_end", ValueType::real, "s", "", kPositive, "simulated time"},
    {"analysis.snapshot_start", ValueType::real, "s", "", kNonNegative, "first voidage snapshot"},
    {"analysis.snapshot_count", ValueType::integer, "", "50", Interval{1.0, 1e6, true, true},
     "voidage snapshots for the bubble analysis"},
    {"analysis.snapshot_span", ValueType::real, "s", "1.28", kPositive, "time the snapshots cover"},
    {"analysis.eps_bcl", ValueType::text, "", "0.6,0.7,0.8", kAny, "bubble contour voidages, comma separated"},
    {"analysis.particle_interval", ValueType::real, "s", "0.1", kPositive,
     "time between particle snapshots (VTK PolyData, for pictures)"},
    {"analysis.cell_over_d", ValueType::real, "", "2", Interval{1.0, 100.0, true, true},
     "voidage snapshot (analysis grid) cell size over d', independent of the gas grid"},
};

}  // namespace

std::span<const KeyDecl> scenario_schema() { return kScenarioKeys; }

}  // namespace spa::studies
