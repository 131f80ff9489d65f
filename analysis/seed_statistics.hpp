#pragma once
// Statistics across seeds: what several realizations of a bed (seeds) say together, with
// intervals that respect what is and is not independent.
//
// Independent are the seeds: two pours of one m with different seeds, and the beds of two
// m, which share no particle (an m = 3 bed is not a coarsened copy of the m = 1 bed of the
// same seed number, so pairing them by seed gains nothing). Not independent are the
// samples within one seed: the bubbles of one bed, snapshot after snapshot, and the tracks
// of one bed. So every interval here resamples or counts seeds, never bubbles:
//
//   unpaired_relative   r = x̄ / ȳ − 1 of two sets of seeds, the delta method's variance
//                       var r ≈ (s_x²/n_x + (1 + r)² s_y²/n_y) / ȳ², and Welch–Satterthwaite's
//                       degrees of freedom for the Student t interval. Needs 2 seeds a side.
//   unpaired_difference x̄ − ȳ with Welch's interval (what `compare` reports).
//   clustered_ks_p      the two-sample KS test of the pooled samples, its effective size
//                       n_e divided by the design effect of the seeds (Kish): DEFF =
//                       1 + (n̄ − 1) ICC, the intraclass correlation from a one-way analysis
//                       of variance of each side's seeds (n̄ values a seed). An approximation
//                       (the design effect of a mean carried over to the distribution), and
//                       with 3 seeds a side a rough one; it makes a p-value that no longer
//                       grows with the number of snapshots a bed is sampled at.
//   seed_bootstrap      a percentile interval of any statistic of several arms (each a list
//                       of seeds' samples), resampling each arm's seeds with replacement;
//                       deterministic (a fixed generator seed), so a report reproduces.
//   seeds_to_decide     a power estimate: at the observed spread, how many seeds an
//                       interval that straddles a band's edge needs to lie on one side.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace spa::analysis {

// Two-sided 95% Student t quantile for `dof` degrees of freedom (dof >= 1; NaN below).
double t_quantile_975(int dof);

struct SeedEstimate {
  double value = 0.0, low = 0.0, high = 0.0;  // the estimate and its 95% interval
  double dof = 0.0;                           // Welch's degrees of freedom (0 for a bootstrap)
};

// Both need two or more seeds on each side (nullopt otherwise); ȳ must not be 0.
std::optional<SeedEstimate> unpaired_relative(const std::vector<double>& x, const std::vector<double>& ref);
std::optional<SeedEstimate> unpaired_difference(const std::vector<double>& x, const std::vector<double>& ref);

// Samples of one quantity, one vector per seed.
using SeedSamples = std::vector<std::vector<double>>;

struct ClusteredKs {
  double p = 0.0, D = 0.0;          // p-value and statistic of the pooled samples
  double n_e = 0.0, n_e_eff = 0.0;  // n_a n_b / (n_a + n_b), and it over the design effect
  double design_effect = 1.0;
};
// nullopt when a side has fewer than 2 seeds with values (the seeds' spread is then unknown)
// or an empty pooled sample. `n_e_max` caps n_e_eff from what is known of the samples'
// dependence besides the seeds (a bubble seen in k snapshots is one bubble: the caller passes
// the n_e of the sides' track counts).
std::optional<ClusteredKs> clustered_ks_p(const SeedSamples& a, const SeedSamples& b,
                                          double n_e_max = std::numeric_limits<double>::infinity());

// The statistic sees one resample: per arm, the seeds drawn (pointers into the arms).
using ArmDraw = std::vector<std::vector<const std::vector<double>*>>;
using SeedStatistic = std::function<double(const ArmDraw&)>;
// Its 95% percentile interval over `resamples` draws (non-finite draws are left out; NaN
// bounds when fewer than half are finite), and the statistic of the arms as they are.
SeedEstimate seed_bootstrap(const std::vector<SeedSamples>& arms, const SeedStatistic& statistic, int resamples = 2000,
                            std::uint64_t generator_seed = 20120101);

// Seeds (per side) at which an interval [low, high] about `value`, measured on n seeds,
// would no longer contain `edge`: its half-width on the edge's side scales as 1/√n (with
// Student's t when `student`, n − 1 degrees of freedom). 0 when it does not contain the
// edge; nullopt when value lies on the edge (no number of seeds decides it) or more than
// `cap` seeds would be needed.
std::optional<int> seeds_to_decide(double value, double low, double high, double edge, int n, bool student, int cap = 200);

}  // namespace spa::analysis
