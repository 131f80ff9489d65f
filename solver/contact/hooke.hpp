#pragma once
// Linear spring–dashpot contact with tangential history and Coulomb sliding
// (Cundall & Strack 1979; the paper's eqs 4–7).
//
//   normal:      F_n = k_n δ + η_n δ̇                      (repulsive when positive)
//   tangential:  F_t = −k_t ξ − η_t v_t,  ξ = ∫ v_t dt over the contact's life
//   sliding:     |F_t| ≤ μ |F_n|; when exceeded F_t = μ |F_n| sign(F_t) and the spring is
//                reset to carry exactly that force (ξ = −F_t / k_t), eq 6.
//
// δ: overlap (m), δ̇: its rate (m/s), v_t: tangential slip velocity at the contact point
// (m/s), ξ: tangential spring elongation (m). Same law for particle pairs and for walls
// (a wall is a partner of infinite mass).
//
// Damping from the restitution coefficient e: for a linear oscillator of effective mass
// m_eff the normal restitution is e = exp(−π ζ / sqrt(1 − ζ²)), so
//   ζ = −ln e / sqrt(π² + ln² e),  η_n = 2 ζ sqrt(m_eff k_n).
// The tangential dashpot uses the same η (the paper writes one η in eqs 4 and 5).
// Contact duration (time from touch to separation): t_c = π / sqrt(k_n/m_eff − (η_n/2m_eff)²).
//
// Default k_t = 2/7 k_n: for solid spheres the tangential contact oscillation then has the
// normal one's frequency, so the time step limit set by t_c also covers the tangential
// spring (Schäfer, Dippel & Wolf 1996).

#include <cmath>
#include <numbers>
#include <string>

#include "../params.hpp"

namespace spa {

// Defaults: the paper's Table 1 (k = 800 N/m, e = 0.9, μ = 0.3).
struct ContactMaterial {
  double k_n = 800.0;             // normal spring stiffness, N/m
  double kt_over_kn = 2.0 / 7.0;  // tangential / normal stiffness, -
  double e = 0.9;                 // normal restitution coefficient, -
  double mu = 0.3;                // Coulomb friction coefficient, -

  // Throws ParameterError naming the first value outside its range.
  void validate() const;
};

// The law's parameters as a scenario sets them ([contact] section), in scenario order.
inline constexpr ParamDecl<ContactMaterial> kContactParams[] = {
    {"k_n", "N/m", &ContactMaterial::k_n, positive(), "normal spring stiffness"},
    {"e", "", &ContactMaterial::e, open_closed(0.0, 1.0), "restitution coefficient"},
    {"mu", "", &ContactMaterial::mu, non_negative(), "friction coefficient"},
    {"kt_over_kn", "", &ContactMaterial::kt_over_kn, open_closed(0.0, 1.0), "tangential/normal stiffness"},
};

struct ContactKinematics {
  double overlap;       // δ > 0 when touching, m
  double overlap_rate;  // δ̇, m/s
  double slip;          // v_t, m/s
};

struct ContactForce {
  double normal;      // F_n, N, along the line of centres, pushing the partners apart
  double tangential;  // F_t, N, along the tangent, acting on the first partner
  double history;     // ξ after this step, m
};

struct HookeContact {
  double k_n;
  double k_t;
  double mu;
  double zeta;  // damping ratio from e

  explicit HookeContact(const ContactMaterial& m);

  static double damping_ratio(double e) {
    const double l = std::log(e);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  }
  // Normal (and tangential) damping for effective mass m_eff = m_i m_j/(m_i + m_j), or
  // m_i against a wall (kg); N s/m.
  double eta(double m_eff) const { return 2.0 * zeta * std::sqrt(m_eff * k_n); }
  double contact_time(double m_eff) const {
    const double w0 = std::sqrt(k_n / m_eff);
    return std::numbers::pi / (w0 * std::sqrt(1.0 - zeta * zeta));
  }

  // One step of the contact law. eta = eta(m_eff) is a constant of the pair, passed in so
  // the force loop need not recompute a square root per contact; xi is the history before
  // the step and dt the step (s).
  // Both outcomes of the sliding test are computed and one is selected: without a branch
  // the contact loop runs a vector of pairs at a time (dem.cpp's PairLaw).
  ContactForce force(const ContactKinematics& c, double eta_pair, double xi, double dt) const {
    const double f_n = k_n * c.overlap + eta_pair * c.overlap_rate;
    const double xi_stick = xi + c.slip * dt;
    const double f_stick = -k_t * xi_stick - eta_pair * c.slip;
    const double f_max = mu * std::abs(f_n);
    const double f_slide = std::copysign(f_max, f_stick);
    const double xi_slide = -f_slide / k_t;
    const bool slides = std::abs(f_stick) > f_max;
    return {f_n, slides ? f_slide : f_stick, slides ? xi_slide : xi_stick};
  }

  // Elastic energy stored in a contact (J).
  double elastic_energy(double overlap, double xi) const {
    return 0.5 * k_n * overlap * overlap + 0.5 * k_t * xi * xi;
  }
};

}  // namespace spa
