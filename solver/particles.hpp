#pragma once
// Particle data as structure-of-arrays. State (what a checkpoint must keep) is separate
// from the per-step force accumulators. Pseudo-2D: particles are spheres that translate
// in x–y and rotate about z.
//
// Indices are not stable: the DEM system reorders particles along its cell grid at each
// neighbour-list rebuild for cache locality. `id` is the stable identity.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace spa {

inline double sphere_mass(double rho_p, double d) { return rho_p * std::numbers::pi / 6.0 * d * d * d; }

struct ParticleSpec {
  double x = 0.0, y = 0.0;    // centre, m
  double d = 0.0;             // contact diameter, m
  double mass = 0.0;          // kg
  double vx = 0.0, vy = 0.0;  // m/s
  double omega = 0.0;         // angular velocity about z, rad/s (counter-clockwise positive)
  std::int32_t tag = 0;       // user label carried with the particle
  double lever = 0.0;         // rotation radius (lever arm, inertia), m; 0: d/2 (see spa/scaling.hpp)
};

struct Particles {
  std::vector<double> x, y;          // m
  std::vector<double> vx, vy;        // m/s
  std::vector<double> omega;         // rad/s
  std::vector<double> radius;        // contact radius, m
  std::vector<double> lever;         // rotation radius: lever arm of contact forces and of I, m
  std::vector<double> mass;          // kg
  std::vector<double> inv_mass;      // 1/kg
  std::vector<double> inv_inertia;   // 1/(kg m^2), solid sphere I = 2/5 M lever^2
  std::vector<std::int32_t> id;      // stable identity, 0..N-1 in insertion order
  std::vector<std::int32_t> tag;

  std::size_t size() const { return x.size(); }
  void push_back(const ParticleSpec& s);
  // Reorders every field: the particle now at i is the one that was at order[i].
  void permute(const std::vector<std::int32_t>& order);
};

// Per-step accumulators: total force (N) and torque about z (N m) on each particle.
struct Forces {
  std::vector<double> fx, fy, torque;
  void resize(std::size_t n) { fx.assign(n, 0.0); fy.assign(n, 0.0); torque.assign(n, 0.0); }
  void permute(const std::vector<std::int32_t>& order);
};

// Applies `order` (new[i] = old[order[i]]) to one array.
template <class T>
void permute_array(std::vector<T>& a, const std::vector<std::int32_t>& order) {
  std::vector<T> out(a.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < order.size(); ++i) out[i] = a[static_cast<std::size_t>(order[i])];
  a.swap(out);
}

}  // namespace spa
