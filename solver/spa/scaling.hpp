#pragma once
// The similar particle assembly (SPA) model of the paper ("Derivation of the SPA model",
// eqs 10–14): a representative particle of diameter d' = m d stands for the original
// particles in a sphere m times larger.
//
//   spa   — contact detection and bed geometry use d'; every interaction force (contact,
//           drag, pressure gradient, cohesion) is computed with the ORIGINAL particle's
//           properties and multiplied by m³ (eq 13); the mass is m³ M. Accelerations, hence
//           velocities, then match the original system (eq 14, v' = v).
//   naive — big particles with their own physics: d' everywhere (the control case the SPA
//           must beat; e.g. its u_mf follows Wen–Yu for d', not d).
//
// Rotation (paper, end of "Homogeneous fluidization"): with `original`, the lever arm and
// the moment of inertia use the original radius r = r'/m, I' = m³ · 2/5 M r², so angular
// accelerations match the original; with `representative` they use r', which slows the
// angular acceleration m-fold. Only meaningful in spa mode (naive always uses r').
//
// This is the one place the scaling lives. A force law is evaluated at law_diameter() and
// its result multiplied by force_factor(); what that means per family:
//   contact: the Hooke law with k_n' = m³ k_n (same e, μ, k_t/k_n): damping from e with
//            the representative masses is then m³ times the original pair's, and the
//            contact time equals the original's (t_c ∝ sqrt(M/k));
//   drag:    F' = m³ · β(d) V_p(d) (u − v)/(1 − ε), i.e. β with the original d and the
//            representative volume V_p' = m³ V_p(d);
//   cohesion: m³ F(r = d/2, h), h per BridgeGap below (m² F per BridgeStress, for pairs or walls).
//
// The gap a cohesion law sees (the paper does not say; SPEC §7), for a representative pair
// whose surfaces are h' apart:
//   representative — h = h'. Rupture at the same absolute gap ĥ_c r for every m, so at a
//           strain h'/d' m times smaller than the original pair's: at bed scale wet SPA
//           beds break m times more easily. The work to part a bridge is m³ the original's
//           on m³ the mass, so the capture velocity (the parting speed a bridge just holds)
//           equals the original's, as v' = v asks of every other force.
//   scaled — h = h'/m, geometrically similar: rupture at the same fraction of d' as the
//           original (h' = ĥ_c r'), the same bed-scale strain. The force acts over an m
//           times longer gap, so the work is m⁴ the original's and the capture velocity
//           √m times the original's: stickier collisions.
// Naive beds have no original particle: their law sees their own gap and radius.

#include <array>
#include <string>
#include <string_view>

#include "../contact/hooke.hpp"
#include "../dem.hpp"
#include "../particles.hpp"

namespace spa {

// The magnifications the paper compares (m = 1 is the original bed), in increasing order:
// the study matrix, the bands' m and the plots' curves are all this ladder.
inline constexpr std::array<int, 3> kPaperMagnifications{1, 3, 6};

enum class SpaMode { spa, naive };
enum class RotationFrom { original, representative };

// The modes by name, as run folders, `all --controls` and the report spell them. Every mode
// but spa is a control arm of the study matrix: a coarse bed the harness must tell from SPA.
struct SpaModeRow {
  std::string_view name;
  SpaMode mode;
  std::string_view description;
};
inline constexpr std::array kSpaModes{
    SpaModeRow{"spa", SpaMode::spa, "similar particle assembly: forces of the original particle, times m^3"},
    SpaModeRow{"naive", SpaMode::naive, "big particles with their own physics (d' everywhere): the negative control"},
};
std::string_view mode_name(SpaMode mode);

enum class BridgeGap { representative, scaled };
struct BridgeGapRow {
  std::string_view name;
  BridgeGap gap;
  std::string_view description;
};
inline constexpr std::array kBridgeGaps{
    BridgeGapRow{"representative", BridgeGap::representative,
                 "the pair's own gap h': rupture at the original's absolute gap (capture velocity kept)"},
    BridgeGapRow{"scaled", BridgeGap::scaled, "h'/m: rupture at the original's strain (capture velocity sqrt(m) larger)"},
};
// The row named `name` (registry.hpp's lookup); ParameterError naming `origin` and the known names otherwise.
BridgeGap parse_bridge_gap(std::string_view name, const std::string& origin);

// How a representative particle's bridges scale against the stress they carry across a
// plane (SPEC §7; the paper scales every force by m³ and keeps its walls dry). A plane of
// area A cuts A / d'² representative bridges, m² fewer than original ones, in 3D and in
// the pseudo-2D bed (one layer d' deep) alike; so does a wall. For the pairs
// (cohesion.pair_bridges) and the wet walls (cohesion.wall_bridges) apart:
//   m3 — m³ the law (eq 13, the particle's acceleration kept): the adhesion stress, the
//        bed's tensile strength or the wall's hold, is m times the original's, and so is
//        its pull relative to the bed's weight (the weight per area is the same at every
//        m). Measured: the wet plug's rise slows with m under wet walls, and the SPA plugs
//        do not break where the original's does (studies/findings.md, section 5).
//   m2 — m² the law: the adhesion stress equals the original's, so a plane or a wall holds
//        the SPA bed as it holds the original; a single bridge is m times weaker on m³ the
//        mass, so a pair's capture velocity is 1/√m the original's.
enum class BridgeStress { m3, m2 };
struct BridgeStressRow {
  std::string_view name;
  BridgeStress rule;
  std::string_view description;
};
inline constexpr std::array kBridgeStress{
    BridgeStressRow{"m3", BridgeStress::m3, "m^3 the law (eq 13): the adhesion stress across a plane m times the original's"},
    BridgeStressRow{"m2", BridgeStress::m2, "m^2 the law: the adhesion stress across a plane equal to the original's"},
};
BridgeStress parse_bridge_stress(std::string_view name, const std::string& origin);

struct SpaScaling {
  int m = 1;                                    // magnification, integer >= 1
  SpaMode mode = SpaMode::spa;
  RotationFrom rotation = RotationFrom::original;

  void validate() const;

  // Diameter a force law sees for a particle of representative diameter d_rep (m).
  double law_diameter(double d_rep) const { return mode == SpaMode::spa ? d_rep / m : d_rep; }
  // Factor on a force computed at law_diameter: m³ in spa mode, 1 in naive mode.
  double force_factor() const { return mode == SpaMode::spa ? static_cast<double>(m) * m * m : 1.0; }
  // Lever arm and inertia radius over the contact radius r'.
  double rotation_ratio() const {
    return mode == SpaMode::spa && rotation == RotationFrom::original ? 1.0 / m : 1.0;
  }
  // The contact law of the representative particles from the original material.
  ContactMaterial contact(const ContactMaterial& original) const;
  // The cohesion of the representative particles: the named law with the original radius
  // (r'/m), the gap per `gap`, its force scaled per `pairs` and the wall's per `walls`, or
  // the big particles' own in naive mode.
  CohesionConfig cohesion(const std::string& model, const cohesion::CohesionParams& params,
                          BridgeGap gap = BridgeGap::representative, BridgeStress walls = BridgeStress::m3,
                          BridgeStress pairs = BridgeStress::m3) const;
  // A representative particle at (x, y) standing for originals of diameter d (m) and density
  // rho_p: diameter m d, mass m³ M (both modes), rotation radius per `rotation`.
  ParticleSpec particle(double x, double y, double d, double rho_p) const;

  std::string describe() const;  // "spa m=3 rotation=original"
};

}  // namespace spa
