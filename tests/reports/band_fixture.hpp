#pragma once
// A band of the umf_relative_to_m1 quantity with a given interval, for the verdict tests.

#include <string>

#include "reports/bands.hpp"

namespace spa::reports::testing {

inline Band interval(double low, double high, const std::string& id = "test_band") {
  Band b;
  b.id = id;
  b.quantity = "umf_relative_to_m1";
  b.scenario = "group_d_dry";
  b.units = "-";
  b.low = low;
  b.high = high;
  b.presets = {"all"};
  return b;
}

}  // namespace spa::reports::testing
