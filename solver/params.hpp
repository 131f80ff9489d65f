#pragma once
// Checked inputs: every physical or numerical parameter the solver accepts is tested
// against its allowed interval before use, and the error names the parameter, its value,
// its unit and the interval, so a user can fix the input without reading the code.

#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace spa {

// Input outside the range a model or the integrator accepts.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A running simulation left the state it can integrate (NaN, escape, runaway overlap).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false;
  bool hi_closed = false;

  bool contains(double v) const;
  std::string describe() const;  // "(0, 1]", "[0, inf)"
};

inline constexpr Interval positive() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline constexpr Interval non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline constexpr Interval open_closed(double lo, double hi) { return {lo, hi, false, true}; }
inline constexpr Interval closed(double lo, double hi) { return {lo, hi, true, true}; }
inline constexpr Interval finite() { return {}; }

// Throws ParameterError "<name> = <value> <unit> is outside the allowed range <range>".
// NaN is never inside any interval.
void require_in(std::string_view name, double value, std::string_view unit, const Interval& range);

// One parameter of a law, declared once next to the law: its name (the scenario key in the
// law's section), unit, allowed range and meaning, and the member of the law's parameter
// struct that holds it. The default is that member's initializer, so the scenario schema
// (studies/scenario.cpp) and the law's own validation both read them from here.
template <class Params>
struct ParamDecl {
  std::string_view name;
  std::string_view unit;  // SI, "" when dimensionless
  double Params::*field;
  Interval range;
  std::string_view description;
};

// require_in for every declared parameter, named "<name> (<description>)".
template <class Params, class Decls>
void require_params(const Params& p, const Decls& decls) {
  for (const ParamDecl<Params>& d : decls)
    require_in(std::string(d.name) + " (" + std::string(d.description) + ")", p.*d.field, d.unit, d.range);
}

}  // namespace spa
