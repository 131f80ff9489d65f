#pragma once
// The coupling's averaging length: the voidage the gas and the particles see, and the drag
// the particles give the gas, spread over a kernel of physical width b (the scenario's
// `coupling.bandwidth`, m) instead of over the cells a particle's footprint touches.
//
// Why. The footprint rule (weights.hpp) averages over one gas cell. That is a fair local
// average while a cell holds several particles, but the gas mesh is one physical length for
// every m (SPEC "One mesh for every m"): on 7 d cells a cell is 1.17 d' wide at m = 6, and a
// lone representative whose footprint lies in one cell fills 38% of it. It then sees
// ε ≈ 0.62 in a bubble or the freeboard and gets Ergun's dense-bed drag, 1.2–4.7x the
// dilute drag (Group D, slip 0.3–8 m/s): a harness effect that stiffens the m = 6 bed's
// dilute regions, not SPA. A kernel of width b set per scenario, the same for every m,
// decouples the averaging length from both the cell and d'.
//
// Which kernel. Diffusion-based averaging (Sun & Xiao, Int. J. Multiphase Flow 72:233,
// 2015): the field binned on the grid (footprint rule) is diffused, ∂φ/∂τ = ∇²φ, to the
// pseudo-time T = b²/4, which on an open domain is convolution with the Gaussian
// exp(−r²/b²)/(π b²) (standard deviation σ = b/√2 per axis). Walls are no-flux
// boundaries, so nothing crosses them: the solid volume and the momentum near a wall stay
// in the domain (a Gaussian cut at the wall would lose them, or need mirror images).
//
// Discretisation. Explicit steps of the finite-volume Laplacian on the grid's own control
// volumes (cells, or the staggered faces with their half volumes at the ends),
//   V_k φ_k ← V_k φ_k + Δτ Σ_nb A_k,nb (φ_nb − φ_k) / h,
// n = ⌈T / Δτ_max⌉ steps of Δτ = T/n, Δτ_max = 1/(4/h_x² + 4/h_y²): half the step at
// which a weight turns negative, so that every mode, the grid's checkerboard included, is
// damped and none flips sign (at the positivity limit a source in one cell would hop to
// its neighbours and back, and the kernel would keep its peak).
// Three properties follow exactly, and the coupling relies on them:
//   - Σ V φ is unchanged: solid volume and momentum are conserved to round-off;
//   - a uniform field is unchanged, whatever b: the kernel only redistributes;
//   - the operator is self-adjoint in the volume-weighted inner product,
//     Σ V (Gf) g = Σ V f (Gg), so a drag spread to the gas with G and the gas velocity
//     read back through G are the same transfer: what the particles receive the gas loses.
// In the interior each step adds 2Δτ to the variance per axis, so n steps add b²/2 = σ²
// exactly, on top of the footprint's own width.
//
// How wide. The bandwidth must be wide enough for the largest particle that shares it:
// the share of one representative's own solid that the averaging puts back at its centre,
//   φ_self = (π d'³/6) / (depth · max(Δx Δy, π b²))   (kernel peak, or the whole cell),
// lowers the voidage a lone representative sees to 1 − φ_self. The default drag
// (ergun_wen_yu.hpp, Tsuji's form of Wen & Yu) grows as ε^−2.7 in the Stokes limit and as
// ε^−1.7 at high Re, so the drag stays within 10% of the single-particle drag while
// ε ≥ 1.10^(−1/2.7) = 0.965: φ_self ≤ kMaxSelfSolid = 0.034. With the bed one d' deep this
// needs b ≥ d'/√(6 · 0.034) = 2.21 d' (min_bandwidth): 13.3 mm for Group D at
// m = 6. φ_self is the kernel's peak on an open domain: the footprint and the grid only
// lower it. Against a wall the no-flux boundary folds the kernel back and a representative
// touching it sees up to twice φ_self (four times in a corner), as with any averaging that
// keeps its volume in the domain.
//
// b = 0 is the footprint rule alone (the cell is the averaging volume), the same bits as
// before the kernel existed.

#include <vector>

#include "weights.hpp"

namespace spa {

// The largest share of a particle's own solid volume that may come back to its own place.
inline constexpr double kMaxSelfSolid = 0.034;

// φ_self above, for a particle of diameter d in a bed `depth` deep (m), on cells dx x dy
// (m), averaged with bandwidth b (m; 0: the cell alone).
double self_solid_fraction(double d, double depth, double dx, double dy, double bandwidth);

// The narrowest bandwidth (m) at which a particle of diameter d in a bed `depth` deep keeps
// φ_self ≤ kMaxSelfSolid on cells of any size: √(d³ / (6 depth kMaxSelfSolid)).
double min_bandwidth(double d, double depth);

// Diffusion averaging on one grid of control volumes (x.n by y.n, row-major in y: index
// j · x.n + i), for one bandwidth.
class DiffusionFilter {
 public:
  DiffusionFilter() = default;  // b = 0: no averaging beyond the grid
  DiffusionFilter(const Axis& x, const Axis& y, double bandwidth);

  // φ ← G φ, in place: a density per unit volume (voidage, drag per volume, velocity).
  void apply(std::vector<double>& field) const;
  int steps() const { return steps_; }

 private:
  int nx_ = 0, ny_ = 0, steps_ = 0;
  // Per axis, Δτ / (h · w_k) for control volume k of width w_k: one step is
  // φ_k += cx_i Σ_x-neighbours (φ_nb − φ_k) + cy_j Σ_y-neighbours (φ_nb − φ_k).
  std::vector<double> cx_, cy_;
};

}  // namespace spa
