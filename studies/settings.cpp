#include "settings.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace spa::studies {

using analysis::IniValue, analysis::trim;
namespace fs = std::filesystem;

namespace {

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

void Settings::load_file(const std::string& path) { load(analysis::read_ini_file(path)); }

void Settings::load_text(const std::string& text, const std::string& name) { load(analysis::read_ini_text(text, name)); }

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
  if (const std::string base = preset_base(path); !base.empty()) load_preset(base, scenario, scenarios);
  std::vector<std::pair<std::string, std::string>> general, own;  // (assignment, origin)
  for (const IniValue& v : analysis::read_ini_file(path)) {
    const std::string& origin = v.origin;
    const auto dot = v.key.find('.');
    const std::string target = v.key.substr(0, dot);
    const std::string assignment = v.key.substr(dot + 1) + "=" + v.value;
    if (target == "study") continue;  // read_study_options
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

std::vector<SpaMode> parse_controls(const std::string& list, const std::string& origin) {
  std::vector<SpaMode> controls;
  if (trim(list) == "none") return controls;
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');) {
    item = trim(item);
    if (item.empty()) continue;
    if (item == "spa") throw ParameterError(origin + ": spa is the model under test, not a control");
    const auto row = std::find_if(kSpaModes.begin(), kSpaModes.end(), [&](const SpaModeRow& r) { return r.name == item; });
    if (row == kSpaModes.end()) {
      std::string known;
      for (const SpaModeRow& r : kSpaModes)
        if (r.mode != SpaMode::spa) known += std::string(r.name) + ", ";
      throw ParameterError(origin + ": unknown control '" + item + "'; known: " + known + "none");
    }
    if (std::find(controls.begin(), controls.end(), row->mode) == controls.end()) controls.push_back(row->mode);
  }
  return controls;
}

namespace {

// A base chain longer than this is a loop (a preset that extends itself, maybe through others).
constexpr int kMaxPresetDepth = 8;

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (!trim(item).empty()) items.push_back(trim(item));
  return items;
}

std::string base_of(const std::string& preset_path, int depth) {
  for (const IniValue& v : analysis::read_ini_file(preset_path)) {
    if (v.key != "study.base") continue;
    if (depth >= kMaxPresetDepth)
      throw ParameterError(v.origin + ": study.base: presets extend each other in a loop (or more than " +
                           std::to_string(kMaxPresetDepth) + " deep)");
    const fs::path dir = fs::path(preset_path).parent_path();
    const fs::path base = v.value.find(".ini") != std::string::npos ? dir / v.value : dir / (v.value + ".ini");
    if (!fs::exists(base)) throw ParameterError(v.origin + ": study.base = " + v.value + ": " + base.string() + " does not exist");
    return base.string();
  }
  return {};
}

StudyOptions study_options_of(const std::string& preset_path, int depth) {
  const std::string base = base_of(preset_path, depth);
  StudyOptions o = base.empty() ? StudyOptions{} : study_options_of(base, depth + 1);
  for (const IniValue& v : analysis::read_ini_file(preset_path)) {
    if (v.key.rfind("study.", 0) != 0 || v.key == "study.base") continue;
    const std::string origin = v.origin + ": " + v.key;
    if (v.key == "study.controls") o.controls = parse_controls(v.value, origin);
    else if (v.key == "study.magnifications") o.magnifications = parse_magnifications(v.value, origin);
    else if (v.key == "study.scenarios") o.scenarios = split_list(v.value);  // the matrix checks them against its folder
    else if (v.key == "study.banner") o.banner = v.value;
    else if (v.key == "study.seeds") o.seeds = parse_seeds(v.value, origin);
    else if (v.key == "study.control_seeds") o.control_seeds = parse_seeds(v.value, origin);
    else if (v.key == "study.strict") {
      if (v.value != "true" && v.value != "false")
        throw ParameterError(origin + " = '" + v.value + "'; allowed: true, false");
      o.strict = v.value == "true";
    } else {
      throw ParameterError(v.origin + ": unknown key '" + v.key +
                           "'; known in [study]: base, strict, controls, control_seeds, scenarios, magnifications, seeds, banner");
    }
  }
  return o;
}

}  // namespace

std::string preset_base(const std::string& preset_path) { return base_of(preset_path, 0); }

std::string preset_file(const std::string& preset) {
  if (preset.empty() || preset == "paper") return {};
  const std::string path = preset.find(".ini") != std::string::npos ? preset : std::string(SPA_PRESET_DIR) + "/" + preset + ".ini";
  if (!fs::exists(path))
    throw ParameterError("no preset '" + preset + "' (" + path + " does not exist; spa-validate list shows the shipped ones)");
  return path;
}

StudyOptions read_study_options(const std::string& preset_path) {
  return preset_path.empty() ? StudyOptions{} : study_options_of(preset_path, 0);
}

std::vector<int> parse_magnifications(const std::string& list, const std::string& origin) {
  std::vector<int> out;
  for (int m : kPaperMagnifications)
    for (const std::string& item : split_list(list))
      if (item == std::to_string(m) && std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  std::string ladder;
  for (int m : kPaperMagnifications) ladder += (ladder.empty() ? "" : ", ") + std::to_string(m);
  for (const std::string& item : split_list(list))
    if (std::none_of(out.begin(), out.end(), [&](int m) { return item == std::to_string(m); }))
      throw ParameterError(origin + ": '" + item + "' is not a magnification of the ladder " + ladder);
  if (out.empty()) throw ParameterError(origin + ": no magnification given; the ladder is " + ladder);
  return out;
}

std::vector<int> parse_seeds(const std::string& text, const std::string& origin) {
  constexpr int kMaxSeed = 1000;
  const auto number = [&](const std::string& item) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || n < 1 || n > kMaxSeed)
      throw ParameterError(origin + ": '" + item + "' is not a seed (a whole number 1 to " + std::to_string(kMaxSeed) +
                           "); give a count N (seeds 1..N), a range A-B or a list A, B, C");
    return n;
  };
  std::vector<int> seeds;
  const std::vector<std::string> items = split_list(text);
  if (items.size() == 1 && items[0].find('-') != std::string::npos) {
    const std::string& r = items[0];
    const int a = number(trim(r.substr(0, r.find('-')))), b = number(trim(r.substr(r.find('-') + 1)));
    if (a > b) throw ParameterError(origin + ": the range " + r + " runs backwards");
    for (int s = a; s <= b; ++s) seeds.push_back(s);
  } else if (items.size() == 1 && text.find(',') == std::string::npos) {
    for (int s = 1; s <= number(items[0]); ++s) seeds.push_back(s);
  } else {
    for (const std::string& item : items) {
      const int s = number(item);
      if (std::find(seeds.begin(), seeds.end(), s) != seeds.end()) throw ParameterError(origin + ": seed " + item + " is given twice");
      seeds.push_back(s);
    }
  }
  if (seeds.empty()) throw ParameterError(origin + ": no seed given");
  return seeds;
}

std::vector<std::string> parse_scenario_list(const std::string& list) { return split_list(list); }

}  // namespace spa::studies
