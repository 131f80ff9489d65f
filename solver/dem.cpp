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

// Inside the W x H box (which a NaN is not) with finite velocities. Without branches (&,
// not &&), so the step's loop over the particles runs a vector at a time.
inline bool healthy_state(double x, double y, double vx, double vy, double omega, double width, double height) {
  const bool inside = (x >= 0.0) & (x <= width) & (y >= 0.0) & (y <= height);
  return inside & std::isfinite(vx) & std::isfinite(vy) & std::isfinite(omega);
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

double DemSystem::largest_diameter() const { return 2.0 * *std::max_element(p_.radius.begin(), p_.radius.end()); }

void DemSystem::set_list_cutoff() {
  const double d_max = largest_diameter();
  // The list reaches as far as the cohesion law acts (0 when dry), in the pair's own gap.
  const CohesionConfig& coh = cfg_.cohesion;
  list_.set_cutoff(cfg_.skin_over_d * d_max, cohesion_law_->range(coh.radius_ratio * 0.5 * d_max) / coh.gap_ratio);
}

void DemSystem::set_wall_reach() {
  const CohesionConfig& coh = cfg_.cohesion;
  // A wall bridge acts at the law's radius 2 ratio r, up to its range; 1% further, so that a
  // particle passed over is beyond the rupture gap by more than the law's round-off.
  wall_reach_ = wall_law_ ? 1.01 * wall_law_->range(coh.radius_ratio * largest_diameter()) / coh.gap_ratio : 0.0;
}

void DemSystem::prepare() {
  if (prepared_) return;
  timestep_report();
  set_list_cutoff();
  set_wall_reach();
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
  for (auto* a : {&pair_fx_, &pair_fy_, &pair_ft_}) a->assign(pairs, 0.0);
  if (list_.range() > 0.0) pair_gap_.assign(pairs, -1.0);
  contact_sum_.assign(p_.size(), {0.0, 0.0, 0.0});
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

namespace {

// One pair's contact and cohesion, over the pass's arrays. Each thread works on its own
// copy: shared through OpenMP, every field would be read again after each store of a force.
template <bool Cohesive>
struct PairLaw {
  const std::int32_t *first, *nbr;
  const double *x, *y, *vx, *vy, *om, *rad, *lever, *eta;
  double* history;
  std::uint8_t* bridge;
  double *fx, *fy, *ft;  // out: by pair
  double* gap;           // out, cohesive: the gap of a pair apart within the law's reach, m (else -1)
  HookeContact law;
  const cohesion::CohesionLaw* coh;
  bool forms_on_contact;
  double ratio, factor, gap_ratio, contact_cohesion;
  double reach;       // largest gap with a cohesive force, m
  double dt_history;  // s

  // Pairs k0..k1-1: their forces into fx, fy, ft, their histories and bridges advanced;
  // returns how many overlap by more than kMaxOverlapOverRadius of the smaller radius.
  // The dry loop has no branch, so the compiler runs it a vector of pairs at a time: each
  // pair's contact is computed and kept when the pair touches, zeroed when not.
  std::int64_t operator()(std::size_t k0, std::size_t k1) const {
    std::int64_t too_deep = 0;
    // Each k reads the particles and writes only pair k's own slots.
#pragma omp simd reduction(+ : too_deep)
    for (std::size_t k = k0; k < k1; ++k) {
      const auto i = static_cast<std::size_t>(first[k]), j = static_cast<std::size_t>(nbr[k]);
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double r_sum = rad[i] + rad[j];
      const double dist2 = dx * dx + dy * dy;
      const bool touching = dist2 < r_sum * r_sum;
      const double dist = std::sqrt(dist2);
      const double inv_dist = 1.0 / dist;
      const double nx = dx * inv_dist, ny = dy * inv_dist;
      const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
      const ContactKinematics c{r_sum - dist, dvx * nx + dvy * ny, -dvx * ny + dvy * nx + om[i] * lever[i] + om[j] * lever[j]};
      const ContactForce f = law.force(c, eta[k], history[k], dt_history);
      double f_n = f.normal;
      if constexpr (Cohesive) {
        f_n -= contact_cohesion * std::sqrt(rad[i] * rad[j]);  // touching: the bridge's pull at contact
        const bool in_reach = dist2 < (r_sum + reach) * (r_sum + reach);
        bridge[k] = touching ? 1 : (in_reach ? bridge[k] : 0);  // touching forms a bridge
        gap[k] = in_reach & !touching ? dist - r_sum : -1.0;     // bridge_forces takes it from here
      }
      f_n = touching ? f_n : 0.0;
      const double f_t = touching ? f.tangential : 0.0;
      history[k] = touching ? f.history : 0.0;
      fx[k] = -f_n * nx - f_t * ny;
      fy[k] = -f_n * ny + f_t * nx;
      ft[k] = f_t;
      too_deep += touching & (c.overlap > kMaxOverlapOverRadius * std::min(rad[i], rad[j]));
    }
    return too_deep;
  }

  // The pairs apart but within the cohesion law's reach: the bridge's pull, while it
  // holds (one that ruptures, or never formed, is gone until the pair touches again).
  // A chunk of pairs at a time: those with a bridge are picked without a branch (they lie
  // at random through the list, and a branch on each mispredicts), then the law pulls them
  // all in one call, as the law's virtual call would stop the compiler inlining it. Called
  // apart from the contact loop and reading the fields into locals: folded into
  // operator(), it made that too big to inline, and a loop reading the struct through
  // `this` reloads every field after each store of a force (the wet step ran 0.78x).
  void bridge_forces(std::size_t k0, std::size_t k1) const {
    const std::int32_t *first = this->first, *nbr = this->nbr;
    const double *x = this->x, *y = this->y, *rad = this->rad, *gap = this->gap;
    double *fx = this->fx, *fy = this->fy;
    std::uint8_t* bridge = this->bridge;
    const double ratio = this->ratio, gap_ratio = this->gap_ratio, factor = this->factor;
    const bool forms_on_contact = this->forms_on_contact;
    constexpr std::size_t kChunk = 256;
    std::array<std::size_t, kChunk> pulled;
    std::array<double, kChunk> r_law, gap_law, f_law;
    for (std::size_t c0 = k0; c0 < k1; c0 += kChunk) {
      std::size_t n = 0;
      for (std::size_t k = c0; k < std::min(k1, c0 + kChunk); ++k) {
        pulled[n] = k;  // kept when in reach (gap >= 0) with a bridge to pull
        n += static_cast<std::size_t>((gap[k] >= 0.0) & ((bridge[k] != 0) | !forms_on_contact));
      }
      for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = pulled[q];
        r_law[q] = ratio * std::sqrt(rad[first[k]] * rad[nbr[k]]);
        gap_law[q] = gap_ratio * gap[k];
      }
      coh->forces({r_law.data(), n}, {gap_law.data(), n}, {f_law.data(), n});
      for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = pulled[q];
        const auto i = static_cast<std::size_t>(first[k]), j = static_cast<std::size_t>(nbr[k]);
        const double f_coh = factor * f_law[q];
        if (f_coh == 0.0) bridge[k] = 0;
        const double dx = x[j] - x[i], dy = y[j] - y[i];
        const double inv_dist = 1.0 / std::sqrt(dx * dx + dy * dy);
        fx[k] = f_coh * (dx * inv_dist);
        fy[k] = f_coh * (dy * inv_dist);
      }
    }
  }
};

}  // namespace

// Pass 1 of the force computation, block by block: each listed pair of the block's rows
// once (PairLaw), then the block's sums. n points from i to j, t = z × n; the force on i is
// -F_n n + F_t t (+ F_coh n, attraction) and on j its opposite; both torques are lever ·
// F_t (same sign). A pair within i's block goes into both partners' contact_sum_ here;
// one across blocks into i's sum here and into j's in pass 2. Cohesive is a template
// switch so the dry bed's loop carries no cohesion code at all. Returns the number of
// pairs that overlap too deeply (check_overlap).
template <bool Cohesive>
std::int64_t DemSystem::pair_forces(double dt_history) {
  const PairLaw<Cohesive> shared{.first = list_.first().data(),
                                 .nbr = list_.neighbors().data(),
                                 .x = p_.x.data(),
                                 .y = p_.y.data(),
                                 .vx = v_pred_.vx.data(),
                                 .vy = v_pred_.vy.data(),
                                 .om = v_pred_.omega.data(),
                                 .rad = p_.radius.data(),
                                 .lever = p_.lever.data(),
                                 .eta = pair_eta_.data(),
                                 .history = pair_history_.data(),
                                 .bridge = pair_bridge_.data(),
                                 .fx = pair_fx_.data(),
                                 .fy = pair_fy_.data(),
                                 .ft = pair_ft_.data(),
                                 .gap = pair_gap_.data(),
                                 .law = law_,
                                 .coh = cohesion_law_.get(),
                                 .forms_on_contact = cohesion_->forms_on_contact,
                                 .ratio = cfg_.cohesion.radius_ratio,
                                 .factor = cfg_.cohesion.force_factor,
                                 .gap_ratio = cfg_.cohesion.gap_ratio,
                                 .contact_cohesion = contact_cohesion_,
                                 .reach = list_.range(),
                                 .dt_history = dt_history};
  const std::int32_t* start = list_.row_start().data();
  const std::int32_t* nbr = shared.nbr;
  const double *fx = shared.fx, *fy = shared.fy, *ft = shared.ft;
  PairForce* sum = contact_sum_.data();
  const std::size_t n = p_.size(), n_blocks = (n + kBlock - 1) / kBlock;
  std::int64_t too_deep = 0;

#pragma omp parallel reduction(+ : too_deep)
  {
    const PairLaw<Cohesive> pair = shared;
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < n_blocks; ++b) {
      const std::size_t begin = b * kBlock, end = std::min(n, begin + kBlock);
      const auto k0 = static_cast<std::size_t>(start[begin]), k1 = static_cast<std::size_t>(start[end]);
      too_deep += pair(k0, k1);
      if constexpr (Cohesive) pair.bridge_forces(k0, k1);
      for (std::size_t i = begin; i < end; ++i) {
        PairForce on_i{0.0, 0.0, 0.0};
        for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
          on_i.fx += fx[k];
          on_i.fy += fy[k];
          on_i.ft += ft[k];
          const auto j = static_cast<std::size_t>(nbr[k]);
          if (j >= end) continue;  // pass 2 takes it to j
          sum[j].fx -= fx[k];
          sum[j].fy -= fy[k];
          sum[j].ft += ft[k];
        }
        // Added to what the block's earlier rows gave i only now, well after their last
        // store to it: read at the row's start, it waited on that store.
        sum[i].fx += on_i.fx;
        sum[i].fy += on_i.fy;
        sum[i].ft += on_i.ft;
      }
    }
  }
  return too_deep;
}

void DemSystem::compute_forces(double dt_history, double kick) {
  const std::size_t n = p_.size();
  double *f_x = f_.fx.data(), *f_y = f_.fy.data(), *torque = f_.torque.data();

  // External forces first, into zeroed accumulators, so that pass 2 can finish each
  // particle (sum of all forces, then the half-kick) in one sweep. Zeroed by the threads
  // that use them, in the same static split: a serial fill left every line in one core's
  // cache, and the other thread's half then crossed over every step (2 threads, 30,000
  // particles: it waited ~30% of its time in the barriers).
  const bool external = !external_.empty();
  if (external) {
#pragma omp parallel for simd schedule(static)
    for (std::size_t i = 0; i < n; ++i) f_x[i] = f_y[i] = torque[i] = 0.0;
    for (ExternalForce* e : external_) e->add_to(p_, f_);
  }

  std::int64_t too_deep = list_.range() > 0.0 ? pair_forces<true>(dt_history) : pair_forces<false>(dt_history);

  // Pass 2: per particle, its contact sum (emptied for the next pass) less the pairs from
  // other blocks, then walls, gravity and the external forces; and advance the velocities
  // by `kick`.
  const std::int32_t *rstart = list_.reverse_start().data(), *rpairs = list_.reverse_pairs().data();
  const double *pair_fx = pair_fx_.data(), *pair_fy = pair_fy_.data(), *pair_ft = pair_ft_.data();
  PairForce* sum = contact_sum_.data();
  const double *x = p_.x.data(), *y = p_.y.data(), *rad = p_.radius.data(), *lever = p_.lever.data();
  const double *mass = p_.mass.data(), *inv_mass = p_.inv_mass.data(), *inv_inertia = p_.inv_inertia.data();
  double *vx = p_.vx.data(), *vy = p_.vy.data(), *om = p_.omega.data();
  std::array<double, 4>* wall_xi = wall_history_.data();
  const double width = cfg_.width, height = cfg_.height, gx = cfg_.gx, gy = cfg_.gy;
  const bool wet_walls = wall_law_ != nullptr;
  std::array<std::uint8_t, 4>* wall_wet = wall_bridge_.data();
  const double wall_reach = wall_reach_;
#pragma omp parallel for schedule(static) reduction(+ : too_deep)
  for (std::size_t i = 0; i < n; ++i) {
    double fx = sum[i].fx, fy = sum[i].fy, ft = sum[i].ft;
    sum[i] = {0.0, 0.0, 0.0};
    for (auto k = static_cast<std::size_t>(rstart[i]); k < static_cast<std::size_t>(rstart[i + 1]); ++k) {
      const auto q = static_cast<std::size_t>(rpairs[k]);
      fx -= pair_fx[q];
      fy -= pair_fy[q];
      ft += pair_ft[q];
    }
    // Most particles are clear of every wall by more than a wall bridge reaches: a wall
    // then only forgets its spring and its bridge.
    double deepest = wall_overlap(0, x[i], y[i], rad[i], width, height);
    for (int w = 1; w < 4; ++w) deepest = std::max(deepest, wall_overlap(w, x[i], y[i], rad[i], width, height));
    if (deepest > -wall_reach) {
      too_deep += wall_forces(i, dt_history, fx, fy, ft);
    } else {
      wall_xi[i] = {0.0, 0.0, 0.0, 0.0};
      if (wet_walls) wall_wet[i] = {0, 0, 0, 0};
    }
    f_x[i] = fx + mass[i] * gx + (external ? f_x[i] : 0.0);
    f_y[i] = fy + mass[i] * gy + (external ? f_y[i] : 0.0);
    torque[i] = lever[i] * ft + (external ? torque[i] : 0.0);
    vx[i] += kick * f_x[i] * inv_mass[i];
    vy[i] += kick * f_y[i] * inv_mass[i];
    om[i] += kick * torque[i] * inv_inertia[i];
  }
  too_deep_ = too_deep;
}

int DemSystem::wall_forces(std::size_t i, double dt_history, double& fx, double& fy, double& ft) {
  const double x = p_.x[i], y = p_.y[i], r = p_.radius[i];
  const cohesion::CohesionLaw* wall_law = wall_law_.get();
  const double factor = cfg_.cohesion.wall_force_factor, gap_ratio = cfg_.cohesion.gap_ratio;
  int too_deep = 0;
  for (int w = 0; w < 4; ++w) {
    double& xi = wall_history_[i][static_cast<std::size_t>(w)];
    std::uint8_t& wet = wall_bridge_[i][static_cast<std::size_t>(w)];
    const double overlap = wall_overlap(w, x, y, r, cfg_.width, cfg_.height);
    if (overlap <= 0.0) {
      xi = 0.0;
      if (wall_law) {  // apart: the bridge pulls towards the wall until it ruptures
        const bool acts = wet != 0 || !cohesion_->forms_on_contact;
        const double f_coh =
            acts ? factor * wall_law->force(2.0 * cfg_.cohesion.radius_ratio * r, -gap_ratio * overlap) : 0.0;
        wet = f_coh > 0.0;
        fx += f_coh * kWallNx[w];
        fy += f_coh * kWallNy[w];
      }
      continue;
    }
    wet = 1;
    const ContactForce f = law_.force(wall_kinematics(w, overlap, v_pred_.vx[i], v_pred_.vy[i], v_pred_.omega[i], p_.lever[i]),
                                      law_.eta(p_.mass[i]), xi, dt_history);
    const double f_n = wall_law ? f.normal - wall_contact_cohesion_ * r : f.normal;
    fx += -f_n * kWallNx[w] - f.tangential * kWallNy[w];
    fy += -f_n * kWallNy[w] + f.tangential * kWallNx[w];
    ft += f.tangential;
    xi = f.history;
    too_deep += overlap > kMaxOverlapOverRadius * r;
  }
  return too_deep;
}

bool DemSystem::healthy(std::size_t i) const {
  return healthy_state(p_.x[i], p_.y[i], p_.vx[i], p_.vy[i], p_.omega[i], cfg_.width, cfg_.height);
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

template <class F>
void DemSystem::for_each_listed_pair(F&& f) const {
  const auto& start = list_.row_start();
  const auto& nbr = list_.neighbors();
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nbr[k]);
      f(k, i, j, p_.radius[i] + p_.radius[j] - std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]));
    }
}

void DemSystem::check_overlap() const {
  if (too_deep_ == 0) return;
  std::ostringstream s;
  s << "DEM blow-up at t = " << t_ << " s (step " << step_ << "): an overlap reached " << largest_overlap_ratio()
    << " of the particle radius (limit " << kMaxOverlapOverRadius << "); the spring k_n = " << law_.k_n
    << " N/m is too soft for the load or the impact speed.";
  throw SimulationError(s.str());
}

double DemSystem::largest_overlap_ratio() const {
  double largest = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (int w = 0; w < 4; ++w)
      largest = std::max(largest, wall_overlap(w, p_.x[i], p_.y[i], p_.radius[i], cfg_.width, cfg_.height) / p_.radius[i]);
  for_each_listed_pair([&](std::size_t, std::size_t i, std::size_t j, double overlap) {
    largest = std::max(largest, overlap / std::min(p_.radius[i], p_.radius[j]));
  });
  return largest;
}

void DemSystem::step() {
  if (!prepared_) prepare();
  const double dt = cfg_.dt, half = 0.5 * cfg_.dt;
  const std::size_t n = p_.size();

  // Half-kick, drift, predict; and catch a blow-up before it reaches the cell grid. Local
  // pointers, as the force passes have: through the members every store would reload them.
  double *x = p_.x.data(), *y = p_.y.data(), *vx = p_.vx.data(), *vy = p_.vy.data(), *om = p_.omega.data();
  double *vx_pred = v_pred_.vx.data(), *vy_pred = v_pred_.vy.data(), *om_pred = v_pred_.omega.data();
  const double *fx = f_.fx.data(), *fy = f_.fy.data(), *torque = f_.torque.data();
  const double *inv_mass = p_.inv_mass.data(), *inv_inertia = p_.inv_inertia.data();
  const double width = cfg_.width, height = cfg_.height;
  std::int64_t n_bad = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : n_bad)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += half * fx[i] * inv_mass[i];
    vy[i] += half * fy[i] * inv_mass[i];
    om[i] += half * torque[i] * inv_inertia[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    vx_pred[i] = vx[i] + half * fx[i] * inv_mass[i];
    vy_pred[i] = vy[i] + half * fy[i] * inv_mass[i];
    om_pred[i] = om[i] + half * torque[i] * inv_inertia[i];
    n_bad += !healthy_state(x[i], y[i], vx[i], vy[i], om[i], width, height);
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
  for_each_listed_pair([&](std::size_t k, std::size_t, std::size_t, double overlap) {
    if (overlap > 0.0) e.elastic += law_.elastic_energy(overlap, pair_history_[k]);
  });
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
