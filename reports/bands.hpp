#pragma once
// Reference bands (reference/bands.ini): each a quantity measured on the study, the
// scenario and magnifications it is checked at, the interval it must fall in, the presets
// it applies to, and the passage of the paper it comes from. The file is data; this reads
// and validates it, with errors naming the file, line and key.
//
// The quantities a band can name, with their units and meaning, are the table in
// quantities.cpp.

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace spa::reports {

struct Band {
  std::string id, quantity, scenario, units, paper, source;
  std::vector<int> m;
  std::optional<double> eps_bcl;
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  std::optional<double> value, tolerance;  // when given as value ± tolerance·|value|
  std::vector<std::string> presets;        // {"all"} or preset names
  std::map<int, double> paper_at;          // the paper's value at each m, where a quantity needs it
  std::string origin;                      // file:line of the band's first key

  bool applies_to(const std::string& preset) const;
  bool contains(double x) const { return x >= low && x <= high; }  // closed interval
  // "[-0.1, 0.1]", "≥ 0", "0.65 ± 10%"
  std::string describe() const;
};

// Throws ParameterError naming file:line and key for an unknown key or quantity, a
// missing required key (quantity, scenario, m, units, presets, paper, source), a band with
// neither an interval nor a value, low > high, or eps_bcl missing where the quantity needs it.
std::vector<Band> load_bands(const std::string& path);

// reference/bands.ini of the source tree.
std::string default_bands_file();

}  // namespace spa::reports
