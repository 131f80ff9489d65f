#include "bed.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "params.hpp"

namespace spa {

namespace {

constexpr double kLatticeSpacing = 1.25;  // pouring lattice spacing / d

class SettlingDrag final : public ExternalForce {
 public:
  explicit SettlingDrag(double tau) : inv_tau_(1.0 / tau) {}
  void add_to(const Particles& p, Forces& f) override {
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      f.fx[i] -= p.mass[i] * p.vx[i] * inv_tau_;
      f.fy[i] -= p.mass[i] * p.vy[i] * inv_tau_;
    }
  }

 private:
  double inv_tau_;
};

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

void BedSpec::validate() const {
  require_in("bed N (particle count)", n, "", Interval{0.0, 2e9, false, true});
  require_in("bed d (diameter)", d, "m", positive());
  require_in("bed rho_p (particle density)", rho_p, "kg/m^3", positive());
  require_in("bed settle_tau_over_tg", settle_tau_over_tg, "", positive());
  require_in("bed settle_speed", settle_speed, "", positive());
  require_in("bed settle_max_over_tg", settle_max_over_tg, "", positive());
  require_in("bed rest_ke", rest_ke, "", positive());
  require_in("bed rest_d", rest_d, "m", non_negative());
  require_in("bed lever_ratio", lever_ratio, "", open_closed(0.0, 1.0));
}

namespace {

// n steps, asking `stop` before each: stepping one at a time is the same integration.
void run_unless_stopped(DemSystem& s, std::int64_t n, const StopRequested& stop) {
  for (std::int64_t k = 0; k < n; ++k) {
    if (stop && stop()) throw PourStopped{};
    s.step();
  }
}

}  // namespace

namespace {

// The pouring lattice: sites row by row from the bottom, in the order of their ids.
struct Lattice {
  std::vector<ParticleSpec> sites;
  std::vector<std::size_t> row_start;  // sites of row k: [row_start[k], row_start[k + 1])
  double top = 0.0;                    // top of the highest disc, m
};

// Sites 1.25 d apart, jittered by up to 45% of the gap so no two discs touch; the partly
// filled top row takes a random subset of its sites.
Lattice lattice(const DemConfig& cfg, const BedSpec& bed) {
  const double a = kLatticeSpacing * bed.d;
  const auto cols = static_cast<std::int64_t>((cfg.width - bed.d) / a) + 1;
  const std::int64_t rows = (bed.n + cols - 1) / cols;
  Lattice l;
  l.top = 0.5 * bed.d + (rows - 1) * a + 0.5 * bed.d;
  if (cols < 1 || l.top > cfg.height) {
    std::ostringstream s;
    s << "bed of N = " << bed.n << " particles of d = " << bed.d << " m does not fit in the " << cfg.width << " x "
      << cfg.height << " m box while pouring (needs " << l.top << " m of height at " << kLatticeSpacing
      << " d spacing); use a taller box or fewer particles";
    throw ParameterError(s.str());
  }
  std::mt19937_64 rng(bed.seed);
  const double x0 = 0.5 * (cfg.width - (cols - 1) * a);
  const double jitter = 0.45 * (a - bed.d);
  std::vector<std::int64_t> last_row(static_cast<std::size_t>(cols));
  std::iota(last_row.begin(), last_row.end(), 0);
  std::shuffle(last_row.begin(), last_row.end(), rng);
  const std::int64_t in_last = bed.n - (rows - 1) * cols;
  std::sort(last_row.begin(), last_row.begin() + in_last);
  const double m = sphere_mass(bed.rho_p, bed.d);
  for (std::int64_t row = 0; row < rows; ++row) {
    l.row_start.push_back(l.sites.size());
    const std::int64_t count = row + 1 < rows ? cols : in_last;
    for (std::int64_t k = 0; k < count; ++k) {
      const std::int64_t col = row + 1 < rows ? k : last_row[static_cast<std::size_t>(k)];
      ParticleSpec p;
      p.d = bed.d;
      p.mass = m;
      p.lever = bed.lever_ratio * 0.5 * bed.d;
      p.x = std::clamp(x0 + col * a + jitter * (2.0 * uniform(rng) - 1.0), 0.5 * bed.d, cfg.width - 0.5 * bed.d);
      p.y = 0.5 * bed.d + row * a + jitter * (2.0 * uniform(rng) - 1.0) + jitter;
      l.sites.push_back(p);
    }
  }
  l.row_start.push_back(l.sites.size());
  return l;
}

// The lattice falls as one rigid body until the rising bed meets it: every site starts at
// rest and feels only gravity and the settling drag, so all move alike. Stepping those
// particles would change nothing but the cost, so they join the DEM a few rows at a time,
// once something that has left the lattice's motion (landed, bounced, pushed) comes within
// kReach of them; until then each is wherever a free particle would be. One free particle,
// stepped alongside the bed by the same integrator, says where that is. The pour is then
// the one the whole lattice would make, to round-off (test_static_bed.cpp), at the cost of
// the bed and the rows in flight just above it.
class FallingLattice {
 public:
  // The bed is tested after every step, in which a particle moves a few hundredths of d
  // (a tenth of a contact time at ten times sqrt(g d)), so rows join while kReach still
  // separates them from the bed; kBatch more join with them, so that the neighbour list is
  // rebuilt for a group of rows, not for each. follow() throws if the bed ever got there
  // first.
  static constexpr double kReach = 2.0, kBatch = 4.0;  // in d

  FallingLattice(Lattice l, const DemConfig& cfg, ExternalForce& drag)
      : l_(std::move(l)), probe_(probe_config(cfg, l_.sites.front().d)) {
    const double d = l_.sites.front().d;
    probe_.add_particle({.x = 1.5 * d, .y = probe_.config().height - d, .d = d, .mass = l_.sites.front().mass});
    probe_.add_external_force(drag);
    x0_ = probe_.particles().x[0];
    y0_ = probe_.particles().y[0];
  }

  bool empty() const { return next_row_ + 1 >= l_.row_start.size(); }

  // The rows within kReach + kBatch of the floor, before the first step.
  void start(DemSystem& s) { join(s, (kReach + kBatch) * d()); }

  // After each step of `s`: the free particle keeps pace, and the rows the bed is about to
  // reach join it.
  void follow(DemSystem& s) {
    if (empty()) return;
    // One particle: OpenMP's fork and join would cost more than its step.
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    probe_.step();
    omp_set_num_threads(threads);
    const double top = bed_top(s), lowest = lowest_falling();
    if (top > lowest) throw std::logic_error("pour_bed: the bed reached the falling lattice before it joined");
    if (lowest < top + kReach * d()) join(s, top + (kReach + kBatch) * d());
  }

  // Every row, at once: the whole lattice stepped from the start.
  void join_all(DemSystem& s) { join(s, std::numeric_limits<double>::infinity()); }

 private:
  double d() const { return l_.sites.front().d; }

  // Rows whose lowest disc is below `level` (m) join `s`, moving as the free particle.
  void join(DemSystem& s, double level) {
    const Particles& q = probe_.particles();
    for (; !empty() && lowest_falling() < level; ++next_row_)
      for (std::size_t i = l_.row_start[next_row_]; i < l_.row_start[next_row_ + 1]; ++i) {
        ParticleSpec p = l_.sites[i];
        p.x += q.x[0] - x0_;
        p.y += q.y[0] - y0_;
        p.vx = q.vx[0];
        p.vy = q.vy[0];
        if (s.steps() == 0) {
          s.add_particle(p);
        } else {
          s.add_moving_particle(p, probe_.forces().fx[0], probe_.forces().fy[0]);
        }
      }
  }

  // The top of the highest particle in `s` whose velocity is not the free particle's, m (0,
  // the floor, when there is none). A falling row integrates exactly what the free particle
  // does, so its velocity stays the free particle's to the bit until something touches it.
  double bed_top(const DemSystem& s) const {
    const Particles& p = s.particles();
    const double vx = probe_.particles().vx[0], vy = probe_.particles().vy[0];
    const std::size_t n = p.size();
    double top = 0.0;
#pragma omp parallel for schedule(static) reduction(max : top)
    for (std::size_t i = 0; i < n; ++i)
      if (p.vx[i] != vx || p.vy[i] != vy) top = std::max(top, p.y[i] + p.radius[i]);
    return top;
  }

  // The bottom of the lowest disc still falling, m.
  double lowest_falling() const {
    double y = l_.sites[l_.row_start[next_row_]].y;
    for (std::size_t i = l_.row_start[next_row_]; i < l_.row_start[next_row_ + 1]; ++i) y = std::min(y, l_.sites[i].y);
    return y - 0.5 * d() + probe_.particles().y[0] - y0_;
  }

  // Tall enough that the free particle falls as far as the top row without meeting the
  // floor, and narrow, so that its neighbour grid costs nothing.
  static DemConfig probe_config(DemConfig cfg, double d) {
    cfg.height *= 2.0;
    cfg.width = 3.0 * d;
    return cfg;
  }

  Lattice l_;
  DemSystem probe_;
  double x0_ = 0.0, y0_ = 0.0;
  std::size_t next_row_ = 0;
};

}  // namespace

DemSystem pour_bed(const DemConfig& cfg, const BedSpec& bed, const SettleProgress& progress, const StopRequested& stop) {
  cfg.validate();
  bed.validate();
  if (!(cfg.gx == 0.0 && cfg.gy < 0.0))
    throw ParameterError("pouring a bed needs gravity along -y (gx = 0, gy < 0): the lattice fills the box from the bottom");
  const double g = -cfg.gy;
  Lattice sites = lattice(cfg, bed);
  const double fall_time = std::sqrt(2.0 * sites.top / g);
  const double t_g = std::sqrt(bed.d / g);
  const double v_tol = bed.settle_speed * std::sqrt(g * bed.d);
  const double tau = bed.settle_tau_over_tg * t_g;
  SettlingDrag drag(tau);
  FallingLattice falling(std::move(sites), cfg, drag);
  DemSystem s(cfg);
  if (bed.feed_lattice) {
    falling.start(s);
  } else {
    falling.join_all(s);
  }
  s.add_external_force(drag);
  const auto chunk = std::max<std::int64_t>(1, static_cast<std::int64_t>(t_g / cfg.dt));  // rest is tested every t_g
  while (true) {
    for (std::int64_t k = 0; k < chunk; ++k) {
      run_unless_stopped(s, 1, stop);
      falling.follow(s);
    }
    const double v_max = s.max_speed();
    if (progress) progress(s.time(), v_max);
    if (falling.empty() && s.time() > fall_time && v_max < v_tol) break;
    if (s.time() > bed.settle_max_over_tg * t_g) {
      std::ostringstream msg;
      msg << "bed did not settle within settle_max_over_tg = " << bed.settle_max_over_tg << " t_g = "
          << bed.settle_max_over_tg * t_g << " s (largest speed " << v_max << " m/s, threshold " << v_tol << " m/s)";
      throw SimulationError(msg.str());
    }
  }
  s.remove_external_force(drag);
  const double d_rest = bed.rest_d > 0.0 ? bed.rest_d : bed.d;
  while (true) {
    run_unless_stopped(s, chunk, stop);
    const double ke = kinetic_over_weight(s, d_rest);
    if (progress) progress(s.time(), s.max_speed());
    if (ke < bed.rest_ke) break;
    if (s.time() > bed.settle_max_over_tg * t_g) {
      std::ostringstream msg;
      msg << "bed did not come to rest within settle_max_over_tg = " << bed.settle_max_over_tg << " t_g = "
          << bed.settle_max_over_tg * t_g << " s (kinetic energy per particle " << ke << " M g d, at rest below "
          << bed.rest_ke << ")";
      throw SimulationError(msg.str());
    }
  }
  return s;
}

double kinetic_over_weight(const DemSystem& s, double d_rest) {
  const Particles& p = s.particles();
  if (p.size() == 0) return 0.0;
  const double mass = std::accumulate(p.mass.begin(), p.mass.end(), 0.0);
  const Energy e = s.energy();
  const double g = std::hypot(s.config().gx, s.config().gy);
  return (e.translational + e.rotational) / (mass * g * d_rest);
}

void tag_half_sets(DemSystem& s) {
  const Particles& p = s.particles();
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return p.y[a] != p.y[b] ? p.y[a] < p.y[b] : p.id[a] < p.id[b];
  });
  std::vector<std::int32_t> tag_by_id(p.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    tag_by_id[static_cast<std::size_t>(p.id[order[k]])] =
        static_cast<std::int32_t>(k < order.size() / 2 ? HalfSet::lower : HalfSet::upper);
  s.set_tags(tag_by_id);
}

namespace {

// Area of a disc of radius r centred at height yc below the line y = h.
double disc_area_below(double yc, double r, double h) {
  const double u = std::clamp((h - yc) / r, -1.0, 1.0);
  return r * r * (0.5 * std::numbers::pi + u * std::sqrt(1.0 - u * u) + std::asin(u));
}

// The discs' area fraction in horizontal slabs `slab` thick from the floor up, each disc
// shared between the slabs it spans by its exact area in each.
std::vector<double> area_profile(std::span<const double> y, std::span<const double> radius, double width, double slab) {
  double top = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) top = std::max(top, y[i] + radius[i]);
  std::vector<double> area(static_cast<std::size_t>(top / slab) + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const auto k0 = static_cast<std::size_t>(std::max(0.0, (y[i] - radius[i]) / slab));
    const auto k1 = std::min(area.size() - 1, static_cast<std::size_t>((y[i] + radius[i]) / slab));
    for (std::size_t k = k0; k <= k1; ++k)
      area[k] += disc_area_below(y[i], radius[i], (k + 1) * slab) - disc_area_below(y[i], radius[i], k * slab);
  }
  for (double& a : area) a /= width * slab;
  return area;
}

// Where the profile, read from the top down, first reaches `level`: linear between slab
// centres, which puts a sharp step at its own height.
double surface_of(const std::vector<double>& phi, double slab, double level) {
  for (std::size_t k = phi.size(); k-- > 0;) {
    if (phi[k] < level) continue;
    const double above = k + 1 < phi.size() ? phi[k + 1] : 0.0;
    return (k + 0.5) * slab + (phi[k] - level) / (phi[k] - above) * slab;
  }
  return 0.0;
}

// The window 3 d_w inside the walls, the floor and a surface at h, and its packing fraction.
BedShape window_below(std::span<const double> x, std::span<const double> y, std::span<const double> radius, double width,
                      double d_w, double h) {
  BedShape shape{.height = h, .x_lo = 3 * d_w, .x_hi = width - 3 * d_w, .y_lo = 3 * d_w, .y_hi = h - 3 * d_w};
  if (!(shape.x_hi > shape.x_lo && shape.y_hi > shape.y_lo)) return shape;
  double area = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (shape.in_window(x[i], y[i])) area += std::numbers::pi * radius[i] * radius[i];
  shape.packing_fraction = area / ((shape.x_hi - shape.x_lo) * (shape.y_hi - shape.y_lo));
  return shape;
}

// The first guess of the surface: the mean over columns 2 d_w wide of the top particle's top.
double column_tops(std::span<const double> x, std::span<const double> y, std::span<const double> radius, double width,
                   double d_w) {
  const int n_cols = std::max(1, static_cast<int>(width / (2.0 * d_w)));
  std::vector<double> col_top(static_cast<std::size_t>(n_cols), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int c = std::clamp(static_cast<int>(x[i] / width * n_cols), 0, n_cols - 1);
    col_top[static_cast<std::size_t>(c)] = std::max(col_top[static_cast<std::size_t>(c)], y[i] + radius[i]);
  }
  return std::accumulate(col_top.begin(), col_top.end(), 0.0) / n_cols;
}

}  // namespace

BedShape measure_bed_shape(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                           double width, double d_window) {
  if (x.empty()) return {};
  const double d_w = d_window > 0.0 ? d_window : 2.0 * *std::max_element(radius.begin(), radius.end());
  const std::vector<double> phi = area_profile(y, radius, width, d_w);
  double h = column_tops(x, y, radius, width, d_w);
  for (int pass = 0; pass < 5; ++pass) {
    const BedShape w = window_below(x, y, radius, width, d_w, h);
    if (!(w.packing_fraction > 0.0)) return w;
    h = surface_of(phi, d_w, 0.5 * w.packing_fraction);
  }
  return window_below(x, y, radius, width, d_w, h);
}

BedStats measure_bed(const DemSystem& s, double d_window) {
  const Particles& p = s.particles();
  const DemConfig& cfg = s.config();
  BedStats st;
  if (p.size() == 0) return st;
  const BedShape shape = measure_bed_shape(p.x, p.y, p.radius, cfg.width, d_window);
  st.height = shape.height;
  st.packing_fraction = shape.packing_fraction;
  st.coordination = 2.0 * static_cast<double>(s.contact_count()) / static_cast<double>(p.size());
  const WallLoads loads = s.wall_loads();
  st.bottom_force = loads.normal[static_cast<int>(Wall::bottom)];
  st.wall_vertical = -loads.vertical_total();
  const double g = std::hypot(cfg.gx, cfg.gy);
  for (double m : p.mass) st.weight += m * g;
  return st;
}

}  // namespace spa
