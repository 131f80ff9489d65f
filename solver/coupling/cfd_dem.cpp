#include "cfd_dem.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "../io/binary_blocks.hpp"
#include "../params.hpp"

namespace spa {

void CouplingConfig::validate() const {
  drag::find_drag_model(drag);
  spa.validate();
  require_in("dem_substeps (DEM steps per gas step)", dem_substeps, "", Interval{1.0, 1e6, true, true});
  require_in("probe_height", probe_height, "m", finite());
  require_in("bandwidth (averaging length of the coupling)", bandwidth, "m", non_negative());
  mobility.validate();
}

namespace {

struct Grids {
  Axis cell_x, face_x, cell_y, face_y;
  explicit Grids(const GasConfig& g)
      : cell_x{0.0, g.dx(), g.nx, g.width},
        face_x{-0.5 * g.dx(), g.dx(), g.nx + 1, g.width},
        cell_y{0.0, g.dy(), g.ny, g.height},
        face_y{-0.5 * g.dy(), g.dy(), g.ny + 1, g.height} {}
};

}  // namespace

CfdDem::CfdDem(DemSystem dem, const GasConfig& gas, const CouplingConfig& coupling)
    : dem_(std::move(dem)), gas_(gas), cfg_(coupling), drag_(&drag::find_drag_model(coupling.drag)), force_(*this) {
  cfg_.validate();
  const DemConfig& d = dem_.config();
  if (std::abs(d.width - gas.width) > 1e-12 * d.width || std::abs(d.height - gas.height) > 1e-12 * d.height) {
    std::ostringstream s;
    s << "gas box " << gas.width << " x " << gas.height << " m differs from the particle box " << d.width << " x "
      << d.height << " m";
    throw ParameterError(s.str());
  }
  const Particles& p = dem_.particles();
  const double d_max = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  if (footprint_side(d_max) > std::min(gas.dx(), gas.dy())) {
    std::ostringstream s;
    s << "gas cells " << gas.dx() << " x " << gas.dy() << " m are smaller than a particle's footprint ("
      << footprint_side(d_max) << " m for d = " << d_max << " m); use at most "
      << static_cast<int>(gas.width / footprint_side(d_max)) << " x " << static_cast<int>(gas.height / footprint_side(d_max))
      << " cells";
    throw ParameterError(s.str());
  }
  if (cfg_.bandwidth > 0.0) {
    const double phi = self_solid_fraction(d_max, gas.depth, gas.dx(), gas.dy(), cfg_.bandwidth);
    if (phi > kMaxSelfSolid) {
      std::ostringstream s;
      s << "coupling bandwidth " << cfg_.bandwidth << " m is too narrow for d = " << d_max << " m: a lone particle would see "
        << phi << " of its own solid (at most " << kMaxSelfSolid << ", coupling/diffusion_filter.hpp); use at least "
        << std::setprecision(3) << min_bandwidth(d_max, gas.depth) << " m";
      throw ParameterError(s.str());
    }
    const Grids grids(gas);
    filters_ = {DiffusionFilter(grids.cell_x, grids.cell_y, cfg_.bandwidth),
                DiffusionFilter(grids.face_x, grids.cell_y, cfg_.bandwidth),
                DiffusionFilter(grids.cell_x, grids.face_y, cfg_.bandwidth)};
  }
  const std::size_t n = p.size();
  for (auto* a : {&eps_p_, &c_p_, &ug_x_, &ug_y_, &fp_x_, &fp_y_, &v_x_, &v_y_}) a->assign(n, 0.0);
  std::fill(eps_p_.begin(), eps_p_.end(), 1.0);
  dem_.add_external_force(force_);
  if (cfg_.mobility.active()) {
    if (std::abs(cfg_.mobility.rate) * d.dt > 0.1) {
      std::ostringstream s;
      s << "mobility rate " << cfg_.mobility.rate << " 1/s is too fast for the DEM step " << d.dt
        << " s (|rate| dt at most 0.1; fluctuation_relaxation.hpp)";
      throw ParameterError(s.str());
    }
    relaxation_.emplace(cfg_.mobility.rate, gas.width, gas.height, gas.nx, gas.ny, cfg_.mobility.noise, d.dt);
  }
}

double particle_drag_coefficient(const drag::DragModel& law, const SpaScaling& spa, double eps, double d_rep,
                                 double mu_f, double rho_f, double slip) {
  const double d_law = spa.law_diameter(d_rep);
  const double v_law = std::numbers::pi / 6.0 * d_law * d_law * d_law;
  return spa.force_factor() * law.beta({eps, d_law, mu_f, rho_f, slip}) * v_law / (1.0 - eps);
}

namespace {
constexpr const char* kMagic = "spa-validate CFD-DEM checkpoint v1";
}  // namespace

void CfdDem::save_checkpoint(const std::string& path) const {
  io::BlockWriter w(kMagic);
  write_blocks(w);
  w.write_atomically(path);
}

std::unique_ptr<CfdDem> CfdDem::load_checkpoint(const std::string& path, const GasConfig& gas,
                                                const CouplingConfig& coupling) {
  return from_blocks(io::BlockReader(path, kMagic), gas, coupling);
}

void CfdDem::write_blocks(io::BlockWriter& w) const {
  dem_.write_blocks(w);
  gas_.write_blocks(w);
  w.add("coupling.eps_p", eps_p_);
  w.add("coupling.c_p", c_p_);
  w.add("coupling.ug_x", ug_x_);
  w.add("coupling.ug_y", ug_y_);
  w.add("coupling.fp_x", fp_x_);
  w.add("coupling.fp_y", fp_y_);
  w.add("coupling.v_x", v_x_);
  w.add("coupling.v_y", v_y_);
  w.add("coupling.pressure_history", pressure_history_);
}

std::unique_ptr<CfdDem> CfdDem::from_blocks(const io::BlockReader& r, const GasConfig& gas,
                                            const CouplingConfig& coupling) {
  const std::string& path = r.path();
  auto s = std::make_unique<CfdDem>(DemSystem::from_blocks(r), gas, coupling);
  s->gas_.read_blocks(r);
  s->eps_p_ = r.get<double>("coupling.eps_p");
  s->c_p_ = r.get<double>("coupling.c_p");
  s->ug_x_ = r.get<double>("coupling.ug_x");
  s->ug_y_ = r.get<double>("coupling.ug_y");
  s->fp_x_ = r.get<double>("coupling.fp_x");
  s->fp_y_ = r.get<double>("coupling.fp_y");
  s->v_x_ = r.get<double>("coupling.v_x");
  s->v_y_ = r.get<double>("coupling.v_y");
  s->pressure_history_ = r.get<PressureSample>("coupling.pressure_history");
  for (const auto* a : {&s->c_p_, &s->ug_x_, &s->ug_y_, &s->fp_x_, &s->fp_y_, &s->v_x_, &s->v_y_})
    if (a->size() != s->eps_p_.size() || a->size() != s->dem_.particles().size())
      throw std::runtime_error("'" + path + "': coupling arrays do not match the particles");
  return s;
}

void CfdDem::step() {
  step_gas();
  step_particles();
}

void CfdDem::step_gas() {
  exchange();
  gas_.step(fluid_dt(), faces_);
  interpolate_gas();
  pressure_history_.push_back({gas_.time(), gas_.config().inlet.at(gas_.time()), gas_.pressure_drop(probe_height())});
}

double CfdDem::probe_height() const { return cfg_.probe_height > 0.0 ? cfg_.probe_height : gas_.config().height; }

void CfdDem::step_particles() {
  if (relaxation_ && !relaxing_ && time() >= cfg_.mobility.from) {
    dem_.add_external_force(*relaxation_);
    relaxing_ = true;
  }
  if (relaxing_) relaxation_->set_step(dem_.steps());
  dem_.run(cfg_.dem_substeps);
}

namespace {

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Control volume of face k of n + 1 faces along an axis: half volumes on the boundary, m^3.
double face_volume(int k, int n, const GasConfig& g) { return (k == 0 || k == n ? 0.5 : 1.0) * g.dx() * g.dy() * g.depth; }

// Σ over the (up to 2 x 2) control volumes of a footprint: f(index_x, index_y, weight).
template <class F>
void for_each_overlap(const AxisWeights& wx, const AxisWeights& wy, F&& f) {
  for (int a = 0; a < wx.count; ++a)
    for (int b = 0; b < wy.count; ++b)
      f(wx.index[static_cast<std::size_t>(a)], wy.index[static_cast<std::size_t>(b)],
        wx.weight[static_cast<std::size_t>(a)] * wy.weight[static_cast<std::size_t>(b)]);
}

}  // namespace

std::vector<double> CfdDem::voidage() const {
  const GasConfig& g = gas_.config();
  std::vector<double> eps = voidage_on_grid(dem_.particles(), g.width, g.height, g.nx, g.ny, g.depth);
  filters_.cell.apply(eps);
  return eps;
}

void CfdDem::average_gas_velocity() {
  u_avg_ = gas_.u();
  filters_.x_face.apply(u_avg_);
  v_avg_ = gas_.v();
  filters_.y_face.apply(v_avg_);
}

namespace {

// The lowest cell row a footprint touches (RowSpread's filing row).
int first_row(const AxisWeights& y_cell) { return y_cell.count > 0 ? y_cell.index[0] : 0; }

// ε = 1 − Σ solid share per cell; x_cell(i), y_cell(i): particle i's cell weights.
template <class WeightsOf>
std::vector<double> spread_voidage(const Particles& p, int nx, int ny, double cell_volume, const RowSpread& rows,
                                   WeightsOf&& cell_weights) {
  std::vector<double> eps(static_cast<std::size_t>(nx) * ny, 1.0);
  rows.for_each([&](std::size_t i) {
    const auto [wx, wy] = cell_weights(i);
    const double solid = sphere_volume(p.radius[i]) / cell_volume;
    for_each_overlap(wx, wy, [&](int cx, int cy, double w) { eps[static_cast<std::size_t>(cy) * nx + cx] -= w * solid; });
  });
  return eps;
}

}  // namespace

std::vector<double> voidage_on_grid(const Particles& p, double width, double height, int nx, int ny, double depth) {
  const Axis cell_x{0.0, width / nx, nx, width}, cell_y{0.0, height / ny, ny, height};
  const std::size_t n = p.size();
  std::vector<AxisWeights> wx(n), wy(n);
  std::vector<int> row(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double half = 0.5 * footprint_side(2.0 * p.radius[i]);
    wx[i] = axis_weights(cell_x, p.x[i], half);
    wy[i] = axis_weights(cell_y, p.y[i], half);
    row[i] = first_row(wy[i]);
  }
  return spread_voidage(p, nx, ny, width / nx * height / ny * depth, RowSpread(row, ny),
                        [&](std::size_t i) { return std::pair{wx[i], wy[i]}; });
}

void CfdDem::exchange() {
  const GasConfig& g = gas_.config();
  const Grids grids(g);
  const Particles& p = dem_.particles();
  const std::size_t n = p.size();

  weights_.resize(n);
  std::vector<int> row(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double half = 0.5 * footprint_side(2.0 * p.radius[i]);
    weights_[i] = {axis_weights(grids.cell_x, p.x[i], half), axis_weights(grids.face_x, p.x[i], half),
                   axis_weights(grids.cell_y, p.y[i], half), axis_weights(grids.face_y, p.y[i], half)};
    row[i] = first_row(weights_[i].y_cell);
  }
  const RowSpread rows(row, g.ny);
  std::vector<double> eps = spread_voidage(p, g.nx, g.ny, g.dx() * g.dy() * g.depth, rows, [&](std::size_t i) {
    return std::pair{weights_[i].x_cell, weights_[i].y_cell};
  });
  filters_.cell.apply(eps);
  if (cfg_.two_way) gas_.set_voidage(eps);
  average_gas_velocity();

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Weights& w = weights_[i];
    double eps_p = 0.0, ux = 0.0, uy = 0.0;
    for_each_overlap(w.x_cell, w.y_cell, [&](int cx, int cy, double wt) { eps_p += wt * eps[gas_.cell(cx, cy)]; });
    for_each_overlap(w.x_face, w.y_cell, [&](int fx, int cy, double wt) { ux += wt * u_avg_[gas_.xface(fx, cy)]; });
    for_each_overlap(w.x_cell, w.y_face, [&](int cx, int fy, double wt) { uy += wt * v_avg_[gas_.yface(cx, fy)]; });
    const double slip = std::hypot(ux - p.vx[i], uy - p.vy[i]);
    const auto id = static_cast<std::size_t>(p.id[i]);
    eps_p_[id] = eps_p;
    c_p_[id] = particle_drag_coefficient(*drag_, cfg_.spa, eps_p, 2.0 * p.radius[i], g.mu_f, g.rho_f, slip);
    v_x_[id] = p.vx[i];
    v_y_[id] = p.vy[i];
  }

  faces_.k_u.assign(gas_.u().size(), 0.0);
  faces_.k_up_u.assign(gas_.u().size(), 0.0);
  faces_.k_v.assign(gas_.v().size(), 0.0);
  faces_.k_up_v.assign(gas_.v().size(), 0.0);
  if (!cfg_.two_way) return;
  rows.for_each([&](std::size_t i) {
    const Weights& w = weights_[i];
    const double c = c_p_[static_cast<std::size_t>(p.id[i])];
    for_each_overlap(w.x_face, w.y_cell, [&](int fx, int cy, double wt) {
      const std::size_t f = gas_.xface(fx, cy);
      faces_.k_u[f] += wt * c / face_volume(fx, g.nx, g);
      faces_.k_up_u[f] += wt * c * p.vx[i] / face_volume(fx, g.nx, g);
    });
    for_each_overlap(w.x_cell, w.y_face, [&](int cx, int fy, double wt) {
      const std::size_t f = gas_.yface(cx, fy);
      faces_.k_v[f] += wt * c / face_volume(fy, g.ny, g);
      faces_.k_up_v[f] += wt * c * p.vy[i] / face_volume(fy, g.ny, g);
    });
  });
  for (auto* k : {&faces_.k_u, &faces_.k_up_u}) filters_.x_face.apply(*k);
  for (auto* k : {&faces_.k_v, &faces_.k_up_v}) filters_.y_face.apply(*k);
}

void CfdDem::interpolate_gas() {
  const GasConfig& g = gas_.config();
  const Particles& p = dem_.particles();
  const std::vector<double>& pr = gas_.p();
  const double dx = g.dx(), dy = g.dy();
  // ∂p/∂x on x-faces (zero on the walls, where the gas cannot push through) and ∂p/∂y on
  // y-faces (the distributor face takes its neighbour's, the outlet sees p = 0).
  auto dpdx = [&](int i, int j) {
    if (i == 0 || i == g.nx) return 0.0;
    return (pr[gas_.cell(i, j)] - pr[gas_.cell(i - 1, j)]) / dx;
  };
  auto dpdy = [&](int i, int j) {
    j = std::max(j, 1);
    if (j == g.ny) return (0.0 - pr[gas_.cell(i, j - 1)]) / (0.5 * dy);
    return (pr[gas_.cell(i, j)] - pr[gas_.cell(i, j - 1)]) / dy;
  };
  average_gas_velocity();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Weights& w = weights_[i];
    double ux = 0.0, uy = 0.0, gx = 0.0, gy = 0.0;
    for_each_overlap(w.x_face, w.y_cell, [&](int fx, int cy, double wt) {
      ux += wt * u_avg_[gas_.xface(fx, cy)];
      gx += wt * dpdx(fx, cy);
    });
    for_each_overlap(w.x_cell, w.y_face, [&](int cx, int fy, double wt) {
      uy += wt * v_avg_[gas_.yface(cx, fy)];
      gy += wt * dpdy(cx, fy);
    });
    const auto id = static_cast<std::size_t>(p.id[i]);
    const double v_p = cfg_.spa.force_factor() * sphere_volume(0.5 * cfg_.spa.law_diameter(2.0 * p.radius[i]));
    ug_x_[id] = ux;
    ug_y_[id] = uy;
    fp_x_[id] = -v_p * gx;
    fp_y_[id] = -v_p * gy;
  }
  force_.mark_stale();
}

// The coupling's arrays are by id, but the sub-steps run in index order, which changes
// only when the neighbour list is rebuilt; copying them into index order then, rather than
// gathering by id at every sub-step, takes the gather off the DEM's hot loop.
void CfdDem::GasForce::add_to(const Particles& p, Forces& f) {
  const CfdDem& o = owner_;
  const std::size_t n = p.size();
  const std::int64_t builds = o.dem_.neighbor_list().builds();
  if (stale_ || builds != gathered_at_) {
    for (auto* a : {&c_, &ux_, &uy_, &fx_, &fy_}) a->resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const auto id = static_cast<std::size_t>(p.id[i]);
      c_[i] = o.c_p_[id];
      ux_[i] = o.ug_x_[id];
      uy_[i] = o.ug_y_[id];
      fx_[i] = o.fp_x_[id];
      fy_[i] = o.fp_y_[id];
    }
    stale_ = false;
    gathered_at_ = builds;
  }
  // Local pointers: through the vectors, each store would reload them.
  const double *c = c_.data(), *ux = ux_.data(), *uy = uy_.data(), *fpx = fx_.data(), *fpy = fy_.data();
  const double *vx = p.vx.data(), *vy = p.vy.data();
  double *fx = f.fx.data(), *fy = f.fy.data();
#pragma omp parallel for simd schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    fx[i] += c[i] * (ux[i] - vx[i]) + fpx[i];
    fy[i] += c[i] * (uy[i] - vy[i]) + fpy[i];
  }
}

Vec2 CfdDem::drag_on_particles() const {
  Vec2 sum;
  for (std::size_t id = 0; id < c_p_.size(); ++id) {
    sum.x += c_p_[id] * (ug_x_[id] - v_x_[id]);
    sum.y += c_p_[id] * (ug_y_[id] - v_y_[id]);
  }
  return sum;
}

Vec2 CfdDem::force_on_gas() const {
  const GasConfig& g = gas_.config();
  Vec2 sum;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i <= g.nx; ++i) {
      const std::size_t f = gas_.xface(i, j);
      sum.x += face_volume(i, g.nx, g) * (faces_.k_up_u[f] - faces_.k_u[f] * gas_.u()[f]);
    }
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t f = gas_.yface(i, j);
      sum.y += face_volume(j, g.ny, g) * (faces_.k_up_v[f] - faces_.k_v[f] * gas_.v()[f]);
    }
  return sum;
}

}  // namespace spa
