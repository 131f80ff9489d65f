#pragma once
// Van der Waals attraction between equal spheres (Hamaker 1937), sphere–sphere limit for
// gaps small against the radius:
//
//   F = A r / (12 h²),   h = max(gap, h_min),   zero beyond h_max = h_max_over_r · r
//
// A: Hamaker constant (J, ~1e-19 for minerals in air), r: radius (m), h_min: the contact
// separation where the continuum law is capped (~0.4 nm), h_max: cut-off that bounds the
// interaction range. It acts whenever the pair is within range; no contact is needed.

#include <algorithm>

#include "cohesion_model.hpp"

namespace spa::cohesion {

class VanDerWaals final : public BatchedLaw<VanDerWaals> {
 public:
  explicit VanDerWaals(const CohesionParams& p) : a12_(p.hamaker / 12.0), h_min_(p.h_min), h_max_over_r_(p.h_max_over_r) {}

  static constexpr ParamDecl<CohesionParams> kParams[] = {
      {"hamaker", "J", &CohesionParams::hamaker, positive(), "Hamaker constant"},
      {"h_min", "m", &CohesionParams::h_min, positive(), "van der Waals gap floor"},
      {"h_max_over_r", "", &CohesionParams::h_max_over_r, open_closed(0.0, 1.0), "van der Waals cut-off / r"},
  };

  // At 2r the same cut-off gap is half the fraction of the radius (Hamaker's sphere–plane
  // force A r / (6 h²) is then the law at 2r).
  static CohesionParams wall_params(const CohesionParams& p) {
    CohesionParams w = p;
    w.h_max_over_r = 0.5 * p.h_max_over_r;
    return w;
  }

  double force(double r, double gap) const final {
    if (gap > h_max_over_r_ * r) return 0.0;
    const double h = std::max(gap, h_min_);
    return a12_ * r / (h * h);
  }
  double range(double r) const override { return h_max_over_r_ * r; }
  double contact_force_per_radius() const override { return a12_ / (h_min_ * h_min_); }

 private:
  double a12_, h_min_, h_max_over_r_;
};

}  // namespace spa::cohesion
