#pragma once
// The gas phase: locally averaged continuity and momentum (the paper's eqs 1–2) for an
// incompressible gas of constant ρ_f and μ_f, on a uniform staggered (MAC) grid:
//
//   ∂ε/∂t + ∇·(ε u) = 0
//   ρ_f [∂(ε u)/∂t + ∇·(ε u u)] = −ε ∇p + μ_f ∇·(ε ∇u) + F_f + ε ρ_f g
//
// u is the interstitial gas velocity (ε u the superficial one). The viscous term is not in
// the paper's eq 2; it is kept (in this simplified form) so that walls are walls and the
// empty column reproduces plane Poiseuille flow. F_f, the force of the particles on the
// gas, is passed in as a linear function of u, F_f = K (ū_p − u) per face, so the drag is
// treated implicitly (the dense bed's drag relaxation time ρ_f ε/β is far below the fluid
// step) while its momentum equals, to round-off, the drag the particles receive.
//
// Pressure–velocity coupling (SIMPLE): convection (first-order upwind) and viscous terms
// are explicit and drag is implicit, so each face's momentum equation is diagonal,
//   (ρ_f ε^{n+1} + Δt K) u = ρ_f ε^n u^n + Δt (−C + D + K ū_p + ε ρ_f g) − Δt ε δp/δx.
// SIMPLE's pressure-correction equation is then exact: one outer iteration satisfies both
// momentum and continuity, and no under-relaxation is needed (α_p = α_u = 1). The pressure
// equation Σ_nb a_nb (p_P − p_nb) = −[(ε^{n+1} − ε^n)/Δt + ∇·(ε û)] is symmetric positive
// definite; pressure_solver.hpp solves it (multigrid-preconditioned conjugate gradients) to
// a residual 10⁻¹⁰ of the divergence it removes, in parallel and with the same bits for any
// thread count, as every loop of the step.
// Explicit terms limit the step: the convective CFL |u| Δt/Δx and the viscous number
// ν Δt/Δx² are checked every step.
//
// Boundaries: bottom (y = 0) distributor with uniform superficial velocity u0(t), given as a
// piecewise-linear table; side walls no-slip or free-slip; top (y = H) outlet at p = 0
// with zero-gradient velocity. Pressures are gauge pressures relative to the outlet.
//
// Layout: p and ε at cell centres (i, j), i < nx, j < ny; u on x-faces (i, j), i ≤ nx;
// v on y-faces (i, j), j ≤ ny. Index helpers below; all arrays row-major in j.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../constants.hpp"
#include "../params.hpp"
#include "pressure_solver.hpp"

namespace spa {

namespace io {
class BlockWriter;
class BlockReader;
}  // namespace io

enum class SideWall { no_slip, free_slip };

// Piecewise-linear u0(t) (m/s) through points (t, u0); constant beyond the ends.
struct InletTable {
  std::vector<std::pair<double, double>> points;
  double at(double t) const;
  void validate() const;
};

struct GasConfig {
  double width = 0.5, height = 1.5;  // m
  int nx = 50, ny = 150;             // cells
  double depth = 1e-3;               // bed depth (one particle diameter, pseudo-2D), m
  double rho_f = 1.15;               // kg/m^3
  double mu_f = 1.75e-5;             // Pa s
  double gx = 0.0, gy = -kGravity;   // m/s^2
  SideWall walls = SideWall::no_slip;
  InletTable inlet{{{0.0, 0.0}}};
  double max_cfl = 0.5;               // largest |u| Δt/Δx accepted, -

  double dx() const { return width / nx; }
  double dy() const { return height / ny; }
  void validate() const;
};

// The gas's material parameters as a scenario sets them ([gas] section); defaults: the
// paper's air (Table 1).
inline constexpr ParamDecl<GasConfig> kGasParams[] = {
    {"rho_f", "kg/m^3", &GasConfig::rho_f, positive(), "gas density"},
    {"mu_f", "Pa s", &GasConfig::mu_f, positive(), "gas viscosity"},
};

// The particles' pull on the gas, per face, as F_f = k (ū_p − u): k in kg m^-3 s^-1 and
// k_up = k ū_p in N m^-3. Sized like u (x-faces) and v (y-faces).
struct FaceCoupling {
  std::vector<double> k_u, k_up_u;
  std::vector<double> k_v, k_up_v;
};

class GasPhase {
 public:
  explicit GasPhase(const GasConfig& cfg);
  ~GasPhase();
  GasPhase(GasPhase&&) noexcept;

  // Voidage for the next step (cell centres, each in (0, 1]); the current one becomes old
  // (the first call sets both).
  // Throws SimulationError naming the cell when a value leaves (0, 1].
  void set_voidage(const std::vector<double>& eps);

  // Advances the gas by dt to time t + dt with the given particle coupling (empty vectors:
  // no particles).
  void step(double dt, const FaceCoupling& coupling);

  // A new u0(t) table from now on (validated), for a protocol that decides u0 as the run
  // goes (studies/defluidization.hpp). The table is not part of the gas's checkpoint: the
  // one who changes it keeps and restores it.
  void replace_inlet(InletTable inlet);

  const GasConfig& config() const { return cfg_; }
  double time() const { return t_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::size_t cell(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  std::size_t xface(int i, int j) const { return static_cast<std::size_t>(j) * (nx_ + 1) + i; }
  std::size_t yface(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }

  const std::vector<double>& u() const { return u_; }  // x-faces, interstitial, m/s
  const std::vector<double>& v() const { return v_; }  // y-faces, interstitial, m/s
  const std::vector<double>& p() const { return p_; }  // cell centres, Pa (gauge, outlet = 0)
  const std::vector<double>& voidage() const { return eps_; }
  double face_voidage_x(int i, int j) const;
  double face_voidage_y(int i, int j) const;

  // Pressure drop from the inlet plane (y = 0) to height y (m), with the gas's own
  // hydrostatic head ρ_f |g| y removed, so an empty column reads 0 and a fluidized bed
  // reads its weight less buoyancy per area. Row averages, linear between cell centres.
  double pressure_drop(double y) const;
  // Superficial flow rate through the outlet and the inlet, m^2/s (per unit depth).
  double outflow() const;
  double inflow() const;

  // The gas state (time, u, v, p, voidage now and before) as named blocks "gas.*"; a
  // restored gas continues bitwise. Throws when the saved grid differs from this one.
  void write_blocks(io::BlockWriter& w) const;
  void read_blocks(const io::BlockReader& r);

 private:
  // One step's phases, in the order step() runs them (defined in gas_phase.cpp).
  struct FaceMomentum;
  void check_step_limits(double dt) const;
  void set_inlet(double u0);
  FaceMomentum predict_u(double dt, const FaceCoupling& coupling) const;
  FaceMomentum predict_v(double dt, const FaceCoupling& coupling) const;
  FivePointSystem assemble_pressure(double dt, double u0, const FaceMomentum& u, const FaceMomentum& v) const;
  void correct_velocities(const FaceMomentum& u, const FaceMomentum& v);

  // Voidage of cell (i, j) with the indices clamped into the grid, and at grid node (i, j).
  double cell_voidage(int i, int j) const;
  double node_voidage(int i, int j) const;
  double u_at(int i, int j) const { return u_[xface(i, j)]; }
  double v_at(int i, int j) const { return v_[yface(i, j)]; }

  double row_dynamic_pressure(int j) const;
  GasConfig cfg_;
  int nx_, ny_;
  double t_ = 0.0;
  std::vector<double> u_, v_, p_, eps_, eps_old_;
  std::unique_ptr<PressureSolver> solver_;
  bool voidage_set_ = false;
};

}  // namespace spa
