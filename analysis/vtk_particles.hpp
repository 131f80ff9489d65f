#pragma once
// Particle snapshots, written by the runner for ParaView and read back for the report's bed
// pictures: VTK legacy POLYDATA, ASCII (a person can read it), one vertex per particle,
// with point data velocity (m/s), diameter (m, the representative d'), half_set (0 lower,
// 1 upper) and field data m (magnification) and TIME (s). Written atomically.
//
// The reader takes only that format: sections are recognised by keyword in any order,
// vertices and the z of points and velocities are skipped, and anything else is an error
// rather than a guess.

#include <string>
#include <vector>

#include "solver/particles.hpp"

namespace spa::analysis {

void write_particles_vtk(const std::string& path, const Particles& p, int m, double time);

struct ParticleSnapshot {
  double time = 0.0;                // s
  int m = 1;                        // SPA magnification, -
  std::vector<double> x, y, d;      // centre and representative diameter d', m
  std::vector<double> vx, vy;       // velocity, m/s
  std::vector<int> half_set;        // 0 lower, 1 upper
};

// Throws spa::ParameterError whose message starts with the path and says what is wrong
// (a missing section, a count that disagrees with POINTS, an unreadable or non-finite
// number, a half_set other than 0 or 1, d' <= 0).
ParticleSnapshot read_particles_vtk(const std::string& path);

// TIME of a snapshot from its first lines, without reading the particles.
double particles_vtk_time(const std::string& path);

// The bulk voidage of a snapshot's bed in a box bed_width wide, measured as the pour's bed
// is (solver/bed.hpp measure_bed_shape: 3 d_window from walls, bottom and surface, the
// surface from the area-fraction profile; pseudo-2D), NaN when the bed is too thin for
// that window. d_window: window_diameter(d) of the original d, the same region for every m.
double bulk_voidage(const ParticleSnapshot& s, double bed_width, double d_window);

// The bulk of a snapshot's bed in that window, NaN throughout where bulk_voidage is NaN:
// its voidage, and what it does not tell, how connected and how mobile the bed is.
struct Bulk {
  double voidage = 0.0;
  // Contacts per particle (partners anywhere): when on the way down a bed's contact
  // network forms. Touching: centres closer than the sum of the radii, to 1e-6 of it, so a
  // lattice of touching discs counts (a bed's overlaps are 1e-5 d' and more).
  double coordination = 0.0;
  // The rms of the particles' velocity about their mean, over d' (1/s): how many of its own
  // diameters a particle still moves per second, and so whether a settling bed can still
  // rearrange (studies/findings.md, section 7). SPA keeps the gas's velocities, so at one
  // fluctuation in m/s a representative moves m times fewer of its own diameters. It is m
  // times smaller by construction at one fluctuation in m/s, and it counts a mean flow that
  // varies across the window (a compacting bed's) as fluctuation: it shows how a bed moves
  // in its own size, not that its particles move less.
  double v_over_d = 0.0;
  // The velocity fluctuation in m/s about the local mean: the rms about the mean of each
  // square cell 2 d_window wide (12 d, the same cells at every m, at least ~4
  // representatives at m = 6), pooled with n − 1 per cell. What v'/d' cannot tell: whether
  // the particles of two beds move alike in m/s once the bed-scale flow is taken out.
  double v_prime = 0.0;
  // The hexagonal order of the bed's packing (issue 28 §6: the pseudo-2D voidage reaches the
  // paper's 0.39 only near hexagonal order). Neighbours: centres within kOrderShell of
  // contact, between the first shell of a triangular lattice (at contact) and its second
  // (1.73 d'). psi6: the mean over the particles of |ψ6_j|, ψ6_j = (1/n_j) Σ_k exp(6 i θ_jk)
  // over j's n_j neighbours (1 on a perfect lattice, whatever its orientation; 0 for a
  // particle without neighbours); six_share: the share with exactly six neighbours.
  double psi6 = 0.0;
  double six_share = 0.0;
};
inline constexpr double kOrderShell = 1.2;  // neighbour reach over the sum of the radii
Bulk measure_bulk(const ParticleSnapshot& s, double bed_width, double d_window);

}  // namespace spa::analysis
