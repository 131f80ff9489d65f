#pragma once
// The quantities a band can check (`quantity` in reference/bands.ini), in one table: name,
// units, whether it is taken at one eps_bcl, what it is, how it is measured on one seed of
// a study, and the plot that shows it. Adding a quantity is one function and one row in
// quantities.cpp; the band reader, the verdicts and the report's links all read this table.

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/study.hpp"

namespace spa::reports {

struct Band;  // bands.hpp

// A measurement on one seed, or on every seed at once: a value, a lower bound of it, or why
// there is none.
struct Measured {
  enum Kind { ok, missing, unmeasurable, lower_bound } kind = ok;
  double value = 0.0;
  std::string why;     // why there is no value; for a lower bound, what bounds it
  std::string detail;  // what a value rests on, e.g. the sample sizes of a test
  // Across seeds only: the 95% interval (NaN for a p-value, judged as it is), the seeds it
  // rests on, the fewest seeds of a side, and whether the interval is Student's t (the power
  // estimate of an INCONCLUSIVE verdict scales it so) or a bootstrap's.
  double ci_low = std::numeric_limits<double>::quiet_NaN(), ci_high = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> seeds;
  int seeds_per_side = 0;
  bool student = false;
};

struct Quantity {
  std::string_view name;
  std::string_view units;
  bool needs_eps_bcl;
  std::string_view description;
  // The band's quantity at magnification m on one seed; "m = 1" is the same seed's original bed.
  Measured (*measure)(const Band& band, int m, int seed, const analysis::Study& study);
  std::string_view plot;  // the plot that shows it is <plot>_<scenario> (reports/plots.hpp)
  // Where the quantity takes every seed at once (unpaired beds, pooled bubbles): its value on
  // all seeds of the arm at m and of m = 1, with `seeds` and an interval; nullopt when the
  // seeds are too few for it (fewer than 2 a side), and the verdict is judged per seed.
  std::optional<Measured> (*across_seeds)(const Band& band, int m, const analysis::Study& study) = nullptr;
};

std::span<const Quantity> quantities();
// Throws ParameterError "unknown quantity '<name>'; known: ...".
const Quantity& find_quantity(std::string_view name);

}  // namespace spa::reports
