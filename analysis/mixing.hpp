#pragma once
// Mixing of a bed whose particles are tagged by their initial half: H_L(t) and the two
// mixing times derived from it.
//
//   H_L(t) = (1/N_L) Σ_{i: tag_i = lower} y_i(t)          (m)
//
// the mean height of the particles that started in the lower half (tag 0 = lower, 1 =
// upper). Before mixing H_L ≈ H/4 for a bed of height H; fully mixed, the lower-half
// particles are spread over the whole bed and H_L approaches the mean height of all
// particles, ≈ H/2 for a uniformly packed bed.
//
//   H_L0          = H_L at the first sample (the static value, before the gas moves the bed)
//   t_breakthrough = first sample time with |H_L − H_L0| > margin
//   t_mixed        = first sample time with H_L at or past the mixed level, on the side away
//                    from H_L0 (H_L ≥ level when H_L0 < level; H_L ≤ level otherwise)
//
// Why first-sample times and not interpolated crossings: H_L from a bubbling bed
// fluctuates, so an interpolated crossing suggests a precision the signal does not have;
// the result is exact to one output interval, which is what the caller chose.
// Why the first sample alone as H_L0: the series starts from the settled packing, which is
// static, so averaging would only smear in the first motion if the gas starts at t0.
//
// A time that is not reached within the series is std::nullopt (not a NaN), so a caller
// cannot mistake "not mixed" for a number.
//
// Units: t in s, y, H_L, margin, bed_height and the level in m.

#include <cstdint>
#include <optional>
#include <span>

namespace spa::analysis {

struct MixingSample {
  double t = 0.0;    // s
  double H_L = 0.0;  // m
};

struct MixingTimes {
  double H_L0 = 0.0;                       // static value, m
  double mixed_level = 0.0;                // level used for t_mixed, m
  std::optional<double> t_breakthrough;    // s; nullopt: |H_L − H_L0| never exceeded margin
  std::optional<double> t_mixed;           // s; nullopt: H_L never reached mixed_level
};

// Mean y of the particles with tag 0. y in m; tag 0 = lower, 1 = upper (other tags are an
// error). Throws spa::ParameterError for different lengths, no lower-half particle or a
// non-finite height.
double lower_half_mean_height(std::span<const double> y, std::span<const std::int32_t> tag);

// Mixed level = bed_height / 2 (the mean height of all particles of a uniform bed).
MixingTimes mixing_times(std::span<const MixingSample> series, double margin, double bed_height);

// Same, with the mixed level given directly, e.g. the measured mean height of all particles.
MixingTimes mixing_times_to_level(std::span<const MixingSample> series, double margin,
                                  double mixed_level);

// The mixing times of a bed, as the report and `spa-validate mixing` both read them: on
// H_L / H_bed, with H_bed the bed height at the same instant. The ratio is ≈ 1/4 in the
// static bed and 1/2 when mixed, and bed expansion alone leaves it alone (H_L itself rises
// by several % as a Group A bed expands homogeneously, long before any lower-half particle
// breaks through). Breakthrough: the ratio departs from its static value by
// kBreakthroughMargin (8% of the way to mixed); fully mixed: it reaches 1/2. H_L0 and
// mixed_level are then ratios. With a constant H_bed this is mixing_times(H_L, margin H_bed,
// H_bed). Throws ParameterError for different lengths, a height that is not positive, and
// what mixing_times_to_level refuses.
inline constexpr double kBreakthroughMargin = 0.02;
MixingTimes bed_mixing_times(std::span<const double> t, std::span<const double> H_L, std::span<const double> bed_height);

}  // namespace spa::analysis
