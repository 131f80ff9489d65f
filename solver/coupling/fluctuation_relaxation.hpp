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
// Units: 1/s, s, m, kg, N.

#include <vector>

#include "../dem.hpp"

namespace spa {

struct MobilityConfig {
  double rate = 0.0;  // r, 1/s; 0: off
  double from = 0.0;  // s: the relaxation acts from this time on (the end of the bubbling hold)
  bool active() const { return rate != 0.0; }
  void validate() const;  // throws ParameterError for a rate or time that is not finite, or a negative time
};

class FluctuationRelaxation final : public ExternalForce {
 public:
  // Cells of the box [0, width] x [0, height], nx x ny (the gas grid's).
  FluctuationRelaxation(double rate, double width, double height, int nx, int ny);
  void add_to(const Particles& p, Forces& f) override;

 private:
  double rate_;
  double dx_, dy_;
  int nx_, ny_;
  std::vector<double> mass_, mvx_, mvy_;  // per cell, reused
  std::vector<int> cell_;                 // per particle, reused
};

}  // namespace spa
