#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <sstream>
#include <vector>

#include "analysis/holds.hpp"
#include "solver/coupling/diffusion_filter.hpp"
#include "solver/coupling/weights.hpp"

namespace spa::studies {

namespace {

constexpr Interval kAny{};

// The scenario's own keys, in three runs between which the laws' sections go. Defaults are
// the paper's common values (Table 1); scenario files set the rest.
constexpr KeyDecl kBedKeys[] = {
    {"scenario.name", ValueType::text, "", "", kAny, "scenario name"},
    {"scenario.description", ValueType::text, "", "", kAny, "one-line description"},
    {"bed.width", ValueType::real, "m", "", positive(), "bed width W"},
    {"bed.height", ValueType::real, "m", "", positive(), "bed height H"},
    {"bed.d", ValueType::real, "m", "", positive(), "original particle diameter d_p"},
    {"bed.rho_p", ValueType::real, "kg/m^3", "", positive(), "particle density rho_p"},
    {"bed.n_particles", ValueType::integer, "", "270000", Interval{1.0, 1e9, true, true},
     "particles of the original bed (m = 1); an SPA bed at m has n/m^2"},
};
constexpr KeyDecl kFlowKeys[] = {
    {"gas.cell_over_d", ValueType::real, "", "4", Interval{1.0, 100.0, true, true},
     "gas cell size over the representative diameter d' (when gas.cell_size is 0)"},
    {"gas.cell_size", ValueType::real, "m", "0", non_negative(),
     "gas cell size, the same for every m (0: gas.cell_over_d d'); at least the footprint of the ladder's largest d'"},
    {"gas.walls", ValueType::text, "", "no_slip", kAny, "side walls: no_slip or free_slip"},
    {"inlet.u0", ValueType::text, "m/s", "", kAny,
     "superficial inlet velocity u0(t): piecewise-linear 't:u0' points, comma separated (s:m/s)"},
    {"defluidization.protocol", ValueType::text, "", "ramp", kAny,
     "ramp: inlet.u0 throughout; stepped: from defluidization.start, u0 held at each of defluidization.u0_steps "
     "until dP is steady (analysis/holds.hpp), and the run ends with the last hold"},
    {"defluidization.start", ValueType::real, "s", "0", non_negative(), "when the stepped protocol takes over the inlet"},
    {"defluidization.u0_steps", ValueType::text, "m/s", "none", kAny,
     "the stepped protocol's u0, decreasing, comma separated; at least six, three on each side of u_mf"},
    {"coupling.drag", ValueType::text, "", "ergun_wen_yu", kAny, "drag law (spa-validate list)"},
    {"coupling.dt_over_tc", ValueType::real, "", "0.05", Interval{0.0, 0.1, false, true},
     "DEM time step over the contact time t_c"},
    {"coupling.dem_substeps", ValueType::integer, "", "20", Interval{1.0, 1000.0, true, true},
     "DEM steps per gas step"},
    {"coupling.bandwidth", ValueType::real, "m", "0", non_negative(),
     "averaging length b of the voidage and the drag, the same for every m (0: the gas cell); at least 2.21 times "
     "the ladder's largest d' (solver/coupling/diffusion_filter.hpp)"},
    {"mobility.rate", ValueType::real, "1/s", "0", kAny,
     "the mobility experiment (solver/coupling/fluctuation_relaxation.hpp): each particle's velocity relaxed at this "
     "rate toward its gas cell's mean, momentum kept; above 0 damps, below 0 amplifies the fluctuation; 0: off"},
    {"mobility.from", ValueType::real, "s", "0", non_negative(), "when the mobility experiment starts"},
    {"mobility.noise", ValueType::real, "m/s", "0", non_negative(),
     "random zero-mean kicks about the gas cell's mean that hold the fluctuation at this value per component "
     "against mobility.rate (above 0); 0: none"},
    {"cohesion.model", ValueType::text, "", "none", kAny, "cohesion law (spa-validate list)"},
    {"cohesion.gap", ValueType::text, "", "representative", kAny,
     "gap the law sees for a representative pair h' apart: representative (h') or scaled (h'/m); see solver/spa/scaling.hpp"},
    {"cohesion.walls", ValueType::text, "", "dry", kAny,
     "dry: walls feel no cohesion; wet: particle-wall pairs feel the law too (at twice the radius, Derjaguin)"},
    {"cohesion.wall_bridges", ValueType::text, "", "m3", kAny,
     "wet walls at m > 1: m3 (the pairs' m^3, the wall's adhesion stress m times the original's) or m2 (the "
     "original's stress); see solver/spa/scaling.hpp"},
    {"cohesion.pair_bridges", ValueType::text, "", "m3", kAny,
     "particle pairs at m > 1: m3 (eq 13; the bed's adhesion stress, its tensile strength, m times the original's) "
     "or m2 (the original's stress: an experiment, issue 28 §7); see solver/spa/scaling.hpp"},
};
constexpr KeyDecl kRunKeys[] = {
    {"run.t_end", ValueType::real, "s", "", positive(), "simulated time"},
    {"analysis.snapshot_start", ValueType::real, "s", "", non_negative(), "first voidage snapshot"},
    {"analysis.snapshot_count", ValueType::integer, "", "50", Interval{1.0, 1e6, true, true},
     "voidage snapshots for the bubble analysis"},
    {"analysis.snapshot_span", ValueType::real, "s", "1.28", positive(), "time the snapshots cover"},
    {"analysis.eps_bcl", ValueType::text, "", "0.6,0.7,0.8", kAny, "bubble contour voidages, comma separated"},
    {"analysis.particle_interval", ValueType::real, "s", "0.1", positive(),
     "time between particle snapshots (VTK PolyData, for pictures)"},
    {"analysis.cell_over_d", ValueType::real, "", "2", Interval{1.0, 100.0, true, true},
     "voidage snapshot (analysis grid) cell size over d', independent of the gas grid (when analysis.cell_size is 0)"},
    {"analysis.cell_size", ValueType::real, "m", "0", non_negative(),
     "analysis grid cell size, the same for every m (0: analysis.cell_over_d d'); at least the largest d's footprint"},
};

// A law's default as a scenario file would spell it: 10 significant digits, exponent
// without leading zeros ("1.75e-5", "0.2857142857").
std::string default_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  std::string t = buf;
  if (const auto e = t.find('e'); e != std::string::npos) {
    const std::size_t digits = e + 2;
    while (t.size() > digits + 1 && t[digits] == '0') t.erase(digits, 1);
  }
  return t;
}

// Every cohesion law's parameters, each name once, in table order.
std::vector<ParamDecl<cohesion::CohesionParams>> cohesion_params() {
  std::vector<ParamDecl<cohesion::CohesionParams>> out;
  for (const cohesion::CohesionModel& m : cohesion::cohesion_models())
    for (const auto& d : m.params)
      if (std::none_of(out.begin(), out.end(), [&](const auto& o) { return o.name == d.name; })) out.push_back(d);
  return out;
}

class SchemaBuilder {
 public:
  void own(std::span<const KeyDecl> keys) { keys_.insert(keys_.end(), keys.begin(), keys.end()); }
  template <class Params, class Decls>
  void law(const std::string& section, const Decls& decls) {
    const Params defaults{};
    for (const ParamDecl<Params>& d : decls) {
      const std::string& key = text_.emplace_back(section + "." + std::string(d.name));
      const std::string& value = text_.emplace_back(default_text(defaults.*d.field));
      keys_.push_back({key, ValueType::real, d.unit, value, d.range, d.description});
    }
  }
  std::span<const KeyDecl> keys() const { return keys_; }

 private:
  std::deque<std::string> text_;  // stable storage for the built keys' views
  std::vector<KeyDecl> keys_;
};

}  // namespace

std::span<const KeyDecl> scenario_schema() {
  static const SchemaBuilder schema = [] {
    SchemaBuilder b;
    b.own(kBedKeys);
    b.law<ContactMaterial>("contact", kContactParams);
    b.law<GasConfig>("gas", kGasParams);
    b.own(kFlowKeys);
    b.law<analysis::HoldRule>("defluidization", analysis::kHoldParams);
    b.law<cohesion::CohesionParams>("cohesion", cohesion_params());
    b.own(kRunKeys);
    return b;
  }();
  return schema.keys();
}

InletTable parse_inlet(const std::string& text, const std::string& origin) {
  InletTable table;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto colon = item.find(':');
    double t = 0.0, u = 0.0;
    std::istringstream pt(colon == std::string::npos ? "" : item.substr(0, colon));
    std::istringstream pu(colon == std::string::npos ? "" : item.substr(colon + 1));
    if (colon == std::string::npos || !(pt >> t) || !(pu >> u))
      throw ParameterError(origin + ": inlet.u0 point '" + item + "' is not 't:u0' (seconds:metres per second)");
    table.points.emplace_back(t, u);
  }
  try {
    table.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(origin + ": " + e.what());
  }
  return table;
}

namespace {

// The cell of a grid (section "gas" or "analysis"): <section>.cell_size when set, one
// physical mesh for every m of a scenario, else <section>.cell_over_d d'. A physical cell
// must hold the footprint of the ladder's largest representative particle (the coupling's
// rule, coupling/weights.hpp), or m = 6 could not run on the mesh m = 1 ran on; the ladder
// is the study's (a mesh study at m = 1 alone may go finer).
double grid_cell(const Settings& s, const std::string& section, double d, int m, int largest_m) {
  const double size = s.real(section + ".cell_size");
  if (size == 0.0) return s.real(section + ".cell_over_d") * (m * d);  // as d' = m d elsewhere, to the bit
  const int m_largest = std::max(m, largest_m);
  const double d_largest = m_largest * d;
  if (size < footprint_side(d_largest)) {
    char why[256];
    std::snprintf(why, sizeof why, ": %s.cell_size = %g m is smaller than the footprint %g m of d' = %g m at m = %d",
                  section.c_str(), size, footprint_side(d_largest), d_largest, m_largest);
    throw ParameterError(s.origin(section + ".cell_size") + why + " (the same mesh serves every m of the ladder)");
  }
  return size;
}

// A key with two allowed values: true for `first`, false for `second`, else an error naming both.
bool is_first_of(const Settings& s, std::string_view key, std::string_view first, std::string_view second) {
  const std::string& v = s.text(key);
  if (v != first && v != second)
    throw ParameterError(s.origin(key) + ": " + std::string(key) + " = '" + v + "'; allowed: " + std::string(first) + ", " +
                         std::string(second));
  return v == first;
}

int cells_across(double length, double cell) { return std::max(1, static_cast<int>(std::floor(length / cell))); }


}  // namespace

RunSetup make_run_setup(const Settings& s, const SpaScaling& spa, std::uint64_t seed, int largest_m) {
  s.validate();
  spa.validate();
  RunSetup r;
  r.spa = spa;
  const double d = s.real("bed.d"), rho_p = s.real("bed.rho_p"), d_rep = spa.m * d;
  const long n = s.integer("bed.n_particles") / (static_cast<long>(spa.m) * spa.m);
  if (n < 1)
    throw ParameterError(s.origin("bed.n_particles") + ": bed.n_particles = " + s.text("bed.n_particles") +
                         " leaves no particle at m = " + std::to_string(spa.m));

  ContactMaterial original;
  for (const auto& d : kContactParams) original.*d.field = s.real("contact." + std::string(d.name));
  cohesion::CohesionParams coh;
  for (const auto& d : cohesion_params()) coh.*d.field = s.real("cohesion." + std::string(d.name));

  r.dem.width = s.real("bed.width");
  r.dem.height = s.real("bed.height");
  r.dem.material = spa.contact(original);
  r.dem.cohesion = spa.cohesion(s.text("cohesion.model"), coh,
                                parse_bridge_gap(s.text("cohesion.gap"), s.origin("cohesion.gap") + ": cohesion.gap"),
                                parse_bridge_stress(s.text("cohesion.wall_bridges"),
                                                    s.origin("cohesion.wall_bridges") + ": cohesion.wall_bridges"),
                                parse_bridge_stress(s.text("cohesion.pair_bridges"),
                                                    s.origin("cohesion.pair_bridges") + ": cohesion.pair_bridges"));
  r.dem.cohesion.walls = !is_first_of(s, "cohesion.walls", "dry", "wet");
  // Every bed of a scenario steps with the original pair's contact time, so that neither the
  // DEM step nor the gas step (dem_substeps of it) varies with m or arm: an SPA pair's t_c
  // equals the original's (k' = m³ k, M' = m³ M), a naive pair's is m^1.5 longer, and its
  // own step would let the control run its gas 15 times coarser in time at m = 6.
  r.dem.dt = s.real("coupling.dt_over_tc") * HookeContact(original).contact_time(0.5 * sphere_mass(rho_p, d));
  r.dem.validate();

  r.bed = {.n = static_cast<std::int32_t>(n), .d = d_rep, .rho_p = rho_p, .seed = seed, .rest_d = d,
           .lever_ratio = spa.rotation_ratio()};

  r.gas.width = r.dem.width;
  r.gas.height = r.dem.height;
  const double cell = grid_cell(s, "gas", d, spa.m, largest_m), analysis_cell = grid_cell(s, "analysis", d, spa.m, largest_m);
  r.gas.nx = cells_across(r.gas.width, cell);
  r.gas.ny = cells_across(r.gas.height, cell);
  r.analysis_nx = cells_across(r.gas.width, analysis_cell);
  r.analysis_ny = cells_across(r.gas.height, analysis_cell);
  r.gas.depth = d_rep;
  for (const auto& d : kGasParams) r.gas.*d.field = s.real("gas." + std::string(d.name));
  r.gas.walls = is_first_of(s, "gas.walls", "no_slip", "free_slip") ? SideWall::no_slip : SideWall::free_slip;
  r.gas.inlet = parse_inlet(s.text("inlet.u0"), s.origin("inlet.u0"));
  r.gas.validate();

  r.coupling.drag = s.text("coupling.drag");
  r.coupling.dem_substeps = static_cast<int>(s.integer("coupling.dem_substeps"));
  r.coupling.bandwidth = s.real("coupling.bandwidth");
  r.coupling.mobility = {.rate = s.real("mobility.rate"), .from = s.real("mobility.from"), .noise = s.real("mobility.noise")};
  r.coupling.spa = spa;
  r.coupling.probe_height = r.dem.height;
  try {
    r.coupling.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(s.origin("coupling.drag") + ": " + e.what());
  }
  r.t_end = s.real("run.t_end");
  r.stepped = stepped_protocol(s, r.t_end);
  return r;
}

void check_coupling_bandwidth(const Settings& s, const RunSetup& r, int largest_m) {
  const double b = r.coupling.bandwidth;
  const int m_largest = std::max(r.spa.m, largest_m);
  const double d_largest = m_largest * r.bed.d / r.spa.m;
  const double phi = self_solid_fraction(d_largest, d_largest, r.gas.dx(), r.gas.dy(), b);
  if (phi <= kMaxSelfSolid) return;
  char why[512];
  std::snprintf(why, sizeof why,
                ": coupling.bandwidth = %g m is too narrow for d' = %g m at m = %d: a lone representative would see %.3f "
                "of its own solid (at most %.3f, solver/coupling/diffusion_filter.hpp); set it to at least %.3g m "
                "(one bandwidth serves every m of the ladder)",
                b, d_largest, m_largest, phi, kMaxSelfSolid, min_bandwidth(d_largest, d_largest));
  throw ParameterError(s.origin("coupling.bandwidth") + why);
}

}  // namespace spa::studies
