#include "weights.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace spa {

double footprint_side(double d) { return 0.5 * d * std::sqrt(std::numbers::pi); }

AxisWeights axis_weights(const Axis& a, double centre, double half) {
  const double lo = std::max(centre - half, 0.0), hi = std::min(centre + half, a.length);
  AxisWeights w;
  const double span = hi - lo;
  if (span <= 0.0) return w;
  const int k0 = std::clamp(static_cast<int>(std::floor((lo - a.first_lo) / a.h)), 0, a.n - 1);
  for (int k = k0; k < std::min(k0 + 2, a.n) && w.count < 2; ++k) {
    const double cv_lo = std::max(a.first_lo + k * a.h, 0.0), cv_hi = std::min(a.first_lo + (k + 1) * a.h, a.length);
    const double inside = std::min(hi, cv_hi) - std::max(lo, cv_lo);
    if (inside <= 0.0) continue;
    w.index[static_cast<std::size_t>(w.count)] = k;
    w.weight[static_cast<std::size_t>(w.count)] = inside / span;
    ++w.count;
  }
  return w;
}

// A counting sort: stable, so each row keeps the particles in index order.
RowSpread::RowSpread(const std::vector<int>& first_row, int rows)
    : start_(static_cast<std::size_t>(rows) + 1, 0), particle_(first_row.size()) {
  for (int r : first_row) ++start_[static_cast<std::size_t>(r) + 1];
  for (std::size_t r = 1; r < start_.size(); ++r) start_[r] += start_[r - 1];
  std::vector<std::int32_t> next(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < first_row.size(); ++i)
    particle_[static_cast<std::size_t>(next[static_cast<std::size_t>(first_row[i])]++)] = static_cast<std::int32_t>(i);
}

}  // namespace spa
