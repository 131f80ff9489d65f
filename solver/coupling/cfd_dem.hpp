#pragma once
// Two-way coupling of the particles (DemSystem) and the gas (GasPhase).
//
// One coupled step advances the gas by dt_f and then the particles by `dem_substeps` DEM
// steps of dt = dt_f / dem_substeps:
//   1. voidage from the particles (area-weighted, pseudo-2D: solid volume π/6 d³ per
//      particle over the cell volume Δx Δy · depth), averaged over the bandwidth
//      (diffusion_filter.hpp);
//   2. per particle: ε, gas velocity u (interstitial) at the particle, the drag law's β and
//      the drag coefficient c = f β(d_law) V_p(d_law)/(1 − ε) (N s/m), with d_law and the
//      factor f from the SPA layer (spa/scaling.hpp: original d and m³, or d' and 1);
//   3. the gas step, with the particles' pull F_f = K (ū_p − u) on each face (K from the
//      c's spread with the same weights, then averaged over the bandwidth), drag implicit
//      in the gas;
//   4. the particles then feel, at every DEM sub-step,
//        F_fp = c (u − v) − f V_p(d_law) ∇p   (drag with the new gas velocity, pressure-gradient
//                                             force; f V_p(d_law) is the representative volume),
//      with u and ∇p interpolated once per coupled step and v the particle's own velocity.
//      u is the gas velocity averaged over the bandwidth, read with the footprint weights:
//      the transpose of the spreading, so the same transfer in both directions.
// At the coupling instant Σ F_drag on particles = −Σ F_f V on the gas to round-off.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../dem.hpp"
#include "../drag/drag_model.hpp"
#include "../fluid/gas_phase.hpp"
#include "../spa/scaling.hpp"
#include "diffusion_filter.hpp"
#include "fluctuation_relaxation.hpp"
#include "weights.hpp"

namespace spa {

struct CouplingConfig {
  std::string drag = "ergun_wen_yu";  // drag registry key
  int dem_substeps = 20;              // DEM steps per gas step, -
  // false: one-way coupling — the particles feel the gas but the gas does not feel them
  // (F_f = 0, voidage 1). For verification against single-particle results: a particle
  // resolved by a few cells of a pseudo-2D slab one diameter deep drags its own cell's gas
  // along (in the Stokes regime by a sizeable fraction of w_t), so its two-way slip is no
  // longer the free-stream slip the drag law was fitted to.
  bool two_way = true;
  // Height of the pressure probe, m: ΔP is recorded from the inlet plane to here after
  // every gas step (choose it above the bed surface; at or below 0: the outlet).
  double probe_height = 0.0;
  // Averaging length b of the voidage and the drag, m (diffusion_filter.hpp). 0: the gas
  // cell a particle's footprint touches is the averaging volume. Above 0 it must be wide
  // enough for the largest particle (min_bandwidth), or the system is refused.
  double bandwidth = 0.0;
  // The mobility experiment (fluctuation_relaxation.hpp): off unless its rate is set.
  MobilityConfig mobility{};
  SpaScaling spa{};  // how drag and pressure force see a representative particle
  void validate() const;
};

// One probe reading: time (s), inlet superficial velocity u0 (m/s), pressure drop from the
// inlet plane to the probe height with the gas's own hydrostatic head removed (Pa).
struct PressureSample {
  double t, u0, dp;
};

// Drag coefficient c (N s/m) of one particle of representative diameter d_rep (m), through
// the SPA layer: c = f β(ε, d_law, slip) V_p(d_law) / (1 − ε), so that F_drag = c (u − v).
double particle_drag_coefficient(const drag::DragModel& law, const SpaScaling& spa, double eps, double d_rep,
                                 double mu_f, double rho_f, double slip);

// Voidage of the particles on any grid of nx x ny cells over the box (row-major in j),
// pseudo-2D with the given depth (m), shared between cells by area overlap: the gas grid's
// voidage, and the analysis grid's, which is set independently of it. A cell smaller than
// a particle's footprint gets a coarser share than the area rule intends (use cells of at
// least ~d').
std::vector<double> voidage_on_grid(const Particles& p, double width, double height, int nx, int ny, double depth);

struct Vec2 {
  double x = 0.0, y = 0.0;
};

class CfdDem {
 public:
  // The gas step is dem.config().dt · dem_substeps. Throws ParameterError when the gas and
  // the particle box differ, a gas cell is smaller than a particle's footprint, a
  // bandwidth above 0 is narrower than the largest particle needs, or the mobility rate
  // is too fast for the DEM step (|r| dt above 0.1).
  CfdDem(DemSystem dem, const GasConfig& gas, const CouplingConfig& coupling);

  void step();  // exchange, gas step, DEM sub-steps

  // Particles, gas and the coupling's per-particle state in one file (atomic write); a
  // loaded system, built with the same gas and coupling configuration, continues bitwise.
  void save_checkpoint(const std::string& path) const;
  static std::unique_ptr<CfdDem> load_checkpoint(const std::string& path, const GasConfig& gas,
                                                 const CouplingConfig& coupling);
  // The same state as named blocks, for a checkpoint file that holds more (the runner's).
  void write_blocks(io::BlockWriter& w) const;
  static std::unique_ptr<CfdDem> from_blocks(const io::BlockReader& r, const GasConfig& gas,
                                             const CouplingConfig& coupling);

  // The parts of a step, for set-ups that hold the particles fixed (a frozen packed bed).
  void step_gas();
  void step_particles();

  // The gas's u0(t) from now on (GasPhase::replace_inlet).
  void replace_inlet(InletTable inlet) { gas_.replace_inlet(std::move(inlet)); }

  double time() const { return gas_.time(); }
  double fluid_dt() const { return dem_.config().dt * cfg_.dem_substeps; }
  const DemSystem& dem() const { return dem_; }
  const GasPhase& gas() const { return gas_; }
  const drag::DragModel& drag_model() const { return *drag_; }

  // Momentum exchange at the last coupling instant (after the gas step, before the DEM
  // sub-steps), N: drag on all particles, and the force of all particles on the gas.
  Vec2 drag_on_particles() const;
  Vec2 force_on_gas() const;
  // The probe's time series, one sample per gas step.
  const std::vector<PressureSample>& pressure_history() const { return pressure_history_; }
  double probe_height() const;
  // The voidage the particles give the cells now, averaged over the bandwidth (what the
  // next gas step will use).
  std::vector<double> voidage() const;
  // By particle id, at the last exchange: the voidage the particle saw (-), and the gas
  // velocity interpolated to it after the gas step (m/s).
  const std::vector<double>& particle_voidage() const { return eps_p_; }
  Vec2 gas_velocity_at(std::int32_t id) const {
    return {ug_x_[static_cast<std::size_t>(id)], ug_y_[static_cast<std::size_t>(id)]};
  }

 private:
  // Area weights of one particle on the three staggered grids.
  struct Weights {
    AxisWeights x_cell, x_face, y_cell, y_face;
  };
  // Adds the particles' fluid forces at each DEM sub-step.
  class GasForce final : public ExternalForce {
   public:
    explicit GasForce(const CfdDem& owner) : owner_(owner) {}
    void add_to(const Particles& p, Forces& f) override;
    void mark_stale() { stale_ = true; }  // the owner's by-id arrays changed

   private:
    const CfdDem& owner_;
    // The owner's c, u at the particle and pressure force, in particle index order as of
    // the neighbour list's build `gathered_at_`.
    std::vector<double> c_, ux_, uy_, fx_, fy_;
    std::int64_t gathered_at_ = -1;
    bool stale_ = true;
  };

  void exchange();         // steps 1–2 and the face coupling K, K ū_p
  void interpolate_gas();  // step 4: u and ∇p at the particles
  void average_gas_velocity();  // u_avg_, v_avg_ from the gas's u, v
  // The three staggered grids' averaging, one bandwidth.
  struct Filters {
    DiffusionFilter cell, x_face, y_face;
  };

  DemSystem dem_;
  GasPhase gas_;
  CouplingConfig cfg_;
  const drag::DragModel* drag_;
  GasForce force_;
  FaceCoupling faces_;
  Filters filters_;
  // Joins the DEM's external forces at the first gas step from mobility.from on.
  std::optional<FluctuationRelaxation> relaxation_;
  bool relaxing_ = false;
  std::vector<double> u_avg_, v_avg_;  // the gas velocity on the faces, averaged (m/s)
  std::vector<PressureSample> pressure_history_;
  std::vector<Weights> weights_;  // by particle index, valid from exchange to interpolate_gas
  // By particle id, set at each exchange: ε at the particle (-), drag coefficient c (N s/m),
  // gas velocity at the particle (m/s), pressure-gradient force (N), particle velocity (m/s).
  std::vector<double> eps_p_, c_p_, ug_x_, ug_y_, fp_x_, fp_y_, v_x_, v_y_;

 public:
  CfdDem(const CfdDem&) = delete;  // the DEM system holds a pointer to force_
  CfdDem& operator=(const CfdDem&) = delete;
};

}  // namespace spa
