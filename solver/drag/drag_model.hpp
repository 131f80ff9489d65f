#pragma once
// Gas–particle drag: the interface every drag law implements, and the registry that maps
// a scenario file's key to a law.
//
// A law returns the momentum-exchange coefficient β (kg m^-3 s^-1). The drag on ONE
// particle is
//   F_fp = β V_p (u − v) / (1 − ε),   V_p = π d_p³ / 6,
// so the drag per unit bed volume is β (u − v), which is what the gas momentum equation
// receives. u: interstitial gas velocity, v: particle velocity (m/s).
//
// β itself carries no direction: the laws see only |u − v|. β → 0 as ε → 1 (no solids)
// while β / (1 − ε) stays finite, so a caller forming F_fp at ε = 1 exactly must use the
// law's single-particle limit rather than divide 0 by 0.
//
// Input checks live in validate(), not in beta(): beta() is called per particle per step,
// and a scenario's ranges are fixed at set-up, so they are checked once there.
//
// Adding a law: one header (+ cpp if needed) with a struct exposing `static double
// beta(const DragInput&)`, and one line in the table in drag_model.cpp. Nothing registers
// itself; that table is the single list of laws.

#include <span>
#include <string_view>

namespace spa::drag {

struct DragInput {
  double eps;    // local voidage ε at the particle, (0, 1]
  double d_p;    // particle diameter the law uses, m (under the SPA model: the ORIGINAL d, not d' = m d)
  double mu_f;   // gas viscosity, Pa s
  double rho_f;  // gas density, kg/m^3
  double slip;   // |u − v| >= 0: interstitial gas velocity minus particle velocity, magnitude, m/s
};

// Momentum-exchange coefficient β, kg m^-3 s^-1. Assumes validate(in) has passed.
using BetaFunction = double (*)(const DragInput&);

struct DragModel {
  std::string_view name;         // key in scenario files, e.g. "ergun_wen_yu"
  std::string_view description;  // one line
  std::string_view reference;    // authors, year, journal, equation
  BetaFunction beta;
};

// Throws spa::ParameterError naming the first field outside its range:
// eps in (0, 1], d_p > 0, mu_f > 0, rho_f > 0, slip in [0, inf); NaN and inf are rejected.
void validate(const DragInput& in);

// The one static table, in a fixed order (the first entry is the default law).
std::span<const DragModel> drag_models();

// Throws spa::ParameterError "unknown drag '<name>'; known: <name>, <name>, ...".
const DragModel& find_drag_model(std::string_view name);

// The drag relaxation time of a particle in a bed of voidage eps, at zero slip, s:
// tau = rho_p (1 − ε) / β, since F_fp = β V_p (u − v) / (1 − ε) acts on the mass rho_p V_p.
// Under SPA β sees the original d and the mass scales with the drag, so tau is the same at
// every m, while the representative's free-fall time over its own size, sqrt(d'/g), grows
// as sqrt(m): their ratio is one thing SPA does not keep (studies/findings.md, section 7).
double relaxation_time(const DragModel& law, double eps, double d_p, double rho_p, double mu_f, double rho_f);

// The pressure gradient across a uniform bed at rest of voidage eps with gas at superficial
// velocity u0 >= 0 through it, Pa/m: the gas's momentum equation carries −ε∇p, so at rest
// ε (−dp/dy) = β u with the interstitial u = u0 / ε. On Ergun's branch this is Ergun's
// equation, 150 μ_f (1 − ε)² u0 / (ε³ d²) + 1.75 ρ_f (1 − ε) u0² / (ε³ d).
double static_bed_gradient(const DragModel& law, double eps, double d_p, double mu_f, double rho_f, double u0);

}  // namespace spa::drag
