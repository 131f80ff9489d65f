#include "dem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "params.hpp"

namespace spa {

namespace {

// Outward unit normals (particle toward wall) in Wall order: left, right, bottom, top.
constexpr double kWallNx[4] = {-1.0, 1.0, 0.0, 0.0};
constexpr double kWallNy[4] = {0.0, 0.0, -1.0, 1.0};

// Overlap of a particle (centre x, y, radius r) with wall w of the W x H box, m.
inline double wall_overlap(int w, double x, double y, double r, double width, double height) {
  switch (static_cast<Wall>(w)) {
    case Wall::left: return r - x;
    case Wall::right: return x + r - width;
    case Wall::bottom: return r - y;
    case Wall::top: break;
  }
  return y + r - height;
}

// Against a wall at rest: tangent t = z × n = (-n_y, n_x); `lever` is the rotation radius.
inline ContactKinematics wall_kinematics(int w, double overlap, double vx, double vy, double omega, double lever) {
  const double nx = kWallNx[w], ny = kWallNy[w];
  return {overlap, vx * nx + vy * ny, -vx * ny + vy * nx + omega * lever};
}

}  // namespace

void DemConfig::validate() const {
  require_in("W (box width)", width, "m", positive());
  require_in("H (box height)", height, "m", positive());
  material.validate();
  require_in("gx (gravity)", gx, "m/s^2", finite());
  require_in("gy (gravity)", gy, "m/s^2", finite());
  require_in("dt (time step)", dt, "s", positive());
  require_in("skin_over_d (neighbour skin / diameter)", skin_over_d, "", open_closed(0.0, 2.0));
  const cohesion::CohesionModel& model = cohesion::find_cohesion_model(cohesion.model);
  model.validate(cohesion.params);
  require_in("cohesion radius_ratio (law radius / contact radius)", cohesion.radius_ratio, "", open_closed(0.0, 1.0));
  require_in("cohesion force_factor", cohesion.force_factor, "", positive());
  require_in("cohesion wall_force_factor", cohesion.wall_force_factor, "", positive());
  require_in("cohesion gap_ratio (law gap / pair gap)", cohesion.gap_ratio, "", open_closed(0.0, 1.0));
}

std::string TimestepReport::text() const {
  std::ostringstream s;
  s << "contact time t_c = " << t_c << " s (lightest pair, eta_n = " << eta_n << " N s/m), dt/t_c = " << dt_over_tc
    << " (limit " << kMaxDtOverTc << ")";
  return s.str();
}

double WallLoads::vertical_total() const {
  // Particles push the bottom wall down (-y) and the top wall up; side walls feel the
  // tangential (y) drag.
  return -normal[static_cast<int>(Wall::bottom)] + normal[static_cast<int>(Wall::top)] +
         tangential[static_cast<int>(Wall::left)] + tangential[static_cast<int>(Wall::right)];
}

DemSystem::DemSystem(const DemConfig& cfg)
    : cfg_(cfg),
      law_((cfg.validate(), cfg.material)),
      cohesion_(&cohesion::find_cohesion_model(cfg.cohesion.model)),
      cohesion_law_(cohesion_->make(cfg.cohesion.params)),
      contact_cohesion_(cfg.cohesion.force_factor * cfg.cohesion.radius_ratio * cohesion_law_->contact_force_per_radius()),
      wall_law_(cfg.cohesion.walls ? cohesion_->make(cohesion_->wall_params(cfg.cohesion.params)) : nullptr),
      wall_contact_cohesion_(wall_law_ ? cfg.cohesion.wall_force_factor * 2.0 * cfg.cohesion.radius_ratio *
                                             wall_law_->contact_force_per_radius()
                                       : 0.0),
      list_(cfg.width, cfg.height) {}

void DemSystem::add_particle(const ParticleSpec& s) {
  if (prepared_) throw std::logic_error("DemSystem::add_particle: particles must be added before the first step");
  check_spec(s);
  p_.push_back(s);
}

void DemSystem::add_moving_particle(const ParticleSpec& s, double fx, double fy) {
  if (!prepared_) throw std::logic_error("DemSystem::add_moving_particle: only once the system has stepped");
  check_spec(s);
  p_.push_back(s);
  f_.fx.push_back(fx);
  f_.fy.push_back(fy);
  f_.torque.push_back(0.0);
  // The next step predicts every velocity afresh and, seeing a new particle, rebuilds the
  // neighbour list (NeighborList::needs_rebuild).
  v_pred_.vx.push_back(s.vx);
  v_pred_.vy.push_back(s.vy);
  v_pred_.omega.push_back(s.omega);
  wall_history_.push_back({0.0, 0.0, 0.0, 0.0});
  wall_bridge_.push_back({0, 0, 0, 0});
}

void DemSystem::check_spec(const ParticleSpec& s) const {
  const std::string who = "particle " + std::to_string(p_.size()) + ": ";
  require_in(who + "d (diameter)", s.d, "m", positive());
  require_in(who + "mass", s.mass, "kg", positive());
  require_in(who + "x (centre)", s.x, "m", closed(0.0, cfg_.width));
  require_in(who + "y (centre)", s.y, "m", closed(0.0, cfg_.height));
  require_in(who + "vx", s.vx, "m/s", finite());
  require_in(who + "vy", s.vy, "m/s", finite());
  require_in(who + "omega", s.omega, "rad/s", finite());
  require_in(who + "lever (rotation radius)", s.lever, "m", closed(0.0, 0.5 * s.d));
}

TimestepReport check_timestep(const DemConfig& cfg, double m_min) {
  const HookeContact law(cfg.material);
  const double m_eff = 0.5 * m_min;
  TimestepReport r{law.contact_time(m_eff), 0.0, law.eta(m_eff)};
  r.dt_over_tc = cfg.dt / r.t_c;
  if (r.dt_over_tc > kMaxDtOverTc) {
    std::ostringstream s;
    s << "dt (time step) = " << cfg.dt << " s is above the stable limit " << kMaxDtOverTc << " t_c = "
      << kMaxDtOverTc * r.t_c << " s (t_c = " << r.t_c << " s for the lightest pair, k_n = " << law.k_n
      << " N/m); use dt <= " << kMaxDtOverTc * r.t_c << " s";
    throw ParameterError(s.str());
  }
  return r;
}

TimestepReport DemSystem::timestep_report() const {
  if (p_.size() == 0) throw ParameterError("DemSystem: no particles, so no contact time to check dt against");
  return check_timestep(cfg_, *std::min_element(p_.mass.begin(), p_.mass.end()));
}

void DemSystem::set_tags(const std::vector<std::int32_t>& tag_by_id) {
  if (tag_by_id.size() != p_.size()) throw std::invalid_argument("DemSystem::set_tags: one tag per particle id expected");
  for (std::size_t i = 0; i < p_.size(); ++i) p_.tag[i] = tag_by_id[static_cast<std::size_t>(p_.id[i])];
}

void DemSystem::add_external_force(ExternalForce& f) { external_.push_back(&f); }

void DemSystem::remove_external_force(const ExternalForce& f) {
  external_.erase(std::remove(external_.begin(), external_.end(), &f), external_.end());
}

void DemSystem::set_list_cutoff() {
  const double d_max = 2.0 * *std::max_element(p_.radius.begin(), p_.radius.end());
  // The list reaches as far as the cohesion law acts (0 when dry), in the pair's own gap.
  const CohesionConfig& coh = cfg_.cohesion;
  list_.set_cutoff(cfg_.skin_over_d * d_max, cohesion_law_->range(coh.radius_ratio * 0.5 * d_max) / coh.gap_ratio);
}

void DemSystem::prepare() {
  if (prepared_) return;
  timestep_report();
  set_list_cutoff();
  f_.resize(p_.size());
  v_pred_ = {p_.vx, p_.vy, p_.omega};  // at t = 0 the prediction is the velocity itself
  if (wall_history_.size() != p_.size()) {  // else continued_with brought them
    wall_history_.assign(p_.size(), {0.0, 0.0, 0.0, 0.0});
    wall_bridge_.assign(p_.size(), {0, 0, 0, 0});
  }
  rebuild_neighbors();
  compute_forces(0.0, 0.0);
  check_overlap();
  prepared_ = true;
}

DemSystem DemSystem::continued_with(const DemConfig& cfg) const {
  if (cfg.width != cfg_.width || cfg.height != cfg_.height)
    throw ParameterError("DemSystem::continued_with: the box differs (the state belongs to its walls)");
  // Not prepared: the first step prepares it with the external forces it has by then (the
  // gas), and the list rebuild carries the springs over from the copied list.
  DemSystem s(cfg);
  s.p_ = p_;
  s.list_ = list_;
  s.pair_history_ = pair_history_;
  s.pair_bridge_ = pair_bridge_;
  s.wall_history_ = wall_history_;
  s.wall_bridge_ = wall_bridge_;
  return s;
}

void DemSystem::rebuild_neighbors() {
  const std::vector<std::int32_t> order = list_.cell_order(p_);
  bool identity = true;
  for (std::size_t i = 0; i < order.size() && identity; ++i) identity = order[i] == static_cast<std::int32_t>(i);
  if (!identity) {
    for (auto* a : {&v_pred_.vx, &v_pred_.vy, &v_pred_.omega}) permute_array(*a, order);
    p_.permute(order);
    f_.permute(order);
    permute_array(wall_history_, order);
    permute_array(wall_bridge_, order);
  }

  const std::vector<std::int32_t> old_start = list_.row_start();
  const auto n_old = static_cast<std::int32_t>(old_start.empty() ? 0 : old_start.size() - 1);
  const std::vector<std::int32_t> old_nbr = list_.neighbors();
  const std::vector<double> old_hist = std::move(pair_history_);
  const std::vector<std::uint8_t> old_bridge = std::move(pair_bridge_);
  list_.build(p_);

  // Carry each surviving contact's tangential spring (and liquid bridge) over to its slot
  // in the new list.
  const auto& start = list_.row_start();
  const auto& nbr = list_.neighbors();
  const std::size_t n = p_.size();
  pair_history_.assign(nbr.size(), 0.0);
  pair_bridge_.assign(nbr.size(), 0);
  if (!old_hist.empty()) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      for (auto k = start[i]; k < start[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(nbr[static_cast<std::size_t>(k)]);
        const std::int32_t a = identity ? static_cast<std::int32_t>(i) : order[i];
        const std::int32_t b = identity ? static_cast<std::int32_t>(j) : order[j];
        if (std::max(a, b) >= n_old) continue;  // a particle added since: no history yet
        const auto lo = static_cast<std::size_t>(std::min(a, b));
        const std::int32_t hi = std::max(a, b);
        for (auto q = old_start[lo]; q < old_start[lo + 1]; ++q)
          if (old_nbr[static_cast<std::size_t>(q)] == hi) {
            pair_history_[static_cast<std::size_t>(k)] = old_hist[static_cast<std::size_t>(q)];
            pair_bridge_[static_cast<std::size_t>(k)] = old_bridge[static_cast<std::size_t>(q)];
            break;
          }
      }
    }
  }
  size_scratch();
}

void DemSystem::size_scratch() {
  const std::size_t pairs = list_.pair_count();
  pair_force_.assign(pairs, {0.0, 0.0, 0.0});
  pair_eta_.resize(pairs);
  const auto& start = list_.row_start();
  const auto& nbr = list_.neighbors();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const double mi = p_.mass[i], mj = p_.mass[static_cast<std::size_t>(nbr[k])];
      pair_eta_[k] = law_.eta(mi * mj / (mi + mj));
    }
  if (v_pred_.vx.size() != p_.size()) v_pred_ = {p_.vx, p_.vy, p_.omega};
}

// Pass 1 of the force computation: each listed pair once, into its slot. n points from i
// to j, t = z × n; the force on i is -F_n n + F_t t (+ F_coh n, attraction) and on j its
// opposite; both torques are lever · F_t (same sign). Cohesive is a template switch so the
// dry bed's loop carries no cohesion code at all. Returns the largest overlap / radius.
template <bool Cohesive>
double DemSystem::pair_forces(double dt_history) {
  const auto& start = list_.row_start();
  const auto& nbr = list_.neighbors();
  const std::size_t n = p_.size();
  const double* x = p_.x.data();
  const double* y = p_.y.data();
  const double* vx = v_pred_.vx.data();
  const double* vy = v_pred_.vy.data();
  const double* om = v_pred_.omega.data();
  const double* rad = p_.radius.data();
  const double* lever = p_.lever.data();
  const HookeContact law = law_;
  const cohesion::CohesionLaw& coh = *cohesion_law_;
  const bool forms_on_contact = cohesion_->forms_on_contact;
  const double ratio = cfg_.cohesion.radius_ratio, factor = cfg_.cohesion.force_factor, gap_ratio = cfg_.cohesion.gap_ratio;
  const double contact_cohesion = contact_cohesion_;
  const double reach = list_.range();  // largest gap with a cohesive force, m
  double max_ratio = 0.0;

#pragma omp parallel for schedule(static) reduction(max : max_ratio)
  for (std::size_t i = 0; i < n; ++i) {
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nbr[k]);
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double r_sum = rad[i] + rad[j];
      const double r_out = Cohesive ? r_sum + reach : r_sum;
      const double dist2 = dx * dx + dy * dy;
      if (dist2 >= r_out * r_out) {
        pair_force_[k] = {0.0, 0.0, 0.0};
        pair_history_[k] = 0.0;
        if constexpr (Cohesive) pair_bridge_[k] = 0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const double inv_dist = 1.0 / dist;
      const double nx = dx * inv_dist, ny = dy * inv_dist;
      double f_coh = 0.0;
      if constexpr (Cohesive) {
        if (dist >= r_sum) {  // apart, within the cohesion range
          pair_history_[k] = 0.0;
          const bool acts = pair_bridge_[k] != 0 || !forms_on_contact;
          f_coh = acts ? factor * coh.force(ratio * std::sqrt(rad[i] * rad[j]), gap_ratio * (dist - r_sum)) : 0.0;
          if (f_coh == 0.0) pair_bridge_[k] = 0;  // ruptured, or never formed
          pair_force_[k] = {f_coh * nx, f_coh * ny, 0.0};
          continue;
        }
        f_coh = contact_cohesion * std::sqrt(rad[i] * rad[j]);
        pair_bridge_[k] = 1;  // touching: the bridge forms
      }
      const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
      const ContactKinematics c{r_sum - dist, dvx * nx + dvy * ny, -dvx * ny + dvy * nx + om[i] * lever[i] + om[j] * lever[j]};
      const ContactForce f = law.force(c, pair_eta_[k], pair_history_[k], dt_history);
      const double f_n = f.normal - f_coh;
      pair_force_[k] = {-f_n * nx - f.tangential * ny, -f_n * ny + f.tangential * nx, f.tangential};
      pair_history_[k] = f.history;
      max_ratio = std::max(max_ratio, c.overlap / std::min(rad[i], rad[j]));
    }
  }
  return max_ratio;
}

void DemSystem::compute_forces(double dt_history, double kick) {
  const auto& start = list_.row_start();
  const auto& rstart = list_.reverse_start();
  const auto& rpairs = list_.reverse_pairs();
  const std::size_t n = p_.size();
  const double* x = p_.x.data();
  const double* y = p_.y.data();
  const double* vx = v_pred_.vx.data();
  const double* vy = v_pred_.vy.data();
  const double* om = v_pred_.omega.data();
  const double* rad = p_.radius.data();
  const double* lever = p_.lever.data();
  const double* mass = p_.mass.data();
  const double width = cfg_.width, height = cfg_.height;
  const HookeContact law = law_;
  const cohesion::CohesionLaw* wall_law = wall_law_.get();
  const bool forms_on_contact = cohesion_->forms_on_contact;
  const double wall_radius = 2.0 * cfg_.cohesion.radius_ratio, factor = cfg_.cohesion.wall_force_factor,
               gap_ratio = cfg_.cohesion.gap_ratio;

  // External forces first, into zeroed accumulators, so that pass 2 can finish each
  // particle (sum of all forces, then the half-kick) in one sweep. Zeroed by the threads
  // that use them, in the same static split: a serial fill left every line in one core's
  // cache, and the other thread's half then crossed over every step (2 threads, 30,000
  // particles: it waited ~30% of its time in the barriers).
  const bool external = !external_.empty();
  if (external) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) f_.fx[i] = f_.fy[i] = f_.torque[i] = 0.0;
    for (ExternalForce* e : external_) e->add_to(p_, f_);
  }

  double max_ratio = list_.range() > 0.0 ? pair_forces<true>(dt_history) : pair_forces<false>(dt_history);

  // Pass 2: per particle, gather its pairs (own row with +, reverse row with -), add
  // walls, gravity and the external forces, and advance the velocities by `kick`.
#pragma omp parallel for schedule(static) reduction(max : max_ratio)
  for (std::size_t i = 0; i < n; ++i) {
    double fx = 0.0, fy = 0.0, ft = 0.0;
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      fx += pair_force_[k].fx;
      fy += pair_force_[k].fy;
      ft += pair_force_[k].ft;
    }
    for (auto k = static_cast<std::size_t>(rstart[i]); k < static_cast<std::size_t>(rstart[i + 1]); ++k) {
      const auto q = static_cast<std::size_t>(rpairs[k]);
      fx -= pair_force_[q].fx;
      fy -= pair_force_[q].fy;
      ft += pair_force_[q].ft;
    }
    std::array<double, 4>& wall_xi = wall_history_[i];
    std::array<std::uint8_t, 4>& bridge = wall_bridge_[i];
    for (int w = 0; w < 4; ++w) {
      double& xi = wall_xi[static_cast<std::size_t>(w)];
      std::uint8_t& wet = bridge[static_cast<std::size_t>(w)];
      const double overlap = wall_overlap(w, x[i], y[i], rad[i], width, height);
      if (overlap <= 0.0) {
        xi = 0.0;
        if (wall_law) {  // apart: the bridge pulls towards the wall until it ruptures
          const bool acts = wet != 0 || !forms_on_contact;
          const double f_coh = acts ? factor * wall_law->force(wall_radius * rad[i], -gap_ratio * overlap) : 0.0;
          wet = f_coh > 0.0;
          fx += f_coh * kWallNx[w];
          fy += f_coh * kWallNy[w];
        }
        continue;
      }
      wet = 1;
      const ContactForce f = law.force(wall_kinematics(w, overlap, vx[i], vy[i], om[i], lever[i]), law.eta(mass[i]), xi, dt_history);
      const double f_n = wall_law ? f.normal - wall_contact_cohesion_ * rad[i] : f.normal;
      fx += -f_n * kWallNx[w] - f.tangential * kWallNy[w];
      fy += -f_n * kWallNy[w] + f.tangential * kWallNx[w];
      ft += f.tangential;
      xi = f.history;
      max_ratio = std::max(max_ratio, overlap / rad[i]);
    }
    f_.fx[i] = fx + mass[i] * cfg_.gx + (external ? f_.fx[i] : 0.0);
    f_.fy[i] = fy + mass[i] * cfg_.gy + (external ? f_.fy[i] : 0.0);
    f_.torque[i] = lever[i] * ft + (external ? f_.torque[i] : 0.0);
    p_.vx[i] += kick * f_.fx[i] * p_.inv_mass[i];
    p_.vy[i] += kick * f_.fy[i] * p_.inv_mass[i];
    p_.omega[i] += kick * f_.torque[i] * p_.inv_inertia[i];
  }
  max_overlap_ratio_ = max_ratio;
}

bool DemSystem::healthy(std::size_t i) const {
  const bool inside = p_.x[i] >= 0.0 && p_.x[i] <= cfg_.width && p_.y[i] >= 0.0 && p_.y[i] <= cfg_.height;
  return inside && std::isfinite(p_.vx[i]) && std::isfinite(p_.vy[i]) && std::isfinite(p_.omega[i]);
}

void DemSystem::report_blow_up(std::int64_t n_bad) const {
  std::size_t i = 0;
  while (i + 1 < p_.size() && healthy(i)) ++i;
  const bool finite = std::isfinite(p_.vx[i]) && std::isfinite(p_.vy[i]) && std::isfinite(p_.omega[i]);
  std::ostringstream s;
  s << "DEM blow-up at t = " << t_ << " s (step " << step_ << "): particle id " << p_.id[i] << " at (" << p_.x[i]
    << ", " << p_.y[i] << ") m with velocity (" << p_.vx[i] << ", " << p_.vy[i] << ") m/s "
    << (finite ? "left the box" : "has a non-finite velocity") << "; " << n_bad
    << " particle(s) affected. Usual causes: dt too large for k_n, or an external force out of bounds.";
  throw SimulationError(s.str());
}

void DemSystem::check_overlap() const {
  if (max_overlap_ratio_ <= kMaxOverlapOverRadius) return;
  std::ostringstream s;
  s << "DEM blow-up at t = " << t_ << " s (step " << step_ << "): an overlap reached " << max_overlap_ratio_
    << " of the particle radius (limit " << kMaxOverlapOverRadius << "); the spring k_n = " << law_.k_n
    << " N/m is too soft for the load or the impact speed.";
  throw SimulationError(s.str());
}

void DemSystem::step() {
  if (!prepared_) prepare();
  const double dt = cfg_.dt, half = 0.5 * cfg_.dt;
  const std::size_t n = p_.size();

  // Half-kick, drift, predict; and catch a blow-up before it reaches the cell grid.
  std::int64_t n_bad = 0;
#pragma omp parallel for schedule(static) reduction(+ : n_bad)
  for (std::size_t i = 0; i < n; ++i) {
    p_.vx[i] += half * f_.fx[i] * p_.inv_mass[i];
    p_.vy[i] += half * f_.fy[i] * p_.inv_mass[i];
    p_.omega[i] += half * f_.torque[i] * p_.inv_inertia[i];
    p_.x[i] += dt * p_.vx[i];
    p_.y[i] += dt * p_.vy[i];
    v_pred_.vx[i] = p_.vx[i] + half * f_.fx[i] * p_.inv_mass[i];
    v_pred_.vy[i] = p_.vy[i] + half * f_.fy[i] * p_.inv_mass[i];
    v_pred_.omega[i] = p_.omega[i] + half * f_.torque[i] * p_.inv_inertia[i];
    n_bad += healthy(i) ? 0 : 1;
  }
  if (n_bad > 0) report_blow_up(n_bad);
  if (list_.needs_rebuild(p_)) rebuild_neighbors();
  compute_forces(dt, half);
  check_overlap();
  t_ += dt;
  ++step_;
}

void DemSystem::run(std::int64_t n_steps) {
  for (std::int64_t s = 0; s < n_steps; ++s) step();
}

Energy DemSystem::energy() const {
  Energy e;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e.translational += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
    e.rotational += 0.5 * p_.omega[i] * p_.omega[i] / p_.inv_inertia[i];
    e.potential -= p_.mass[i] * (cfg_.gx * p_.x[i] + cfg_.gy * p_.y[i]);
    for (int w = 0; w < 4; ++w) {
      const double overlap = wall_overlap(w, p_.x[i], p_.y[i], p_.radius[i], cfg_.width, cfg_.height);
      if (overlap > 0.0) e.elastic += law_.elastic_energy(overlap, wall_history_[i][static_cast<std::size_t>(w)]);
    }
  }
  const auto& start = list_.row_start();
  const auto& nbr = list_.neighbors();
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nbr[k]);
      const double overlap = p_.radius[i] + p_.radius[j] - std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]);
      if (overlap > 0.0) e.elastic += law_.elastic_energy(overlap, pair_history_[k]);
    }
  return e;
}

WallLoads DemSystem::wall_loads() const {
  WallLoads loads;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (int w = 0; w < 4; ++w) {
      const double overlap = wall_overlap(w, p_.x[i], p_.y[i], p_.radius[i], cfg_.width, cfg_.height);
      if (overlap <= 0.0) continue;
      // dt = 0: evaluate the law at the stored spring without advancing it.
      const ContactForce f =
          law_.force(wall_kinematics(w, overlap, p_.vx[i], p_.vy[i], p_.omega[i], p_.lever[i]), law_.eta(p_.mass[i]),
                     wall_history_[i][static_cast<std::size_t>(w)], 0.0);
      loads.normal[static_cast<std::size_t>(w)] += f.normal;
      // The wall feels -F_t t, t = (-n_y, n_x): along y for side walls, along x for the others.
      const double t_comp = (w < 2) ? kWallNx[w] : -kWallNy[w];
      loads.tangential[static_cast<std::size_t>(w)] -= f.tangential * t_comp;
    }
  return loads;
}

std::int64_t DemSystem::contact_count() const {
  std::int64_t count = 0;
  const auto& start = list_.row_start();
  const auto& nbr = list_.neighbors();
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nbr[k]);
      const double r_sum = p_.radius[i] + p_.radius[j];
      const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
      if (dx * dx + dy * dy < r_sum * r_sum) ++count;
    }
  return count;
}

double DemSystem::max_speed() const {
  double v2 = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) v2 = std::max(v2, p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
  return std::sqrt(v2);
}

}  // namespace spa
