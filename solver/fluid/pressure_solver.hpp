#pragma once
// The gas step's pressure equation on the structured grid, and its solver.
//
// The equation is a five-point, symmetric positive definite system: per cell P,
//   Σ_nb a_nb (p_P − p_nb) = b_P,
// with one link a per face, a = ε_face d_face / h² (gas_phase.hpp). Links through the walls
// and the distributor are zero (no flow through them whatever the pressure); the outlet
// face's link goes to p = 0, which makes the system definite.
//
// Solver: conjugate gradients preconditioned by one geometric multigrid V-cycle per
// iteration (MGPCG). Its cost per iteration grows linearly with the cells, and every part
// of it is a sweep over the grid that runs in parallel. It replaced a sparse direct LDLᵀ
// whose factorization is serial and grows faster than the cells (issue 14).
// - Coarse grids: 2 x 2 cells into one (an odd last column or row stays single). A coarse
//   link is half the sum of the fine links across the coarse face: the operator
//   rediscretized on the coarse grid, in the scale of the fine equations summed over the
//   four cells (for a uniform field a: a·h_c⁻²·4h² per coarse cell = a/h², half of the two
//   fine links 2a/h²). Galerkin coarsening with piecewise-constant transfer would give twice
//   this, and a coarse correction half as large as the smooth error.
// - Transfers: restriction sums the four fine residuals, prolongation copies the coarse
//   correction to the four fine cells (its transpose), so the V-cycle is symmetric.
// - Smoother: red–black Gauss–Seidel, two sweeps before the coarse correction (red, black)
//   and two after in reverse order (black, red), so the V-cycle is a symmetric positive
//   definite preconditioner, as CG needs.
// - Coarsest grid (at most kCoarsest cells): dense Cholesky.
// Determinism: each sweep writes every cell from values no other thread writes in the
// same sweep, and dot products are summed row by row and then over the rows in order, so
// the result is bitwise the same for any thread count.
// Stopping rule: ‖r‖₂ ≤ kRelativeTolerance ‖b‖₂, starting from the last step's pressure.
// ‖b‖₂ is the predicted velocity field's divergence, so the residual left is a continuity
// error 10⁻¹⁰ of what the pressure had to remove. The gas tests that held with the direct
// solve (plug flow to 1e-9 m/s, Poiseuille outflow = inflow to 1e-8) hold unchanged.

#include <vector>

namespace spa {

// Σ_nb a_nb (p_P − p_nb) = b_P on nx x ny cells, row-major in j like GasPhase's arrays.
struct FivePointSystem {
  int nx = 0, ny = 0;
  std::vector<double> ax;  // x-face links, (nx + 1) x ny, index j (nx + 1) + i; i = 0, nx: walls (0)
  std::vector<double> ay;  // y-face links, nx x (ny + 1), index j nx + i; j = 0: distributor (0); j = ny: outlet, to p = 0
  std::vector<double> b;   // nx x ny

  FivePointSystem() = default;
  FivePointSystem(int nx, int ny);
  std::size_t size() const { return b.size(); }
};

struct PressureSolveStats {
  int iterations = 0;
  double relative_residual = 0.0;  // ‖b − A p‖₂ / ‖b‖₂ at the end
};

class PressureSolver {
 public:
  static constexpr double kRelativeTolerance = 1e-10;
  static constexpr int kMaxIterations = 200;
  static constexpr int kCoarsest = 64;  // cells of the grid solved directly

  PressureSolver();
  ~PressureSolver();

  // Solves `s` for p, starting from p's values (the last step's pressure is a close guess).
  // Throws SimulationError, naming the time t, when CG does not converge or breaks down
  // (the system is not positive definite: a voidage or a step out of range).
  PressureSolveStats solve(const FivePointSystem& s, std::vector<double>& p, double t);

 private:
  struct Level;
  void build_levels(const FivePointSystem& s);
  void v_cycle(std::size_t level, const std::vector<double>& r, std::vector<double>& e);
  std::vector<Level> levels_;
};

}  // namespace spa
