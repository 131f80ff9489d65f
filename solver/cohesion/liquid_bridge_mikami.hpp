#pragma once
// Liquid-bridge force between equal spheres, the regression of Mikami, Kamiya & Horio 1998
// (Chem. Eng. Sci. 53:1927), the paper's eqs 8–9:
//
//   F = π γ r · F̂,   F̂ = exp(A ĥ + B) + C,   ĥ = h / r,   V̂ = V / r³
//   A = −1.1 V̂^−0.53
//   B = (−0.148 ln V̂ − 0.96) θ² − 0.0082 ln V̂ + 0.48
//   C = 0.0018 ln V̂ + 0.078
//   rupture at ĥ_c = (1 + 0.5 θ) V̂^(1/3)          (Lian, Thornton & Adams 1993)
//
// Natural logarithms throughout. The coefficients are also printed as −0.34, −0.019 and
// 0.0042 "ln": that is the same fit written with log10 (0.148 · ln 10 = 0.34), so using
// those numbers with ln gives a different, wrong force. Check value: V̂ = 0.01, θ = 0,
// ĥ = 0 gives F̂ = exp(0.5178) + 0.0697 = 1.748. The rupture distance is Lian's form (as
// in LIGGGHTS and Soulié et al.); Mikami's own fit (0.62 θ + 0.99) V̂^0.34 differs by a few
// percent at V̂ = 0.01. Valid for V̂ ≈ 1e-4 – 1e-1 and θ ≤ 50°.
//
// r: radius (m), h: surface gap (m, 0 at contact), γ: surface tension (N/m), θ: contact
// angle (rad); F in N, attractive.

#include <cmath>
#include <numbers>

#include "cohesion_model.hpp"

namespace spa::cohesion {

class LiquidBridgeMikami final : public BatchedLaw<LiquidBridgeMikami> {
 public:
  explicit LiquidBridgeMikami(const CohesionParams& p)
      : pi_gamma_(std::numbers::pi * p.gamma),
        a_(-1.1 * std::pow(p.V_hat, -0.53)),
        b_((-0.148 * std::log(p.V_hat) - 0.96) * p.theta * p.theta - 0.0082 * std::log(p.V_hat) + 0.48),
        c_(0.0018 * std::log(p.V_hat) + 0.078),
        h_c_hat_(rupture_hat(p.V_hat, p.theta)) {}

  // F̂(ĥ) from the regression, evaluated from scratch (for tests and one-off use).
  static double force_hat(double V_hat, double theta, double h_hat) { return LiquidBridgeMikami({.V_hat = V_hat, .theta = theta}).hat(h_hat); }
  static double rupture_hat(double V_hat, double theta) { return (1.0 + 0.5 * theta) * std::cbrt(V_hat); }

  // The regression's range of validity (V̂, θ ≤ 50°) bounds the accepted values.
  static constexpr ParamDecl<CohesionParams> kParams[] = {
      {"V_hat", "", &CohesionParams::V_hat, closed(1e-4, 0.1), "liquid bridge volume / r^3"},
      {"gamma", "N/m", &CohesionParams::gamma, positive(), "surface tension"},
      {"theta", "rad", &CohesionParams::theta, closed(0.0, 0.873), "contact angle"},
  };

  // A wall bridge holds the same liquid volume V = V̂ r³ as a pair's: at 2r that is V̂/8.
  // It then ruptures at the same gap (ĥ_c ∝ V̂^(1/3)) and, at contact, pulls twice as
  // hard (F̂(0) = 1.77 at V̂/8 = 0.00125 against 1.75 at 0.01, on twice the radius), the
  // sphere–plane capillary force of twice the sphere–sphere one.
  static CohesionParams wall_params(const CohesionParams& p) {
    CohesionParams w = p;
    w.V_hat = p.V_hat / 8.0;
    return w;
  }

  double force(double r, double gap) const final {
    const double h_hat = gap / r;
    return h_hat > h_c_hat_ ? 0.0 : pi_gamma_ * r * hat(h_hat);
  }
  double range(double r) const override { return h_c_hat_ * r; }
  double contact_force_per_radius() const override { return pi_gamma_ * hat(0.0); }

 private:
  double hat(double h_hat) const { return std::exp(a_ * h_hat + b_) + c_; }
  double pi_gamma_, a_, b_, c_, h_c_hat_;
};

}  // namespace spa::cohesion
