#pragma once
// Probe set-ups shared by the DEM tests: one material, explicit geometry, no randomness
// unless a seed is given.

#include <omp.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "solver/bed.hpp"
#include "solver/dem.hpp"

namespace spa::test {

// The Group D SPA particle of the paper at m = 3: d' = 3 mm, 2650 kg/m^3, k = 800 N/m.
inline constexpr double kD = 3e-3;
inline constexpr double kRho = 2650.0;
inline double kMass() { return sphere_mass(kRho, kD); }

// A config whose dt is `dt_over_tc` of the contact time of two kMass() particles.
inline DemConfig config_for(double e, double mu, double dt_over_tc, double width = 0.1, double height = 0.1,
                            double gy = 0.0) {
  DemConfig c;
  c.width = width;
  c.height = height;
  c.material.e = e;
  c.material.mu = mu;
  c.gy = gy;
  c.dt = dt_over_tc * HookeContact(c.material).contact_time(0.5 * kMass());
  return c;
}

struct CollisionResult {
  double restitution;
  double duration;  // s, touch and separation found by linear interpolation of δ
};

// Two copies of `particle` (its d, mass and lever) meet head-on at ±v0 (m/s) in the middle
// of the box, without gravity; returns the rebound speed ratio and the contact time.
inline CollisionResult head_on(DemConfig cfg, ParticleSpec particle, double v0) {
  cfg.gx = cfg.gy = 0.0;
  DemSystem s(cfg);
  const double d = particle.d, gap = 0.2 * d, xc = 0.5 * cfg.width, yc = 0.5 * cfg.height;
  ParticleSpec a = particle, b = particle;
  a.x = xc - 0.5 * d - gap, a.y = yc, a.vx = v0;
  b.x = xc + 0.5 * d + gap, b.y = yc, b.vx = -v0;
  s.add_particle(a);
  s.add_particle(b);
  auto overlap = [&] { return d - std::abs(s.particles().x[1] - s.particles().x[0]); };
  double t_touch = -1.0, t_leave = -1.0, prev = overlap();
  while (t_leave < 0.0 && s.time() < 1.0) {
    s.step();
    const double now = overlap(), t = s.time();
    if (prev <= 0.0 && now > 0.0) t_touch = t - cfg.dt * now / (now - prev);
    if (t_touch >= 0.0 && prev > 0.0 && now <= 0.0) t_leave = t - cfg.dt * now / (now - prev);
    prev = now;
  }
  const Particles& p = s.particles();
  const std::size_t ia = p.id[0] == 0 ? 0 : 1, ib = 1 - ia;
  return {(p.vx[ib] - p.vx[ia]) / (2.0 * v0), t_leave - t_touch};
}

// Bitwise equality of two particle states, compared by id (indices move with sorting).
inline bool same_state_bitwise(const Particles& a, const Particles& b) {
  if (a.size() != b.size()) return false;
  std::vector<std::size_t> where_b(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) where_b[static_cast<std::size_t>(b.id[i])] = i;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t j = where_b[static_cast<std::size_t>(a.id[i])];
    const double va[5] = {a.x[i], a.y[i], a.vx[i], a.vy[i], a.omega[i]};
    const double vb[5] = {b.x[j], b.y[j], b.vx[j], b.vy[j], b.omega[j]};
    if (std::memcmp(va, vb, sizeof va) != 0) return false;
  }
  return true;
}

// Runs f with the given number of OpenMP threads, restoring the previous setting.
template <class F>
auto with_threads(int n, F&& f) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(n);
  auto result = f();
  omp_set_num_threads(before);
  return result;
}

}  // namespace spa::test
