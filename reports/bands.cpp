#include "bands.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "analysis/ini.hpp"
#include "quantities.hpp"
#include "solver/params.hpp"
#include "solver/registry.hpp"
#include "solver/spa/scaling.hpp"

#ifndef SPA_REFERENCE_DIR
#define SPA_REFERENCE_DIR "reference"
#endif

namespace spa::reports {

bool Band::applies_to(const std::string& preset) const {
  for (const std::string& p : presets)
    if (p == "all" || p == preset) return true;
  return false;
}

std::string Band::describe() const {
  char buf[96];
  if (value && tolerance) {
    std::snprintf(buf, sizeof buf, "%g ± %g%%", *value, 100.0 * *tolerance);
  } else if (std::isinf(low)) {
    std::snprintf(buf, sizeof buf, "≤ %g", high);
  } else if (std::isinf(high)) {
    std::snprintf(buf, sizeof buf, "≥ %g", low);
  } else {
    std::snprintf(buf, sizeof buf, "[%g, %g]", low, high);
  }
  return buf;
}

std::string default_bands_file() { return std::string(SPA_REFERENCE_DIR) + "/bands.ini"; }

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

double number(const analysis::IniValue& v) {
  char* end = nullptr;
  const double x = std::strtod(v.value.c_str(), &end);
  if (v.value.empty() || *end != '\0' || !std::isfinite(x))
    throw ParameterError(v.origin + ": " + v.key + " = '" + v.value + "' is not a number");
  return x;
}

void set_quantity(Band& b, const analysis::IniValue& v) {
  if (std::none_of(quantities().begin(), quantities().end(), [&](const Quantity& q) { return q.name == v.value; }))
    throw ParameterError(v.origin + ": " + v.key + " = '" + v.value + "' is not a quantity; known: " + names_of(quantities()));
  b.quantity = v.value;
}

void set_m(Band& b, const analysis::IniValue& v) {
  for (const std::string& s : split(v.value)) {
    const auto rung = std::find_if(kPaperMagnifications.begin(), kPaperMagnifications.end(),
                                   [&](int m) { return std::to_string(m) == s; });
    if (rung == kPaperMagnifications.end()) {
      std::string ladder;
      for (int m : kPaperMagnifications) ladder += (ladder.empty() ? "" : ", ") + std::to_string(m);
      throw ParameterError(v.origin + ": " + v.key + " = '" + v.value + "'; allowed: " + ladder + ", comma separated");
    }
    b.m.push_back(*rung);
  }
}

// "1:0.22, 3:0.68, 6:1.14": the paper's value at each m of the ladder.
void set_paper_values(Band& b, const analysis::IniValue& v) {
  for (const std::string& item : split(v.value)) {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw ParameterError(v.origin + ": " + v.key + " item '" + item + "' is not m:value (e.g. 1:0.22, 3:0.68)");
    Band one;
    set_m(one, {v.key, item.substr(0, colon), v.origin});
    b.paper_at[one.m.front()] = number({v.key, item.substr(colon + 1), v.origin});
  }
}

// The keys of a [band] section, each with what it sets; `required` keys must be present.
struct BandKey {
  std::string_view name;
  bool required;
  void (*set)(Band&, const analysis::IniValue&);
};

constexpr BandKey kBandKeys[] = {
    {"quantity", true, &set_quantity},
    {"scenario", true, [](Band& b, const analysis::IniValue& v) { b.scenario = v.value; }},
    {"m", true, &set_m},
    {"eps_bcl", false,
     [](Band& b, const analysis::IniValue& v) {
       b.eps_bcl = number(v);
       require_in(v.origin + ": " + v.key, *b.eps_bcl, "", Interval{0.0, 1.0, false, false});
     }},
    {"low", false, [](Band& b, const analysis::IniValue& v) { b.low = number(v); }},
    {"high", false, [](Band& b, const analysis::IniValue& v) { b.high = number(v); }},
    {"value", false, [](Band& b, const analysis::IniValue& v) { b.value = number(v); }},
    {"tolerance", false,
     [](Band& b, const analysis::IniValue& v) {
       b.tolerance = number(v);
       require_in(v.origin + ": " + v.key, *b.tolerance, "", Interval{0.0, 1.0, false, true});
     }},
    {"units", true, [](Band& b, const analysis::IniValue& v) { b.units = v.value; }},
    {"presets", true, [](Band& b, const analysis::IniValue& v) { b.presets = split(v.value); }},
    {"paper", true, [](Band& b, const analysis::IniValue& v) { b.paper = v.value; }},
    {"source", true, [](Band& b, const analysis::IniValue& v) { b.source = v.value; }},
    {"paper_values", false, &set_paper_values},
};

// A band whose keys are all read: required keys present, an interval or value ± tolerance
// (not both), low <= high, eps_bcl where the quantity needs it.
void check_band(Band& b, const std::set<std::string>& keys) {
  for (const BandKey& k : kBandKeys)
    if (k.required && !keys.count(std::string(k.name)))
      throw ParameterError(b.origin + ": band [" + b.id + "] has no '" + std::string(k.name) + "'");
  const bool interval = keys.count("low") || keys.count("high"), centred = keys.count("value") || keys.count("tolerance");
  if (interval == centred)
    throw ParameterError(b.origin + ": band [" + b.id + "] needs either low and/or high, or value and tolerance");
  if (centred) {
    if (!b.value || !b.tolerance)
      throw ParameterError(b.origin + ": band [" + b.id + "] has value without tolerance or tolerance without value");
    b.low = *b.value - *b.tolerance * std::abs(*b.value);
    b.high = *b.value + *b.tolerance * std::abs(*b.value);
  }
  if (b.low > b.high) throw ParameterError(b.origin + ": band [" + b.id + "] has low > high");
  if (find_quantity(b.quantity).needs_eps_bcl && !b.eps_bcl)
    throw ParameterError(b.origin + ": band [" + b.id + "]: " + b.quantity + " needs eps_bcl");
}

}  // namespace

std::vector<Band> load_bands(const std::string& path) {
  std::map<std::string, Band> by_id;
  std::vector<std::string> order;
  std::map<std::string, std::set<std::string>> seen;  // id -> keys given
  for (const analysis::IniValue& v : analysis::read_ini_file(path)) {
    const auto dot = v.key.rfind('.');
    if (dot == std::string::npos) throw ParameterError(v.origin + ": '" + v.key + "' is outside a [band] section");
    const std::string id = v.key.substr(0, dot), key = v.key.substr(dot + 1);
    if (!by_id.count(id)) {
      order.push_back(id);
      by_id[id].id = id;
      by_id[id].origin = v.origin;
    }
    const auto k = std::find_if(std::begin(kBandKeys), std::end(kBandKeys), [&](const BandKey& b) { return b.name == key; });
    if (k == std::end(kBandKeys))
      throw ParameterError(v.origin + ": unknown key '" + key + "' in band [" + id + "]; allowed: " + names_of(kBandKeys));
    k->set(by_id[id], v);
    seen[id].insert(key);
  }
  std::vector<Band> out;
  for (const std::string& id : order) {
    check_band(by_id[id], seen[id]);
    out.push_back(std::move(by_id[id]));
  }
  if (out.empty()) throw ParameterError(path + ": no bands");
  return out;
}

}  // namespace spa::reports
