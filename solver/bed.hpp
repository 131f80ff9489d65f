#pragma once
// Bed construction and bed measurements.
//
// pour_bed places N equal spheres at random, without overlap, on a loose jittered lattice
// (spacing 1.25 d) filling the box from the bottom, and lets them fall and settle under
// gravity. While settling, a mass-proportional drag −M v/τ_settle helps: the contact dashpot
// damps each contact's fast oscillation but hardly the slow acoustic modes of a tall bed,
// which would otherwise ring for many seconds. The drag is removed for a final stretch of
// plain DEM, so the bed returned is static under the model's own forces.
//
// The lattice falls as one rigid body until the rising bed meets it, so its particles join
// the DEM row by row, just before anything in the bed could reach them (FallingLattice in
// bed.cpp): the pour is the one the whole lattice would make, while the DEM steps only the
// bed and the rows just above it. That cuts the cost of the fall, most of the pour of a
// tall bed, by 40% (measured, README Benchmarks).
//
// The protocol has no length or time of its own: every time in it is a multiple of the
// particles' free-fall time t_g = sqrt(d/|g|), every length and speed one of d and
// sqrt(|g| d). So the pour is the same in units of d' at every m, and a bed differs from
// the original only in what the model changes. With the former absolute τ_settle = 0.05 s
// the Group A original bed (t_g = 3.2 ms at d = 0.1 mm) fell through a drag of 16 t_g and
// its SPA beds through 9 and 6 t_g', so the pour itself packed them differently with m
// (studies/findings.md, section 4).

#include <cstdint>
#include <functional>
#include <span>

#include "dem.hpp"
#include "spa/scaling.hpp"

namespace spa {

struct BedSpec {
  std::int32_t n = 0;       // particles
  double d = 0.0;           // diameter, m
  double rho_p = 0.0;       // density, kg/m^3
  std::uint64_t seed = 1;   // placement randomness
  // The pour's times, in units of t_g = sqrt(d/|g|). 5 t_g is the drag the Group D
  // original bed (d = 1 mm, t_g = 10 ms) was poured with before (0.05 s), whose packing the
  // nightly's reference runs were checked on.
  double settle_tau_over_tg = 5.0;     // settling drag time scale τ_settle / t_g, -
  double settle_speed = 1e-3;          // settled when every |v| < settle_speed · sqrt(|g| d), -
  double settle_max_over_tg = 1000.0;  // give up (error) after this long, in t_g, -
  // After the drag is removed, plain DEM until the bed is at rest: the mean kinetic energy
  // per particle (translation and rotation) below rest_ke · M g rest_d, tested every t_g.
  // rest_d is the original particle's diameter, so that a bed is at rest at the same speeds
  // at every m, as SPA keeps v' = v (M' = m³ M cancels); the former fixed 2 t_g of plain
  // DEM was shorter than a tall bed's acoustic period and checked nothing.
  double rest_ke = 1e-6;  // -
  double rest_d = 0.0;    // m; 0: d
  double lever_ratio = 1.0;     // rotation radius / contact radius (SpaScaling::rotation_ratio), -
  // Rows join the DEM as the bed reaches them; false steps the whole lattice from the
  // start: the same pour, its fall 1.7x dearer, the reference the feeding is tested on.
  bool feed_lattice = true;

  void validate() const;
};

// Called now and then while settling (every t_g simulated): simulated time (s) and the
// current largest speed (m/s).
using SettleProgress = std::function<void(double t, double v_max)>;
// Asked before every DEM step of the pour; true abandons it by throwing PourStopped (one
// step of a 270,000-particle bed is tens of ms, so a stop request ends the pour at once).
using StopRequested = std::function<bool()>;
struct PourStopped {};

// Places bed.n particles on a jittered lattice, lets them fall and settle under a settling
// drag until every speed is below the threshold, then relaxes them without it until they
// are at rest (BedSpec::rest_ke); the returned system's time() is how long the pour took.
// The bed depends on cfg, bed and the thread count only, never on progress or stop.
DemSystem pour_bed(const DemConfig& cfg, const BedSpec& bed, const SettleProgress& progress = {},
                   const StopRequested& stop = {});

// The mean kinetic energy per particle (translation and rotation) over M g d_rest, M the
// particles' mean mass: the pour's rest criterion (BedSpec::rest_ke).
double kinetic_over_weight(const DemSystem& s, double d_rest);

// The half-set of a particle in the static bed (the paper's H_L is the mean height of the
// lower half), kept in Particles::tag.
enum class HalfSet : std::int32_t { lower = 0, upper = 1 };

// Tags the half of the particles with the lowest centres `lower` and the rest `upper`
// (ties broken by id, so the split is exactly N/2 and reproducible).
void tag_half_sets(DemSystem& s);

struct BedStats {
  double height = 0.0;            // bed surface from the area-fraction profile (measure_bed_shape), m
  double packing_fraction = 0.0;  // 2D area fraction of discs in the bulk window, -
  double coordination = 0.0;      // particle–particle contacts per particle, -
  double bottom_force = 0.0;      // normal load on the bottom wall, N
  double wall_vertical = 0.0;     // upward reaction of all walls (normal and friction), N
  double weight = 0.0;            // total weight Σ M |g|, N
};

// The surface and the bulk window of a bed, in metres: the same region for every m of a
// scenario, so that beds of different d' are compared where they are alike, not each in
// its own 3 d' (at the nightly's width that window held 92% of the bed at m = 1 and 56% at
// m = 6). The length they are measured in, d_w, is the largest d' of the paper's ladder,
// window_diameter(d) = 6 d for originals of diameter d; 0 takes the particles' own largest
// diameter (a bed measured on its own, as the solver's tests and the bench do).
//   surface: the area fraction of the discs in horizontal slabs d_w thick (each disc's exact
//            share of a slab) read from the top down: the surface is where it first reaches
//            half the bulk's, interpolated between slab centres. A splashed particle or
//            two above the bed lift no column maximum any more.
//   window:  3 d_w from the side walls and the floor and 3 d_w below the surface; the
//            packing fraction is the area of the discs whose centres lie in it over its
//            area. Surface and bulk depend on each other: five passes from the mean of
//            the column tops (each cuts the surface's error about 8-fold).
inline double window_diameter(double d_original) { return kPaperMagnifications.back() * d_original; }

BedStats measure_bed(const DemSystem& s, double d_window = 0.0);

// measure_bed's surface and bulk packing fraction from centres and radii alone, so a
// snapshot read back from disk (analysis/study.cpp) is measured as the pour's bed was.
struct BedShape {
  double height = 0.0;            // m
  double packing_fraction = 0.0;  // 0 when the bed is too thin for the window
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;  // that window, m
  bool in_window(double x, double y) const { return x >= x_lo && x < x_hi && y >= y_lo && y < y_hi; }
};
BedShape measure_bed_shape(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                           double width, double d_window = 0.0);

// The voidage the coupling sees in a bed of disc area fraction phi: pseudo-2D, a sphere's
// volume π/6 d'³ over its disc's area times the depth d' is 2/3 of that area
// (solver/coupling/cfd_dem.hpp).
constexpr double pseudo_2d_voidage(double area_fraction) { return 1.0 - 2.0 / 3.0 * area_fraction; }

}  // namespace spa
