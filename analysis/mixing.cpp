#include "mixing.hpp"

#include <cmath>
#include <sstream>
#include <vector>
#include <string>

#include "solver/params.hpp"

namespace spa::analysis {

double lower_half_mean_height(std::span<const double> y, std::span<const std::int32_t> tag) {
  if (y.size() != tag.size()) {
    std::ostringstream s;
    s << "H_L (mean height of the lower half): " << y.size() << " heights but " << tag.size() << " tags";
    throw ParameterError(s.str());
  }
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (tag[i] != 0 && tag[i] != 1) {
      std::ostringstream s;
      s << "H_L (mean height of the lower half): particle " << i << " has tag " << tag[i]
        << " (expected 0 = lower or 1 = upper)";
      throw ParameterError(s.str());
    }
    if (!std::isfinite(y[i])) {
      std::ostringstream s;
      s << "H_L (mean height of the lower half): particle " << i << " has a non-finite height " << y[i];
      throw ParameterError(s.str());
    }
    if (tag[i] == 0) {
      sum += y[i];
      ++n;
    }
  }
  if (n == 0) throw ParameterError("H_L (mean height of the lower half): no particle is tagged lower half (tag 0)");
  return sum / static_cast<double>(n);
}

MixingTimes mixing_times(std::span<const MixingSample> series, double margin, double bed_height) {
  require_in("bed_height", bed_height, "m", positive());
  return mixing_times_to_level(series, margin, 0.5 * bed_height);
}

MixingTimes mixing_times_to_level(std::span<const MixingSample> series, double margin,
                                  double mixed_level) {
  require_in("margin", margin, "m", positive());
  require_in("mixed_level", mixed_level, "m", finite());
  if (series.empty()) throw ParameterError("mixing times: the H_L(t) series is empty");
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (!std::isfinite(series[i].t) || !std::isfinite(series[i].H_L)) {
      std::ostringstream s;
      s << "mixing times: non-finite t or H_L at sample " << i;
      throw ParameterError(s.str());
    }
    if (i > 0 && !(series[i].t > series[i - 1].t)) {
      std::ostringstream s;
      s << "mixing times: times are not strictly increasing at sample " << i << " ("
        << series[i - 1].t << " s, then " << series[i].t << " s)";
      throw ParameterError(s.str());
    }
  }
  MixingTimes out;
  out.H_L0 = series.front().H_L;
  out.mixed_level = mixed_level;
  const bool rising = out.H_L0 < mixed_level;
  for (const auto& s : series) {
    if (!out.t_breakthrough && std::abs(s.H_L - out.H_L0) > margin) out.t_breakthrough = s.t;
    if (!out.t_mixed && (rising ? s.H_L >= mixed_level : s.H_L <= mixed_level)) out.t_mixed = s.t;
    if (out.t_breakthrough && out.t_mixed) break;
  }
  return out;
}

MixingTimes bed_mixing_times(std::span<const double> t, std::span<const double> H_L, std::span<const double> bed_height) {
  if (t.size() != H_L.size() || t.size() != bed_height.size())
    throw ParameterError("mixing times: t, H_L and the bed height differ in length");
  std::vector<MixingSample> ratio(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(bed_height[k] > 0.0)) {
      std::ostringstream s;
      s << "mixing times: the bed height at t = " << t[k] << " s is " << bed_height[k] << " m; it must be positive";
      throw ParameterError(s.str());
    }
    ratio[k] = {t[k], H_L[k] / bed_height[k]};
  }
  return mixing_times_to_level(ratio, kBreakthroughMargin, 0.5);
}

}  // namespace spa::analysis
