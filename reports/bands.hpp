#pragma once
// Reference bands (reference/bands.ini): each a quantity measured on the study, the
// scenario and magnifications it is checked at, the interval it must fall in, the presets
// it applies to, and the passage of the paper it comes from. The file is data; this reads
// and validates it, with errors naming the file, line and key.
//
// Quantities (per seed; "m = 1" is the same seed's original bed):
//   umf_relative_to_m1        (u_mf(m) − u_mf(1)) / u_mf(1)                               -
//   umf_over_wen_yu           u_mf(m) / u_mf of Wen & Yu (1966) for the original particle -
//   umf                       u_mf(m), from the defluidization branch                     m/s
//   umf_wen_yu                Wen & Yu's u_mf for the scenario's particle and gas          m/s
//   H_L_mean_relative_error   mean |H_L(m) − H_L(1)| / H_L(1) over the common time range  -
//   breakthrough_delay        t_b(m) − t_b(previous m of 1, 3, 6); a bed that never breaks
//                             through within the run counts as t_b = +inf                 s
//   bubble_w1_ratio_to_m6     W1(D_b at m, D_b at 1) / W1(D_b at 6, D_b at 1) at eps_bcl:
//                             below 1 when m is closer to the original than m = 6 is       -
//   bubble_area_median        D_b below and above which half the bubble area lies, at
//                             eps_bcl, over all snapshots                                 m

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace spa::reports {

struct QuantityInfo {
  const char* name;
  const char* units;
  bool needs_eps_bcl;
  const char* description;
};
const std::vector<QuantityInfo>& quantities();

struct Band {
  std::string id, quantity, scenario, units, paper, source;
  std::vector<int> m;
  std::optional<double> eps_bcl;
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  std::optional<double> value, tolerance;  // when given as value ± tolerance·|value|
  std::vector<std::string> presets;        // {"all"} or preset names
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
