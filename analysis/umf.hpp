#pragma once
// Minimum fluidization velocity u_mf from the defluidization branch of a pressure-drop
// curve: bed pressure drop dP against superficial inlet velocity u0, measured while u0
// decreases slowly from a fluidized state to 0.
//
//   fixed bed (u0 < u_mf):  dP = a u0 + b u0²     (Ergun form through the origin)
//   fluidized (u0 > u_mf):  dP = dP_plateau       (≈ bed weight / cross-section)
//   u_mf: the positive root of a u + b u² = dP_plateau,
//         u_mf = 2 dP_plateau / (a + sqrt(a² + 4 b dP_plateau))
//
// (the second form is the usual root written without the cancellation of −a + sqrt(·) when
// b u_mf ≪ a, so Group A beds with a negligible inertial term come out exact, and b = 0
// gives dP_plateau / a.) Both fits are ordinary least squares in dP; a and b are free in
// sign in the fit, so a slightly negative b from a nearly linear Group A curve is accepted;
// a fit with a <= 0 is then refused (below).
//
// Why the defluidization branch: the rising branch of a packed bed overshoots the plateau
// (interparticle friction and the initial packing), so the intersection there depends on
// how the bed was poured; the decreasing branch ends in the loosest stable packing and is
// reproducible (Kunii & Levenspiel 1991, Fluidization Engineering, 2nd ed., ch. 3).
//
// Which points are plateau and which fixed bed: with the branch sorted by u0, every split
// with at least min_branch_points points on each side is tried, and the one with the least
// total squared residual (plateau constant + Ergun quadratic) is kept. That best split is
// then checked, not just accepted: the intersection must lie in (0, max u0), the fixed-bed
// fit must have a positive viscous term a and rise at u_mf, and the plateau's own least-squares slope must be small next to
// the fixed bed's, |slope_plateau| ≤ max_plateau_slope_ratio · (a + 2 b u_mf); a curve that
// keeps rising (no fluidization reached) fails that last check.
//
// Which samples: the samples from the first maximum of u0 to the end, if u0 decreases after
// that maximum; otherwise (a file holding only one sweep, or only a rising one) all
// samples. The branch is sorted by u0. When it has more than max_points samples, it is
// averaged in max_points equal-width u0 bins over [min u0, max u0] (mean u0, dP and t of
// each non-empty bin), so that a long hold at one u0 (a transient record at a fixed inlet
// velocity) counts as one point and the split is not dominated by it.
//
// A stepped defluidization (holds.hpp) gives the fit one point per hold instead of the
// binned ramp. Its convergence, measured (studies/findings.md, section 8; the `stepped`
// preset, three seeds at m = 3): holds of 0.2 s and 0.4 s give the same Group A u_mf (seed
// means 0.00556 m/s both, each seed within 2.3%; the weight line +0.5%), and the same
// Group D u_mf by the weight line (-0.4%); the Group D fit moves -3.1% (one seed -6.5%),
// its slugging plateau averaged over less than a slug period per hold. At 0.1 s Group A
// reads 5.5% lower. At m = 1 (seeds 1-2) 0.1 s to 0.2 s moves Group A +3.3% and +2.2% and
// Group D +0.4% and -1.9%: Group D converges at 0.1 s, Group A needs 0.2 s; three seeds at
// 0.2 s agree within 2.3% and 3.0%; 0.4 s at m = 1 is not yet run.
// The nightly's ramp read Group A m = 3 19% below the stepped value. In steps of 0.2 s,
// three seeds on each side, the SPA error at m = 3 is +17.0 ± 12.1% (Group A) and
// +4.8 ± 3.4% (Group D) by this fit.
//
// Units: t in s, u0 in m/s, dP in Pa, a in Pa s/m, b in Pa s²/m².
// Errors: spa::ParameterError for the fit (too few points, no plateau, a non-positive u0
// range, non-finite or negative values, samples out of time order); std::runtime_error for
// the CSV reader, naming the file and line.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace spa::analysis {

struct UmfSample {
  double t = 0.0;   // s
  double u0 = 0.0;  // superficial inlet velocity, m/s
  double dP = 0.0;  // bed pressure drop, Pa
};

struct UmfOptions {
  std::size_t min_branch_points = 3;     // per branch (plateau, fixed bed), >= 2
  std::size_t max_points = 100;          // bin the branch when it has more samples
  double max_plateau_slope_ratio = 0.2;  // |plateau slope| / fixed-bed slope at u_mf, -
  bool inertial_term = true;             // false: fit dP = a u0 only (b = 0), for comparison
};

struct UmfFit {
  double u_mf = 0.0;           // m/s
  double plateau_dP = 0.0;     // Pa
  double a = 0.0;              // Pa s/m
  double b = 0.0;              // Pa s²/m²
  double rms_plateau = 0.0;    // rms residual of the plateau fit, Pa
  double rms_fixed_bed = 0.0;  // rms residual of the Ergun fit, Pa
  std::size_t n_plateau = 0;   // points (after binning) in each branch
  std::size_t n_fixed_bed = 0;
  double plateau_slope = 0.0;  // least-squares slope of dP over the plateau points, Pa s/m
};

// The fitted fixed-bed curve's slope at u0, d(dP)/du0 = a + 2 b u0, Pa s/m.
inline double fixed_bed_slope(const UmfFit& f, double u0) { return f.a + 2.0 * f.b * u0; }

// A fit whose fixed-bed points are a bed at rest: its slope at u_mf lies within this factor
// (either way) of the slope the run's own drag law gives its poured bed at rest, at the same
// u0 (drag::static_bed_gradient times the bed height; checked by the study, which knows the
// bed: analysis/study.cpp). Why a factor 3: a bed at rest feels the law itself, and its
// voidage between 0.40 and 0.48 moves Ergun's viscous term (1 − ε)/ε³ at a fixed inventory
// by a factor 2. Measured (issue 28 §7, 54 fitted runs of eleven studies at m = 1, 3 and 6,
// ramps and steps, dry and wet): fits read 0.60–1.61 times the law; the three SPA wet plugs
// that fell back instead of defluidizing "fitted" u_mf 0.012–0.017 m/s at 33–76 times.
inline constexpr double kMaxFixedBedSlopeOverLaw = 3.0;

// The decreasing-u0 samples of a run in time order, as described above, sorted by u0.
std::vector<UmfSample> defluidization_branch(std::span<const UmfSample> run);

// Mean of the samples in each of n_bins equal-width u0 bins (empty bins dropped), by u0.
std::vector<UmfSample> bin_by_u0(std::span<const UmfSample> samples, std::size_t n_bins);

// Branch selection, binning (if longer than max_points) and fit of a run in time order;
// with dP_weight, the weight-line estimator below instead of the fitted plateau.
UmfFit fit_umf(std::span<const UmfSample> run, const UmfOptions& opt = {}, std::optional<double> dP_weight = std::nullopt);

// The fit alone, on points already chosen (any order; sorted by u0 here, never binned).
UmfFit fit_umf_curve(std::span<const UmfSample> points, const UmfOptions& opt = {});

// The weight-line estimator: the same split and checks, but the plateau is not fitted: it
// is the bed's weight less buoyancy per area, dP_weight (Pa), which physics fixes and the
// run records (meta.json). u_mf is where the fixed-bed fit meets that line; plateau_dP =
// dP_weight, rms_plateau the scatter about it. On a slugging bed the fitted plateau moves
// with the slugs that happen to pass last (issue 13: 224 Pa rms on the paper's Group D
// m = 3 bed), and u_mf with it; the weight does not move. The verdicts use the fitted
// plateau (fit_umf_curve), chosen from the scatter over seeds: on the nightly beds, three
// seeds each (studies/findings.md, section 3), the two estimators' seed-to-seed standard
// deviations of u_mf are alike (Group D dry 0.012 / 0.011, 0.012 / 0.011, 0.058 / 0.067
// m/s at m = 1, 3, 6; Group A 1.1e-4 / 4.5e-5, 1.3e-4 / 1.4e-4, 1.2e-4 / 6.8e-5 m/s, fit /
// weight line), so the weight line earns no switch there; it reads 3-5% higher, the
// measured plateau lying a few percent below the weight (below). It should win on a
// slugging bed such as the paper-width one; that is to be measured (`paper-width` preset)
// before it replaces the fit. Where
// the walls carry part of the bed, its plateau lies below the weight; the fixed-bed fit
// then takes in the top points and this u_mf moves up (on the calm test curve of
// tests/app/test_commands.cpp, u_mf = 0.65 m/s, a weight 10% above its plateau gave
// 0.707 m/s).
UmfFit fit_umf_weight_line(std::span<const UmfSample> points, double dP_weight, const UmfOptions& opt = {});

// The static bed's line, dP = slope u0 + intercept, least squares over the branch points
// with 0 < u0 <= u_max (take u_max well below u_mf, where the bed is at rest). In the
// viscous regime (Ergun's inertial term negligible) a bed at rest reads a line through the
// origin whose slope is its permeability, free of the kink where the fit reads u_mf. An
// intercept is gas the bed pushes out while it compacts: a soft bed taking its weight back
// from the gas settles as u0 falls, which adds the same dP at every u0 and pulls a fit
// through the origin towards a concave curve. Throws spa::ParameterError with fewer than
// three such points or one u0 among them.
struct FixedBedLine {
  double slope = 0.0;      // Pa s/m
  double intercept = 0.0;  // Pa
  std::size_t n = 0;       // points used
};
FixedBedLine fixed_bed_line(std::span<const UmfSample> branch, double u_max);

// Comma-separated file: '#' lines and blank lines skipped; the first other line is a header
// naming at least u0 (m/s) and dP (Pa), optionally t (s), in any order; other columns are
// ignored. Without a t column, t is the data-row index. Throws std::runtime_error naming
// the file, the line and the problem.
std::vector<UmfSample> read_umf_csv(const std::string& path);

}  // namespace spa::analysis
