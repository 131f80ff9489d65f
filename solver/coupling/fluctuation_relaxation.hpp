#pragma once
// The mobility experiment of issue 28 §5: change how fast the particles move about their
// neighbours and nothing else. Each particle is pulled toward the mean velocity of the
// particles whose centres share its gas cell,
//   F_i = −r m_i (v_i − V_c),   V_c = Σ_c m_j v_j / Σ_c m_j,
// with r > 0 damping the fluctuation about the local mean and r < 0 amplifying it (a
// zero-mean forcing). Σ_c F_i = 0 in every cell at every step, so no cell's momentum, and
// so neither the cell-mean slip nor the gas, is touched where it acts. Alone (no contacts,
// no gas) a fluctuation goes as exp(−r t). With the drag relaxing it at a rate γ, the
// steady fluctuation energy scales as γ / (γ + r): r < 0 must stay well above −γ.
// Rotation is left alone. A mean over a cell with one particle is that particle's own
// velocity, so a lone particle feels nothing.
//
// With a noise σ > 0 (and r > 0) each particle also gets random kicks, the Langevin force of
// an Ornstein–Uhlenbeck process about the cell mean,
//   F_i += m_i (a_i − A_c),   a_i = σ sqrt(2 r / dt) ξ_i,   A_c = Σ_c m_j a_j / Σ_c m_j,
// ξ_i standard normal per component and step: alone a fluctuation then settles at σ per
// component (less the cell mean's share, 1 − m_i / Σ_c m_j), whatever it started from, so
// unlike r < 0 it also moves a jammed bed, which has no fluctuation left to amplify.
// Subtracting A_c keeps every cell's momentum, as above. ξ is a hash of the particle's id,
// the DEM step and the component (splitmix64, Box–Muller): the same kicks at any thread count,
// and after a resume, for the step count set_step() gives it before each batch of steps.
//
// Units: 1/s, s, m, kg, N.

#include <cstdint>
#include <vector>

#include "../dem.hpp"

namespace spa {

struct MobilityConfig {
  double rate = 0.0;   // r, 1/s; 0: off
  double from = 0.0;   // s: the relaxation acts from this time on (the end of the bubbling hold)
  double noise = 0.0;  // σ, m/s: the kicks' target fluctuation per component; 0: none
  bool active() const { return rate != 0.0; }
  // Throws ParameterError for a rate, time or noise that is not finite, a negative time or
  // noise, or a noise without a positive rate (the kicks need the relaxation to settle).
  void validate() const;
};

class FluctuationRelaxation final : public ExternalForce {
 public:
  // Cells of the box [0, width] x [0, height], nx x ny (the gas grid's); dt: the DEM step
  // the kicks are sized for (s; unused without noise).
  FluctuationRelaxation(double rate, double width, double height, int nx, int ny, double noise = 0.0, double dt = 0.0);
  void add_to(const Particles& p, Forces& f) override;
  // The DEM step count of the next add_to; each add_to counts one step on from there.
  void set_step(std::int64_t step) { step_ = step; }

 private:
  double rate_, kick_;  // kick_ = σ sqrt(2 r / dt), m/s²
  double dx_, dy_;
  int nx_, ny_;
  std::int64_t step_ = 0;
  std::vector<double> mass_, mvx_, mvy_, max_, may_;  // per cell, reused
  std::vector<int> cell_;                             // per particle, reused
  std::vector<double> ax_, ay_;                       // per particle kicks, reused
};

}  // namespace spa
