#include "bands.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "solver/params.hpp"
#include "studies/settings.hpp"

#ifndef SPA_REFERENCE_DIR
#define SPA_REFERENCE_DIR "reference"
#endif

namespace spa::reports {

const std::vector<QuantityInfo>& quantities() {
  static const std::vector<QuantityInfo> q = {
      {"umf_relative_to_m1", "-", false, "(u_mf(m) - u_mf(1)) / u_mf(1), same seed"},
      {"umf_over_wen_yu", "-", false, "u_mf(m) / Wen-Yu u_mf of the original particle"},
      {"umf", "m/s", false, "u_mf from the defluidization branch"},
      {"umf_wen_yu", "m/s", false, "Wen-Yu (1966) u_mf of the scenario's particle and gas"},
      {"H_L_mean_relative_error", "-", false, "mean |H_L(m) - H_L(1)| / H_L(1) over the common time range"},
      {"breakthrough_delay", "s", false, "t_b(m) - t_b(previous m); never broken through = +inf"},
      {"bubble_w1_ratio_to_m6", "-", true, "W1(D_b(m), D_b(1)) / W1(D_b(6), D_b(1)) at eps_bcl"},
      {"bubble_area_median", "m", true, "area-weighted median D_b at eps_bcl"},
  };
  return q;
}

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

double number(const studies::IniValue& v) {
  char* end = nullptr;
  const double x = std::strtod(v.value.c_str(), &end);
  if (v.value.empty() || *end != '\0' || !std::isfinite(x))
    throw ParameterError(v.origin + ": " + v.key + " = '" + v.value + "' is not a number");
  return x;
}

}  // namespace

std::vector<Band> load_bands(const std::string& path) {
  std::map<std::string, Band> by_id;
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, std::string>> seen;  // id -> key -> origin
  for (const studies::IniValue& v : studies::read_ini_file(path)) {
    const auto dot = v.key.rfind('.');
    if (dot == std::string::npos) throw ParameterError(v.origin + ": '" + v.key + "' is outside a [band] section");
    const std::string id = v.key.substr(0, dot), key = v.key.substr(dot + 1);
    if (!by_id.count(id)) {
      order.push_back(id);
      by_id[id].id = id;
      by_id[id].origin = v.origin;
    }
    Band& b = by_id[id];
    seen[id][key] = v.origin;
    if (key == "quantity") {
      bool known = false;
      std::string names;
      for (const QuantityInfo& q : quantities()) {
        known = known || v.value == q.name;
        names += std::string(names.empty() ? "" : ", ") + q.name;
      }
      if (!known) throw ParameterError(v.origin + ": " + v.key + " = '" + v.value + "' is not a quantity; known: " + names);
      b.quantity = v.value;
    } else if (key == "scenario") {
      b.scenario = v.value;
    } else if (key == "m") {
      for (const std::string& s : split(v.value)) {
        if (s != "1" && s != "3" && s != "6")
          throw ParameterError(v.origin + ": " + v.key + " = '" + v.value + "'; allowed: 1, 3, 6, comma separated");
        b.m.push_back(std::stoi(s));
      }
    } else if (key == "eps_bcl") {
      b.eps_bcl = number(v);
      require_in(v.origin + ": " + v.key, *b.eps_bcl, "", Interval{0.0, 1.0, false, false});
    } else if (key == "low") {
      b.low = number(v);
    } else if (key == "high") {
      b.high = number(v);
    } else if (key == "value") {
      b.value = number(v);
    } else if (key == "tolerance") {
      b.tolerance = number(v);
      require_in(v.origin + ": " + v.key, *b.tolerance, "", Interval{0.0, 1.0, false, true});
    } else if (key == "units") {
      b.units = v.value;
    } else if (key == "presets") {
      b.presets = split(v.value);
    } else if (key == "paper") {
      b.paper = v.value;
    } else if (key == "source") {
      b.source = v.value;
    } else {
      throw ParameterError(v.origin + ": unknown key '" + key +
                           "' in band [" + id + "]; allowed: quantity, scenario, m, eps_bcl, low, high, value, "
                           "tolerance, units, presets, paper, source");
    }
  }
  std::vector<Band> out;
  for (const std::string& id : order) {
    Band& b = by_id[id];
    const auto& keys = seen[id];
    for (const char* required : {"quantity", "scenario", "m", "units", "presets", "paper", "source"})
      if (!keys.count(required))
        throw ParameterError(b.origin + ": band [" + id + "] has no '" + required + "'");
    const bool interval = keys.count("low") || keys.count("high"), centred = keys.count("value") || keys.count("tolerance");
    if (interval == centred)
      throw ParameterError(b.origin + ": band [" + id + "] needs either low and/or high, or value and tolerance");
    if (centred) {
      if (!b.value || !b.tolerance)
        throw ParameterError(b.origin + ": band [" + id + "] has value without tolerance or tolerance without value");
      b.low = *b.value - *b.tolerance * std::abs(*b.value);
      b.high = *b.value + *b.tolerance * std::abs(*b.value);
    }
    if (b.low > b.high) throw ParameterError(b.origin + ": band [" + id + "] has low > high");
    for (const QuantityInfo& q : quantities())
      if (b.quantity == q.name && q.needs_eps_bcl && !b.eps_bcl)
        throw ParameterError(b.origin + ": band [" + id + "]: " + b.quantity + " needs eps_bcl");
    out.push_back(std::move(b));
  }
  if (out.empty()) throw ParameterError(path + ": no bands");
  return out;
}

}  // namespace spa::reports
