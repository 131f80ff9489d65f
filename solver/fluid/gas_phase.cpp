#include "gas_phase.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "../io/binary_blocks.hpp"
#include "../params.hpp"
#include "pressure_solver.hpp"

namespace spa {

double InletTable::at(double t) const {
  if (t <= points.front().first) return points.front().second;
  for (std::size_t k = 1; k < points.size(); ++k)
    if (t <= points[k].first) {
      const auto [t0, u0] = points[k - 1];
      const auto [t1, u1] = points[k];
      return u0 + (u1 - u0) * (t - t0) / (t1 - t0);
    }
  return points.back().second;
}

void InletTable::validate() const {
  if (points.empty()) throw ParameterError("inlet u0(t) table is empty; give at least one (t, u0) point");
  for (std::size_t k = 0; k < points.size(); ++k) {
    require_in("inlet table t[" + std::to_string(k) + "]", points[k].first, "s", non_negative());
    require_in("inlet table u0[" + std::to_string(k) + "]", points[k].second, "m/s", non_negative());
    if (k > 0 && points[k].first <= points[k - 1].first)
      throw ParameterError("inlet table times must increase: t[" + std::to_string(k) + "] = " +
                           std::to_string(points[k].first) + " s after " + std::to_string(points[k - 1].first) + " s");
  }
}

void GasConfig::validate() const {
  require_in("gas W (width)", width, "m", positive());
  require_in("gas H (height)", height, "m", positive());
  require_in("gas nx (cells across)", nx, "", Interval{1.0, 1e5, true, true});
  require_in("gas ny (cells up)", ny, "", Interval{1.0, 1e5, true, true});
  require_in("gas depth", depth, "m", positive());
  require_params(*this, kGasParams);
  require_in("gas max_cfl", max_cfl, "", open_closed(0.0, 1.0));
  inlet.validate();
}


GasPhase::~GasPhase() = default;
GasPhase::GasPhase(GasPhase&&) noexcept = default;

GasPhase::GasPhase(const GasConfig& cfg)
    : cfg_(cfg), nx_(cfg.nx), ny_(cfg.ny), solver_(std::make_unique<PressureSolver>()) {
  cfg_.validate();
  const auto cells = static_cast<std::size_t>(nx_) * ny_;
  u_.assign(static_cast<std::size_t>(nx_ + 1) * ny_, 0.0);
  v_.assign(static_cast<std::size_t>(nx_) * (ny_ + 1), 0.0);
  p_.assign(cells, 0.0);
  eps_.assign(cells, 1.0);
  eps_old_ = eps_;
}

void GasPhase::set_voidage(const std::vector<double>& eps) {
  if (eps.size() != eps_.size()) throw std::invalid_argument("GasPhase::set_voidage: wrong number of cells");
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const double e = eps[cell(i, j)];
      if (!(e > 0.0 && e <= 1.0)) {
        std::ostringstream s;
        s << "voidage " << e << " in gas cell (" << i << ", " << j << ") at x = " << (i + 0.5) * cfg_.dx()
          << " m, y = " << (j + 0.5) * cfg_.dy() << " m is outside (0, 1]: the particles overfill it (cell too "
          << "small for the particles, or a DEM overlap blow-up)";
        throw SimulationError(s.str());
      }
    }
  // The first field has no past: particles placed into a gas at rest did not "arrive"
  // during a step, so no ∂ε/∂t source.
  eps_old_ = voidage_set_ ? eps_ : eps;
  eps_ = eps;
  voidage_set_ = true;
}

double GasPhase::face_voidage_x(int i, int j) const {
  const int l = std::max(i - 1, 0), r = std::min(i, nx_ - 1);
  return 0.5 * (eps_[cell(l, j)] + eps_[cell(r, j)]);
}

double GasPhase::face_voidage_y(int i, int j) const {
  const int b = std::max(j - 1, 0), t = std::min(j, ny_ - 1);
  return 0.5 * (eps_[cell(i, b)] + eps_[cell(i, t)]);
}

namespace {

// First-order upwind: a face carries the value from the side its flux comes from.
double upwind(double flux, double from_low, double from_high) { return flux > 0.0 ? from_low : from_high; }

}  // namespace

// The momentum predictor on one family of faces: û, and d, the coefficient in the
// corrected velocity u = û − d δp/δx.
struct GasPhase::FaceMomentum {
  std::vector<double> hat, d;
};

double GasPhase::cell_voidage(int i, int j) const {
  return eps_[cell(std::clamp(i, 0, nx_ - 1), std::clamp(j, 0, ny_ - 1))];
}

// Voidage at grid node (i, j): mean of the cells around it that exist.
double GasPhase::node_voidage(int i, int j) const {
  return 0.25 * (cell_voidage(i - 1, j - 1) + cell_voidage(i, j - 1) + cell_voidage(i - 1, j) + cell_voidage(i, j));
}

void GasPhase::check_step_limits(double dt) const {
  const double dx = cfg_.dx(), dy = cfg_.dy();
  double cfl = 0.0;
#pragma omp parallel for schedule(static) reduction(max : cfl)
  for (std::size_t f = 0; f < u_.size(); ++f) cfl = std::max(cfl, std::abs(u_[f]) * dt / dx);
#pragma omp parallel for schedule(static) reduction(max : cfl)
  for (std::size_t f = 0; f < v_.size(); ++f) cfl = std::max(cfl, std::abs(v_[f]) * dt / dy);
  const double visc = cfg_.mu_f / cfg_.rho_f * dt / std::pow(std::min(dx, dy), 2);
  if (cfl > cfg_.max_cfl || visc > 0.25) {
    std::ostringstream s;
    s << "gas step dt = " << dt << " s too large at t = " << t_ << " s: convective CFL " << cfl << " (limit "
      << cfg_.max_cfl << "), viscous number " << visc << " (limit 0.25); reduce the fluid time step";
    throw SimulationError(s.str());
  }
}

void GasPhase::replace_inlet(InletTable inlet) {
  inlet.validate();
  cfg_.inlet = std::move(inlet);
}

// Superficial u0 through the distributor, interstitial u0/ε in the bottom cells.
void GasPhase::set_inlet(double u0) {
  for (int i = 0; i < nx_; ++i) v_[yface(i, 0)] = u0 / cell_voidage(i, 0);
}

GasPhase::FaceMomentum GasPhase::predict_u(double dt, const FaceCoupling& coupling) const {
  const double dx = cfg_.dx(), dy = cfg_.dy(), rho = cfg_.rho_f, mu = cfg_.mu_f;
  const bool coupled = !coupling.k_u.empty();
  // Wall faces (i = 0, nx) keep û = d = 0: no flow through them, whatever the pressure.
  std::vector<double> u_hat(u_.size(), 0.0), d_u(u_.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny_; ++j)
    for (int i = 1; i < nx_; ++i) {
      const double uc = u_at(i, j), ue = u_at(i + 1, j), uw = u_at(i - 1, j);
      const double un = j + 1 < ny_ ? u_at(i, j + 1) : uc;  // outlet: zero gradient
      const double us = j > 0 ? u_at(i, j - 1) : -uc;       // distributor: u = 0
      const double fe = rho * cell_voidage(i, j) * 0.5 * (uc + ue);
      const double fw = rho * cell_voidage(i - 1, j) * 0.5 * (uw + uc);
      const double fn = rho * node_voidage(i, j + 1) * 0.5 * (v_at(i - 1, j + 1) + v_at(i, j + 1));
      const double fs = rho * node_voidage(i, j) * 0.5 * (v_at(i - 1, j) + v_at(i, j));
      const double conv = (fe * upwind(fe, uc, ue) - fw * upwind(fw, uw, uc)) / dx +
                          (fn * upwind(fn, uc, un) - fs * upwind(fs, us, uc)) / dy;
      const double diff = mu * ((cell_voidage(i, j) * (ue - uc) - cell_voidage(i - 1, j) * (uc - uw)) / (dx * dx) +
                                (node_voidage(i, j + 1) * (un - uc) - node_voidage(i, j) * (uc - us)) / (dy * dy));
      const std::size_t f = xface(i, j);
      const double e_new = face_voidage_x(i, j);
      const double e_old = 0.5 * (eps_old_[cell(i - 1, j)] + eps_old_[cell(i, j)]);
      const double k = coupled ? coupling.k_u[f] : 0.0, kup = coupled ? coupling.k_up_u[f] : 0.0;
      const double a = rho * e_new + dt * k;
      u_hat[f] = (rho * e_old * uc + dt * (-conv + diff + kup + e_new * rho * cfg_.gx)) / a;
      d_u[f] = dt * e_new / a;
    }
  return {std::move(u_hat), std::move(d_u)};
}

GasPhase::FaceMomentum GasPhase::predict_v(double dt, const FaceCoupling& coupling) const {
  const double dx = cfg_.dx(), dy = cfg_.dy(), rho = cfg_.rho_f, mu = cfg_.mu_f;
  const bool no_slip = cfg_.walls == SideWall::no_slip;
  // Empty coupling vectors mean no particles; all four are filled or none.
  const bool coupled = !coupling.k_u.empty();
  // The inlet faces (j = 0) keep û = d = 0: set_inlet fixes them, and correct_velocities skips them.
  std::vector<double> v_hat(v_.size(), 0.0), d_v(v_.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (int j = 1; j <= ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const bool outlet = j == ny_;
      const double vc = v_at(i, j), vs = v_at(i, j - 1);
      const double vn = outlet ? vc : v_at(i, j + 1);
      const double wall_ghost = no_slip ? -vc : vc;
      const double ve = i + 1 < nx_ ? v_at(i + 1, j) : wall_ghost, vw = i > 0 ? v_at(i - 1, j) : wall_ghost;
      const int ju = outlet ? j - 1 : j;  // x-faces above the node (none above the outlet)
      const double fn = rho * cell_voidage(i, j) * 0.5 * (vc + vn);
      const double fs = rho * cell_voidage(i, j - 1) * 0.5 * (vs + vc);
      const double fe = rho * node_voidage(i + 1, j) * 0.5 * (u_at(i + 1, j - 1) + u_at(i + 1, ju));
      const double fw = rho * node_voidage(i, j) * 0.5 * (u_at(i, j - 1) + u_at(i, ju));
      const double conv = (fn * upwind(fn, vc, vn) - fs * upwind(fs, vs, vc)) / dy +
                          (fe * upwind(fe, vc, ve) - fw * upwind(fw, vw, vc)) / dx;
      const double diff = mu * ((node_voidage(i + 1, j) * (ve - vc) - node_voidage(i, j) * (vc - vw)) / (dx * dx) +
                                (cell_voidage(i, j) * (vn - vc) - cell_voidage(i, j - 1) * (vc - vs)) / (dy * dy));
      const std::size_t f = yface(i, j);
      const double e_new = face_voidage_y(i, j);
      const double e_old = 0.5 * (eps_old_[cell(i, j - 1)] + eps_old_[cell(i, std::min(j, ny_ - 1))]);
      const double k = coupled ? coupling.k_v[f] : 0.0, kup = coupled ? coupling.k_up_v[f] : 0.0;
      const double a = rho * e_new + dt * k;
      v_hat[f] = (rho * e_old * vc + dt * (-conv + diff + kup + e_new * rho * cfg_.gy)) / a;
      d_v[f] = dt * e_new / a;
    }
  return {std::move(v_hat), std::move(d_v)};
}

// The links are ε_face d_face / h²; the outlet face sees p = 0 half a cell up.
FivePointSystem GasPhase::assemble_pressure(double dt, double u0, const FaceMomentum& u, const FaceMomentum& v) const {
  const double dx = cfg_.dx(), dy = cfg_.dy();
  FivePointSystem s(nx_, ny_);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny_; ++j) {
    for (int i = 1; i < nx_; ++i) s.ax[xface(i, j)] = face_voidage_x(i, j) * u.d[xface(i, j)] / (dx * dx);
    if (j > 0)
      for (int i = 0; i < nx_; ++i) s.ay[yface(i, j)] = face_voidage_y(i, j) * v.d[yface(i, j)] / (dy * dy);
    if (j + 1 == ny_)
      for (int i = 0; i < nx_; ++i) s.ay[yface(i, ny_)] = face_voidage_y(i, ny_) * v.d[yface(i, ny_)] / (dy * 0.5 * dy);
    for (int i = 0; i < nx_; ++i) {
      const double flux_e = i + 1 < nx_ ? face_voidage_x(i + 1, j) * u.hat[xface(i + 1, j)] : 0.0;
      const double flux_w = i > 0 ? face_voidage_x(i, j) * u.hat[xface(i, j)] : 0.0;
      const double flux_n = face_voidage_y(i, j + 1) * v.hat[yface(i, j + 1)];
      const double flux_s = j > 0 ? face_voidage_y(i, j) * v.hat[yface(i, j)] : u0;
      s.b[cell(i, j)] =
          -((eps_[cell(i, j)] - eps_old_[cell(i, j)]) / dt + (flux_e - flux_w) / dx + (flux_n - flux_s) / dy);
    }
  }
  return s;
}

void GasPhase::correct_velocities(const FaceMomentum& u, const FaceMomentum& v) {
  const double dx = cfg_.dx(), dy = cfg_.dy();
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny_; ++j)
    for (int i = 1; i < nx_; ++i) {
      const std::size_t f = xface(i, j);
      u_[f] = u.hat[f] - u.d[f] * (p_[cell(i, j)] - p_[cell(i - 1, j)]) / dx;
    }
#pragma omp parallel for schedule(static)
  for (int j = 1; j <= ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const std::size_t f = yface(i, j);
      const double grad = j < ny_ ? (p_[cell(i, j)] - p_[cell(i, j - 1)]) / dy : (0.0 - p_[cell(i, j - 1)]) / (0.5 * dy);
      v_[f] = v.hat[f] - v.d[f] * grad;
    }
}

// One SIMPLE outer iteration, exact here (see the header): predict, solve for p, correct.
void GasPhase::step(double dt, const FaceCoupling& coupling) {
  check_step_limits(dt);
  const double u0 = cfg_.inlet.at(t_ + dt);
  // The predictors read the inlet faces, so they take this step's u0 first.
  set_inlet(u0);
  const FaceMomentum u = predict_u(dt, coupling);
  const FaceMomentum v = predict_v(dt, coupling);
  solver_->solve(assemble_pressure(dt, u0, u, v), p_, t_);
  correct_velocities(u, v);
  t_ += dt;
}

double GasPhase::row_dynamic_pressure(int j) const {
  double sum = 0.0;
  for (int i = 0; i < nx_; ++i) sum += p_[cell(i, j)];
  const double y = (j + 0.5) * cfg_.dy();
  // Remove the gas column's hydrostatic head (p = ρ_f g_y (y − H) when at rest).
  return sum / nx_ - cfg_.rho_f * cfg_.gy * (y - cfg_.height);
}

double GasPhase::pressure_drop(double y) const {
  const double dy = cfg_.dy();
  const double p0 = row_dynamic_pressure(0);
  const double p1 = ny_ > 1 ? row_dynamic_pressure(1) : p0;
  const double inlet = p0 - 0.5 * (p1 - p0);  // linear extrapolation to y = 0
  const double s = std::clamp(y / dy - 0.5, 0.0, static_cast<double>(ny_ - 1));
  const int j = std::min(static_cast<int>(s), ny_ - 1);
  const double frac = s - j;
  const double at_y = j + 1 < ny_ ? (1 - frac) * row_dynamic_pressure(j) + frac * row_dynamic_pressure(j + 1)
                                  : row_dynamic_pressure(j);
  return inlet - at_y;
}

double GasPhase::outflow() const {
  double q = 0.0;
  for (int i = 0; i < nx_; ++i) q += face_voidage_y(i, ny_) * v_[yface(i, ny_)] * cfg_.dx();
  return q;
}

double GasPhase::inflow() const { return cfg_.inlet.at(t_) * cfg_.width; }

}  // namespace spa

namespace spa {

void GasPhase::write_blocks(io::BlockWriter& w) const {
  w.add_scalar("gas.nx", nx_);
  w.add_scalar("gas.ny", ny_);
  w.add_scalar("gas.time", t_);
  w.add_scalar("gas.voidage_set", static_cast<std::int32_t>(voidage_set_));
  w.add("gas.u", u_);
  w.add("gas.v", v_);
  w.add("gas.p", p_);
  w.add("gas.eps", eps_);
  w.add("gas.eps_old", eps_old_);
}

void GasPhase::read_blocks(const io::BlockReader& r) {
  if (r.get_scalar<int>("gas.nx") != nx_ || r.get_scalar<int>("gas.ny") != ny_)
    throw std::runtime_error("'" + r.path() + "': gas grid " + std::to_string(r.get_scalar<int>("gas.nx")) + " x " +
                             std::to_string(r.get_scalar<int>("gas.ny")) + " differs from the configured " +
                             std::to_string(nx_) + " x " + std::to_string(ny_));
  t_ = r.get_scalar<double>("gas.time");
  voidage_set_ = r.get_scalar<std::int32_t>("gas.voidage_set") != 0;
  u_ = r.get<double>("gas.u");
  v_ = r.get<double>("gas.v");
  p_ = r.get<double>("gas.p");
  eps_ = r.get<double>("gas.eps");
  eps_old_ = r.get<double>("gas.eps_old");
}

}  // namespace spa
