#pragma once
// The quantities a band can check (`quantity` in reference/bands.ini), in one table: name,
// units, whether it is taken at one eps_bcl, what it is, how it is measured on one seed of
// a study, and the plot that shows it. Adding a quantity is one function and one row in
// quantities.cpp; the band reader, the verdicts and the report's links all read this table.

#include <span>
#include <string>
#include <string_view>

#include "analysis/study.hpp"

namespace spa::reports {

struct Band;  // bands.hpp

// A measurement on one seed: a value, a lower bound of it, or why there is none.
struct Measured {
  enum Kind { ok, missing, unmeasurable, lower_bound } kind = ok;
  double value = 0.0;
  std::string why;     // why there is no value; for a lower bound, what bounds it
  std::string detail;  // what a value rests on, e.g. the sample sizes of a test
};

struct Quantity {
  std::string_view name;
  std::string_view units;
  bool needs_eps_bcl;
  std::string_view description;
  // The band's quantity at magnification m on one seed; "m = 1" is the same seed's original bed.
  Measured (*measure)(const Band& band, int m, int seed, const analysis::Study& study);
  std::string_view plot;  // the plot that shows it is <plot>_<scenario> (reports/plots.hpp)
};

std::span<const Quantity> quantities();
// Throws ParameterError "unknown quantity '<name>'; known: ...".
const Quantity& find_quantity(std::string_view name);

}  // namespace spa::reports
