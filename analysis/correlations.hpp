#pragma once
// Published correlations the verdicts and plots set the simulations against. SI units.
//
//   Wen & Yu (1966):           Re_mf = sqrt(33.7² + 0.0408 Ar) − 33.7,
//                              Ar = d³ ρ_f (ρ_p − ρ_f) g / μ_f²,  u_mf = Re_mf μ_f / (ρ_f d)
//   Davidson & Harrison (1963): u_b = 0.711 sqrt(g D_b), an isolated bubble's rise velocity

#include <cmath>

#include "solver/constants.hpp"

namespace spa::analysis {

inline constexpr double kDavidsonHarrison = 0.711;  // - (the plots draw u_b = 0.711 sqrt(g D_b))

// u_mf of Wen & Yu for particles of diameter d (m) and density rho_p (kg/m^3) in a gas of
// density rho_f (kg/m^3) and viscosity mu_f (Pa s); m/s.
inline double wen_yu_umf(double d, double rho_p, double rho_f, double mu_f) {
  const double ar = d * d * d * rho_f * (rho_p - rho_f) * kGravity / (mu_f * mu_f);
  const double re_mf = std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7;
  return re_mf * mu_f / (rho_f * d);
}

}  // namespace spa::analysis
