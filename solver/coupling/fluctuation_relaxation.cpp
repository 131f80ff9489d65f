#include "fluctuation_relaxation.hpp"

#include <algorithm>
#include <cmath>

#include "../params.hpp"

namespace spa {

void MobilityConfig::validate() const {
  require_in("mobility rate", rate, "1/s", finite());
  require_in("mobility start", from, "s", non_negative());
}

FluctuationRelaxation::FluctuationRelaxation(double rate, double width, double height, int nx, int ny)
    : rate_(rate), dx_(width / nx), dy_(height / ny), nx_(nx), ny_(ny) {}

// The cell sums run in index order on one thread: a fixed order, so the same bits at any
// thread count, and O(N) beside the contact forces' O(N · neighbours).
void FluctuationRelaxation::add_to(const Particles& p, Forces& f) {
  const std::size_t n = p.size(), cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  for (auto* a : {&mass_, &mvx_, &mvy_}) a->assign(cells, 0.0);
  cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = std::clamp(static_cast<int>(std::floor(p.x[i] / dx_)), 0, nx_ - 1);
    const int cj = std::clamp(static_cast<int>(std::floor(p.y[i] / dy_)), 0, ny_ - 1);
    const int c = cj * nx_ + ci;
    cell_[i] = c;
    mass_[c] += p.mass[i];
    mvx_[c] += p.mass[i] * p.vx[i];
    mvy_[c] += p.mass[i] * p.vy[i];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(cell_[i]);
    f.fx[i] -= rate_ * p.mass[i] * (p.vx[i] - mvx_[c] / mass_[c]);
    f.fy[i] -= rate_ * p.mass[i] * (p.vy[i] - mvy_[c] / mass_[c]);
  }
}

}  // namespace spa
