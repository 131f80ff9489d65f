#include "diffusion_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../params.hpp"

namespace spa {

double self_solid_fraction(double d, double depth, double dx, double dy, double bandwidth) {
  const double solid = std::numbers::pi / 6.0 * d * d * d;
  return solid / (depth * std::max(dx * dy, std::numbers::pi * bandwidth * bandwidth));
}

double min_bandwidth(double d, double depth) { return std::sqrt(d * d * d / (6.0 * depth * kMaxSelfSolid)); }

namespace {

// Δτ / (h · w_k) for each control volume of an axis.
std::vector<double> axis_coefficients(const Axis& a, double dtau) {
  std::vector<double> c(static_cast<std::size_t>(a.n));
  for (int k = 0; k < a.n; ++k) {
    const double lo = std::max(a.first_lo + k * a.h, 0.0), hi = std::min(a.first_lo + (k + 1) * a.h, a.length);
    c[static_cast<std::size_t>(k)] = dtau / (a.h * (hi - lo));
  }
  return c;
}

}  // namespace

DiffusionFilter::DiffusionFilter(const Axis& x, const Axis& y, double bandwidth) : nx_(x.n), ny_(y.n) {
  require_in("coupling bandwidth", bandwidth, "m", non_negative());
  if (bandwidth == 0.0) return;
  const double t = 0.25 * bandwidth * bandwidth;
  const double dtau_max = 1.0 / (4.0 / (x.h * x.h) + 4.0 / (y.h * y.h));
  steps_ = static_cast<int>(std::ceil(t / dtau_max));
  const double dtau = t / steps_;
  cx_ = axis_coefficients(x, dtau);
  cy_ = axis_coefficients(y, dtau);
}

void DiffusionFilter::apply(std::vector<double>& field) const {
  if (steps_ == 0) return;
  std::vector<double> in;
  for (int s = 0; s < steps_; ++s) {
    in = field;
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
        const double f = in[k];
        double dx = 0.0, dy = 0.0;
        if (i > 0) dx += in[k - 1] - f;
        if (i + 1 < nx_) dx += in[k + 1] - f;
        if (j > 0) dy += in[k - static_cast<std::size_t>(nx_)] - f;
        if (j + 1 < ny_) dy += in[k + static_cast<std::size_t>(nx_)] - f;
        field[k] = f + cx_[static_cast<std::size_t>(i)] * dx + cy_[static_cast<std::size_t>(j)] * dy;
      }
  }
}

}  // namespace spa
