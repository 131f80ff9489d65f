#pragma once
// Comparison metrics between a coarse-grained (SPA) bed and the original bed it stands for.
//
//   relative_error(a, ref)        = (a − ref) / ref                                    (-)
//   mean_relative_error(a, r)     = (1/N) Σ_i |a(t_i) − r_i| / |r_i|  over the reference
//                                   samples t_i inside the common time range, a(t_i) by
//                                   linear interpolation of the test series                (-)
//   wasserstein1(a, b)            = ∫ |F_a(x) − F_b(x)| dx     (units of the values, e.g. m)
//   ks_statistic(a, b)            = sup_x |F_a(x) − F_b(x)|                            (-)
//   count_ratio(n_a, n_b)         = n_a / n_b                                          (-)
//
// F_a, F_b are the empirical distribution functions (right-continuous step functions) of
// two samples, e.g. bubble diameters or bubble rise velocities. In 1D the Wasserstein-1
// distance is exactly the area between the two step functions, so it is computed by a
// sorted merge with no binning; the KS statistic is the largest gap between them, taken
// after each distinct value so ties are handled exactly.
//
// Why interpolate the test series onto the reference times (and not the other way): the
// reference (original bed) defines where the comparison is made, so the error does not
// change when the SPA run writes output at a different rate.
//
// Invalid input (empty samples, ref = 0, mismatched lengths, non-increasing times, no
// overlap, NaN) throws spa::ParameterError with what is wrong.

#include <cstddef>
#include <span>

namespace spa::analysis {

// (a − ref) / ref; throws for ref = 0 or a non-finite argument.
double relative_error(double a, double ref);

// Mean of |a − r| / |r| over the reference samples within [max(t_a0, t_r0), min(t_aN, t_rN)].
// t_a and t_ref must be strictly increasing (s) and as long as their value arrays.
double mean_relative_error(std::span<const double> t_a, std::span<const double> a,
                           std::span<const double> t_ref, std::span<const double> ref);

double wasserstein1(std::span<const double> a, std::span<const double> b);
double ks_statistic(std::span<const double> a, std::span<const double> b);

// The two-sample Kolmogorov–Smirnov test: the probability p of a statistic at least as
// large as ks_statistic(a, b) when both samples come from one distribution. Asymptotic
// Kolmogorov distribution with Stephens' small-sample correction,
//   p = Q(λ),  λ = (√n_e + 0.12 + 0.11/√n_e) D,  n_e = n_a n_b / (n_a + n_b),
//   Q(λ) = 2 Σ_{k≥1} (−1)^{k−1} exp(−2 k² λ²)        (Q(1.358) = 0.05),
// good to a few % in p for n_e ≥ 4. "Same distribution" is rejected at 5% when p < 0.05.
double ks_p_value(std::span<const double> a, std::span<const double> b);
// The same for a statistic D at an effective size n_e smaller than the samples' (dependent samples).
double ks_p_value(double D, double n_e);
inline constexpr double kKsMinEffectiveSize = 4.0;  // n_e below which ks_p_value is not to be trusted
double kolmogorov_q(double lambda);

// n_a / n_b; throws for n_b = 0.
double count_ratio(std::size_t n_a, std::size_t n_b);

// A sample (say, the D_b of an SPA bed at one eps_bcl) against its reference (the original
// bed's): the count ratio (NaN for an empty reference), W1 and KS (NaN when either is empty).
// The one place the study's metrics and `spa-validate metrics` compute them.
struct SampleComparison {
  double count_ratio, wasserstein1, ks;
};
SampleComparison compare_samples(std::span<const double> test, std::span<const double> ref);

}  // namespace spa::analysis
