#pragma once
// The particle half of the CFD-DEM solver: soft-sphere DEM in a walled pseudo-2D box.
//
// Time integration is velocity Verlet (kick–drift–kick):
//   v(t+dt/2) = v(t) + dt/2 F(t)/M,   x(t+dt) = x(t) + dt v(t+dt/2),
//   F(t+dt)   = F(x(t+dt), v(t+dt/2)),  v(t+dt) = v(t+dt/2) + dt/2 F(t+dt)/M,
// and likewise for ω with the torque and I. Without dissipation the scheme is symplectic:
// energy stays bounded, with no drift.
//
// Velocity-dependent forces (dashpots, tangential slip) see the predicted velocity
// v(t) + dt a(t) = v(t+dt) + O(dt²) rather than the half-step velocity LAMMPS' granular
// styles use, whose dt/2 lag makes the dissipation first-order in dt: measured for a
// head-on collision at e = 0.5, the restitution comes out 3.7% low at dt = t_c/20 with
// v(t+dt/2) and 1.0% low with the prediction (0.16% at t_c/50).
//
// Determinism: contact forces are computed once per pair and summed into both partners
// in a fixed order: in place where the partners share a block of the neighbour list
// (neighbor_list.hpp's kBlock), through a per-pair slot and the reverse index where they
// do not. Blocks are the unit of work of the threads, so there are no atomics and the
// result is bitwise the same for any number of OpenMP threads.

#include <array>
#include <memory>
#include <cstdint>
#include <string>
#include <vector>

#include "cohesion/cohesion_model.hpp"
#include "constants.hpp"
#include "contact/hooke.hpp"
#include "neighbor_list.hpp"
#include "params.hpp"
#include "particles.hpp"

namespace spa {

namespace io {
class BlockWriter;
class BlockReader;
}  // namespace io

// dt may be at most this fraction of the shortest contact duration t_c: ten steps per
// contact resolve the collision and keep velocity Verlet stable for the linear spring
// (its stability limit is dt < t_c · 2/π). Production runs use t_c/20 or finer.
inline constexpr double kMaxDtOverTc = 0.1;

// An overlap larger than this fraction of the smaller radius means the spring is too
// soft for the load or the step too large; the run stops instead of producing garbage.
// Not tighter: the paper's k = 800 N/m under 6 mm particles of a naive coarse bed (no m³
// stiffness scaling) already gives static overlaps of 11% at the bottom and 25% while
// pouring, and that bed must still run as the control case.
inline constexpr double kMaxOverlapOverRadius = 0.5;

// Cohesion between particles (cohesion/cohesion_model.hpp), and between particles and walls
// when `walls` is set (the law at twice the radius: CohesionModel::wall_params); otherwise
// walls stay dry.
// The SPA layer sets radius_ratio = 1/m, force_factor = m³ and wall_force_factor = m³ or m²
// (spa/scaling.hpp).
struct CohesionConfig {
  std::string model = "none";
  cohesion::CohesionParams params{};
  double radius_ratio = 1.0;  // radius the law sees / contact radius, -
  double force_factor = 1.0;  // factor on the law's force, -
  double wall_force_factor = 1.0;  // factor on the wall law's force, - (m³ or m², spa/scaling.hpp's BridgeStress)
  double gap_ratio = 1.0;     // gap the law sees / the pair's surface gap, - (spa/scaling.hpp's BridgeGap)
  bool walls = false;         // particle–wall pairs feel the law too
};

struct DemConfig {
  double width = 0.5;       // box width W, m (walls at x = 0 and x = W)
  double height = 1.5;      // box height H, m (walls at y = 0 and y = H)
  ContactMaterial material;
  double gx = 0.0, gy = -kGravity;  // gravity, m/s^2
  double dt = 1e-5;             // time step, s
  double skin_over_d = 0.3;     // Verlet skin as a fraction of the largest diameter, -
  CohesionConfig cohesion{};

  void validate() const;
};

// Forces from outside the particle system (drag, pressure gradient, settling aids). Called
// once per step, with the particles at x(t+dt), v(t+dt/2), before the contact forces are
// summed; it adds into f (force, N; torque, N m). Particle indices may change between
// calls (spatial sort): use Particles::id to keep per-particle data.
class ExternalForce {
 public:
  virtual ~ExternalForce() = default;
  virtual void add_to(const Particles& p, Forces& f) = 0;
};

struct TimestepReport {
  double t_c;         // shortest contact duration (lightest particle pair), s
  double dt_over_tc;  // -
  double eta_n;       // normal damping of that pair, N s/m
  std::string text() const;
};

// t_c and dt/t_c for a bed whose lightest particle has mass m_min (kg); throws
// ParameterError when cfg.dt exceeds kMaxDtOverTc · t_c, saying the limit.
TimestepReport check_timestep(const DemConfig& cfg, double m_min);

struct Energy {
  double translational = 0.0, rotational = 0.0, potential = 0.0, elastic = 0.0;  // J
  double total() const { return translational + rotational + potential + elastic; }
};

enum class Wall { left = 0, right = 1, bottom = 2, top = 3 };

// Force the particles exert on each wall (N): normal push and tangential drag.
struct WallLoads {
  std::array<double, 4> normal{};
  std::array<double, 4> tangential{};  // along +y for side walls, +x for bottom and top
  double vertical_total() const;       // sum of the y components on all walls, N (down negative)
};

// Force of a pair on its first partner (N), and the tangential force that turns both.
struct PairForce {
  double fx, fy, ft;
};

class DemSystem {
 public:
  explicit DemSystem(const DemConfig& cfg);

  // Adds a particle; only before the first step. Throws ParameterError for a
  // non-positive diameter or mass, or a centre outside the box.
  void add_particle(const ParticleSpec& s);

  // Adds a particle to a system that has stepped already, with (fx, fy) the force on it now,
  // which its first half-kick uses: its weight plus the external forces, as it must touch
  // nothing (it joins with no contact history; a particle that lands inside another is a
  // caller's bug that the overlap check reports). The pour feeds its falling lattice in
  // this way (bed.hpp). Same checks as add_particle.
  void add_moving_particle(const ParticleSpec& s, double fx, double fy);

  // check_timestep for the current particles.
  TimestepReport timestep_report() const;

  // This system's full state — positions, velocities, tangential springs of particle and
  // wall contacts, liquid bridges — under another configuration (time step, cohesion) of
  // the same box, from t = 0: a poured bed continues as the run's bed, rather than a bed
  // rebuilt from its positions alone (velocities zeroed, springs dropped). Its first step
  // computes the forces at the new configuration and keeps the springs as they are.
  DemSystem continued_with(const DemConfig& cfg) const;

  // Relabels the particles (Particles::tag) by id; labels carry no physics.
  void set_tags(const std::vector<std::int32_t>& tag_by_id);

  void add_external_force(ExternalForce& f);
  void remove_external_force(const ExternalForce& f);

  // Validates dt, builds the neighbour list and computes the forces at the current state
  // (tangential springs untouched); the first step does this itself when needed.
  void prepare();

  void step();
  void run(std::int64_t n_steps);

  double time() const { return t_; }
  std::int64_t steps() const { return step_; }
  const DemConfig& config() const { return cfg_; }
  const HookeContact& contact_law() const { return law_; }
  const Particles& particles() const { return p_; }
  const Forces& forces() const { return f_; }
  const NeighborList& neighbor_list() const { return list_; }

  // Diagnostics (not on the hot path).
  Energy energy() const;
  WallLoads wall_loads() const;
  std::int64_t contact_count() const;  // particle–particle pairs in overlap
  double max_speed() const;            // m/s

  // Full state including tangential histories and the neighbour list, so that a loaded
  // run continues bitwise identically. Written atomically (temporary file, then rename).
  void save_checkpoint(const std::string& path) const;
  static DemSystem load_checkpoint(const std::string& path);
  // The same state as named blocks, for checkpoints that hold more than the particles.
  void write_blocks(io::BlockWriter& w) const;
  static DemSystem from_blocks(const io::BlockReader& r);

 private:
  struct Velocities {
    std::vector<double> vx, vy, omega;
  };

  void rebuild_neighbors();
  double largest_diameter() const;  // of the current particles, m
  void set_list_cutoff();  // skin and the cohesion law's reach, for the current particles
  void set_wall_reach();   // wall_reach_, for the current particles
  void size_scratch();  // per-step work arrays: pair forces and damping, predicted velocities
  // F(x(t+dt), v_pred) into f_, then v += kick F/M (kick = dt/2; 0 at set-up, which also
  // leaves the tangential springs as they are via dt_history = 0).
  void compute_forces(double dt_history, double kick);
  // Particle i's four walls into (fx, fy, ft), springs and bridges advanced; returns how
  // many it overlaps by more than kMaxOverlapOverRadius.
  int wall_forces(std::size_t i, double dt_history, double& fx, double& fy, double& ft);
  template <bool Cohesive>
  std::int64_t pair_forces(double dt_history);
  void check_spec(const ParticleSpec& s) const;  // ParameterError naming the bad field
  bool healthy(std::size_t i) const;  // inside the box with finite velocities
  [[noreturn]] void report_blow_up(std::int64_t n_bad) const;
  void check_overlap() const;  // throws when the last force pass saw a runaway overlap
  double largest_overlap_ratio() const;  // overlap / smaller radius, over pairs and walls (for its message)
  // f(k, i, j, overlap) for each listed pair k = (i, j) (overlap in m, negative when apart),
  // for the diagnostics.
  template <class F>
  void for_each_listed_pair(F&& f) const;

  DemConfig cfg_;
  HookeContact law_;
  const cohesion::CohesionModel* cohesion_;
  std::shared_ptr<const cohesion::CohesionLaw> cohesion_law_;  // shared: copies of a system share the law
  double contact_cohesion_;  // cohesive force at contact per contact radius (with SPA scaling), N/m
  std::shared_ptr<const cohesion::CohesionLaw> wall_law_;  // null: dry walls
  double wall_contact_cohesion_;  // as contact_cohesion_, for a particle touching a wall
  double wall_reach_ = 0.0;       // a particle farther than this from every wall feels none, m
  Particles p_;
  Forces f_;
  NeighborList list_;
  std::vector<double> pair_history_;  // ξ per list pair, m
  std::vector<std::uint8_t> pair_bridge_;  // 1 while a liquid bridge joins the pair
  // By list pair: the force on its first partner (N) and the tangential force (N), as
  // separate arrays so the pair loop stores them a vector at a time.
  std::vector<double> pair_fx_, pair_fy_, pair_ft_;
  std::vector<double> pair_gap_;  // cohesive: the gap of a pair apart within the law's reach, m (else -1)
  std::vector<PairForce> contact_sum_;  // by particle: its pairs' forces so far in this pass (0 between passes)
  std::vector<double> pair_eta_;                     // η_n of the pair, N s/m
  std::vector<std::array<double, 4>> wall_history_;  // ξ per particle, per wall (Wall order), m
  std::vector<std::array<std::uint8_t, 4>> wall_bridge_;  // 1 while a bridge joins particle and wall
  std::vector<ExternalForce*> external_;
  Velocities v_pred_;  // v(t) + dt a(t), seen by the velocity-dependent contact forces
  double t_ = 0.0;
  std::int64_t step_ = 0;
  bool prepared_ = false;
  std::int64_t too_deep_ = 0;  // contacts of the last force pass deeper than kMaxOverlapOverRadius
};

}  // namespace spa
