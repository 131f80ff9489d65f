#pragma once
// Cohesive forces between particles: the interface every cohesion law implements and the
// registry that maps a scenario key to a law.
//
// A law gives the attractive force (N, along the line of centres, pulling the pair
// together) between two equal spheres of radius r (m) whose surfaces are a gap h (m) apart
// (h = 0 while they overlap), and the gap beyond which it vanishes (the interaction range
// the neighbour list must cover). Laws that need a contact to exist (a liquid bridge forms
// when the particles touch and lives until it ruptures) say so; the DEM keeps that state
// per pair. Under the SPA model the law sees the ORIGINAL radius and its force is scaled by
// m³ (spa/scaling.hpp); the gap is the representative particles' gap.
//
// Adding a law: one header with a BatchedLaw<Law> subclass that declares its parameters
// (kParams: name, unit, range, meaning), one line in the table in cohesion_model.cpp, and
// its parameters with their defaults in CohesionParams. The scenario schema's [cohesion]
// section is built from the laws' declarations.

#include <memory>
#include <span>
#include <string_view>

#include "../params.hpp"

namespace spa::cohesion {

// Parameters of every law, by name, with their defaults; each law declares and validates
// the ones it uses.
struct CohesionParams {
  double V_hat = 0.01;     // liquid volume per bridge over r³, V̂ (Mikami), -
  double gamma = 0.073;    // surface tension γ, N/m
  double theta = 0.0;      // contact angle θ, rad
  double hamaker = 1e-19;  // Hamaker constant A (van der Waals), J
  double h_min = 4e-10;    // van der Waals gap floor (contact separation), m
  double h_max_over_r = 0.1;  // van der Waals cut-off gap over r, -
};

// A law with its parameter-dependent constants worked out once (the DEM calls it per pair
// per step; logarithms and powers of V̂ do not belong in that loop).
class CohesionLaw {
 public:
  virtual ~CohesionLaw() = default;
  virtual double force(double r, double gap) const = 0;  // attraction, N, >= 0
  // f[q] = force(r[q], gap[q]) for every q: one virtual call for a batch of pairs, so that
  // the DEM's bridge loop runs the law inline (BatchedLaw below gives it).
  virtual void forces(std::span<const double> r, std::span<const double> gap, std::span<double> f) const = 0;
  virtual double range(double r) const = 0;             // largest gap with a force, m
  virtual double contact_force_per_radius() const = 0;  // force(r, 0) / r, N/m (both laws are linear in r)
};

// The base of every law: its batch calls the law's own force() by name, past the virtual
// dispatch, so a law is written once, pair by pair, and inlined in the batch loop.
template <class Law>
class BatchedLaw : public CohesionLaw {
 public:
  void forces(std::span<const double> r, std::span<const double> gap, std::span<double> f) const final {
    const Law& law = static_cast<const Law&>(*this);
    for (std::size_t q = 0; q < f.size(); ++q) f[q] = law.Law::force(r[q], gap[q]);
  }
};

struct CohesionModel {
  std::string_view name;
  std::string_view description;
  std::string_view reference;
  bool forms_on_contact;  // true: acts only on pairs that touched since they last parted
  std::span<const ParamDecl<CohesionParams>> params;  // the ones this law uses
  std::unique_ptr<CohesionLaw> (*make)(const CohesionParams&);
  // Particle–wall pairs (optional, DemConfig's cohesion.walls): by Derjaguin's approximation
  // a sphere of radius r against a plane feels what a pair of equal spheres of radius 2r
  // feels (the same effective radius r), so the DEM evaluates the law at 2r with these
  // parameters: the pair's own with whatever is defined per radius rescaled to 2r, so that
  // the wall bridge holds the same liquid volume and reaches as far as the pair's.
  CohesionParams (*wall_params)(const CohesionParams&);

  void validate(const CohesionParams& p) const { require_params(p, params); }
};

std::span<const CohesionModel> cohesion_models();  // the table; "none" first
const CohesionModel& find_cohesion_model(std::string_view name);  // ParameterError listing the known names

}  // namespace spa::cohesion
