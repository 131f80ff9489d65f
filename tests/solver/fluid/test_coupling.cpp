// Gas and particles together: momentum exchange, a settling particle's terminal velocity,
// a frozen packed bed against Ergun.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <numbers>

#include "fixtures.hpp"
#include "solver/coupling/cfd_dem.hpp"
#include "solver/drag/ergun_wen_yu.hpp"

namespace spa::test {
namespace {

constexpr double kMuF = 1.75e-5, kRhoF = 1.15;  // air, Pa s and kg/m^3

// With and without the averaging kernel (b = 6 mm: 1.2 cells, 3 d).
class Momentum : public ::testing::TestWithParam<double> {};

TEST_P(Momentum, GivenToParticlesIsTakenFromTheGasToRoundOff) {
  const double d = 2e-3;
  DemSystem bed = pour_bed(dem_config(0.06, 0.12, d, 2650.0), {.n = 400, .d = d, .rho_p = 2650.0});
  CfdDem s(std::move(bed), gas_config(0.06, 0.12, 12, 24, d, 0.8), {.bandwidth = GetParam()});
  for (int k = 0; k < 20; ++k) {
    s.step();
    const Vec2 on_particles = s.drag_on_particles(), on_gas = s.force_on_gas();
    const double scale = std::hypot(on_particles.x, on_particles.y);
    ASSERT_GT(scale, 0.0);
    EXPECT_NEAR(on_particles.x, -on_gas.x, 1e-12 * scale);
    EXPECT_NEAR(on_particles.y, -on_gas.y, 1e-12 * scale);
  }
}

INSTANTIATE_TEST_SUITE_P(Coupling, Momentum, ::testing::Values(0.0, 0.006),
                         [](const auto& info) { return info.param == 0.0 ? "FootprintOnly" : "Bandwidth6mm"; });

// The drag law's terminal slip w for a particle of diameter d at voidage eps: drag balances
// weight less buoyancy, β V_p w/(1 − ε) = (ρ_p − ρ_f) V_p g. Bisection on the law itself.
double law_terminal_slip(const drag::DragModel& law, double d, double rho_p, double eps) {
  const double v_p = std::numbers::pi / 6.0 * d * d * d;
  const double load = (rho_p - kRhoF) * v_p * 9.81;
  double lo = 0.0, hi = 100.0;
  for (int k = 0; k < 200; ++k) {
    const double w = 0.5 * (lo + hi);
    const double f = law.beta({eps, d, kMuF, kRhoF, w}) * v_p * w / (1.0 - eps);
    (f < load ? lo : hi) = w;
  }
  return 0.5 * (lo + hi);
}

struct SettlingCase {
  const char* name;
  double d, rho_p;
  double u0;         // upflow, m/s: the particle stays in a short box (same slip, Galilean)
  double v_start;    // initial particle velocity, m/s: starts away from terminal
  double time;       // simulated, s: several relaxation times w_t/g
  double height;     // box, in cells
  double dt_over_tc; // of the soft test spring: sets dt, within the gas CFL limit
  const char* drag = "ergun_wen_yu";
  bool two_way = true;
};

class Settling : public ::testing::TestWithParam<SettlingCase> {};

TEST_P(Settling, SlipReachesTheDragLawsTerminalVelocity) {
  const SettlingCase c = GetParam();
  // Cells 8 d wide: the particle's own solid fraction in its cell stays below 1%. The
  // particle never touches anything, so a soft spring sets a long DEM step.
  const double cell = 8.0 * c.d, width = 8 * cell, height = c.height * cell;
  DemConfig cfg = dem_config(width, height, c.d, c.rho_p);
  cfg.material.k_n = 1e-3;
  cfg.dt = c.dt_over_tc * HookeContact(cfg.material).contact_time(0.5 * sphere_mass(c.rho_p, c.d));
  DemSystem dem(cfg);
  dem.add_particle({.x = 0.5 * width, .y = 0.75 * height, .d = c.d, .mass = sphere_mass(c.rho_p, c.d), .vy = c.v_start});
  CfdDem s(std::move(dem), gas_config(width, height, 8, static_cast<int>(c.height), c.d, c.u0), {.drag = c.drag, .dem_substeps = 1, .two_way = c.two_way});
  while (s.time() < c.time) s.step();
  s.step_gas();  // an exchange at the final state, so the gas velocity at the particle is current
  const double slip = s.gas_velocity_at(0).y - s.dem().particles().vy[0];
  const double eps_p = s.particle_voidage()[0];
  const double expected = law_terminal_slip(s.drag_model(), c.d, c.rho_p, eps_p);
  EXPECT_NEAR(slip, expected, 0.02 * expected) << c.name << ": eps_p = " << eps_p;
}

// Stokes: d = 50 µm, 800 kg/m^3, w_t ≈ 0.06 m/s (Re ≈ 0.2), relaxation time w_t/g ≈ 6 ms,
// falling from rest in still gas, one-way coupled: two-way, the particle drags the gas of
// its own cell along (measured: the slip then comes out 2–8% low, depending on where in
// its cell the particle is), which is a limit of resolving a particle by a few cells, not
// of the drag law (see CouplingConfig::two_way). Intermediate: d = 0.5 mm sand, w_t ≈ 3.9 m/s (Re ≈ 130),
// w_t/g ≈ 0.4 s, launched downwards at 0.5 m/s into an upflow of about w_t, so that it
// relaxes to terminal slip (six relaxation times) while drifting only ~0.2 m; two-way
// (the self-induced gas velocity is small at this Re: measured slip 0.2% from the law).
INSTANTIATE_TEST_SUITE_P(
    Regimes, Settling,
    ::testing::Values(SettlingCase{"Stokes", 50e-6, 800.0, 0.0, 0.0, 0.05, 40, 0.02, "ergun_wen_yu", false},
                      SettlingCase{"Intermediate", 0.5e-3, 2650.0, 3.92, -0.5, 2.5, 100, 0.01},
                      SettlingCase{"StokesDiFelice", 50e-6, 800.0, 0.0, 0.0, 0.05, 40, 0.02, "di_felice", false}),
    [](const auto& info) { return std::string(info.param.name); });

// Ergun's correlation for the fixed bed, Pa/m: superficial U (m/s), voidage ε, diameter d (m).
double ergun_gradient(double U, double eps, double d) {
  const double s = 1.0 - eps;
  return 150.0 * s * s * kMuF * U / (eps * eps * eps * d * d) + 1.75 * s * kRhoF * U * U / (eps * eps * eps * d);
}

// Mean voidage of the cells whose centres lie between heights y1 and y2 (m).
double mean_voidage(const GasPhase& gas, double y1, double y2) {
  const GasConfig& g = gas.config();
  double sum = 0.0;
  int cells = 0;
  for (int j = 0; j < g.ny; ++j) {
    const double y = (j + 0.5) * g.dy();
    if (y < y1 || y > y2) continue;
    for (int i = 0; i < g.nx; ++i, ++cells) sum += gas.voidage()[gas.cell(i, j)];
  }
  return sum / cells;
}

TEST(PackedBed, FrozenBedPressureGradientFollowsErgun) {
  const double d = 2e-3, u0 = 0.3;
  DemSystem bed = pour_bed(dem_config(0.1, 0.15, d, 2650.0), {.n = 2000, .d = d, .rho_p = 2650.0});
  const double bed_height = measure_bed(bed).height;
  CfdDem s(std::move(bed), gas_config(0.1, 0.15, 12, 18, d, u0), {});
  while (s.time() < 0.6) s.step_gas();  // particles held: a frozen bed

  // Measure over the middle of the bed, away from the distributor and the surface.
  const double y1 = 0.25 * bed_height, y2 = 0.75 * bed_height;
  const double gradient = (s.gas().pressure_drop(y2) - s.gas().pressure_drop(y1)) / (y2 - y1);
  const double eps_bed = mean_voidage(s.gas(), y1, y2);
  const double ergun = ergun_gradient(u0, eps_bed, d);
  EXPECT_NEAR(gradient, ergun, 0.03 * ergun) << "bed voidage " << eps_bed;
  EXPECT_NEAR(s.gas().outflow(), s.gas().inflow(), 1e-8 * s.gas().inflow());
}

// Wen & Yu (1966): Re_mf = sqrt(33.7² + 0.0408 Ar) − 33.7, m/s.
double wen_yu_umf(double d, double rho_p) {
  const double ar = kRhoF * (rho_p - kRhoF) * 9.81 * d * d * d / (kMuF * kMuF);
  return (std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7) * kMuF / (kRhoF * d);
}

// A small Group-D-like bed: 1500 particles of 2 mm sand, 64 mm wide (about 35 d deep),
// cells of 4 d. Deep enough that the distributor, hit by particles raining through the
// slugs, carries only ~1.5% of the weight on average (measured: ~3% at 1000 particles).
struct SmallBed {
  static constexpr double d = 2e-3, rho_p = 2650.0, width = 0.064, height = 0.32;
  static constexpr int n = 1500;
  static CfdDem make(double u0, std::uint64_t seed = 1) {
    DemSystem bed = pour_bed(dem_config(width, height, d, rho_p), {.n = n, .d = d, .rho_p = rho_p, .seed = seed});
    return CfdDem(std::move(bed), gas_config(width, height, 8, 40, d, u0), {.probe_height = 0.3});
  }
};

TEST(FluidizedBed, BelowMinimumFluidizationTheBedStaysAndFollowsErgun) {
  const double u0 = 0.5 * wen_yu_umf(SmallBed::d, SmallBed::rho_p);
  CfdDem s = SmallBed::make(u0);
  const double h0 = measure_bed(s.dem()).height;
  while (s.time() < 0.3) s.step();
  EXPECT_NEAR(measure_bed(s.dem()).height, h0, 0.5 * SmallBed::d) << "a fixed bed does not move";
  const double y1 = 0.25 * h0, y2 = 0.75 * h0;
  const double gradient = (s.gas().pressure_drop(y2) - s.gas().pressure_drop(y1)) / (y2 - y1);
  const double ergun = ergun_gradient(u0, mean_voidage(s.gas(), y1, y2), SmallBed::d);
  EXPECT_NEAR(gradient, ergun, 0.03 * ergun);
}

// The mean of three beds: one bed's mean dP over 0.8 s of slugging scatters by 1.7% around
// the weight from one poured bed to the next (measured over seeds 1-6 at d91ec9f and after,
// mean 0.995 W), so a single bed tested to 3% would fail a sound model one time in ten.
TEST(FluidizedBed, AtTwiceMinimumFluidizationPressureDropCarriesTheBed) {
  const double u_mf = wen_yu_umf(SmallBed::d, SmallBed::rho_p);
  // Bed weight less buoyancy per distributor area (width x depth = one diameter).
  const double m = sphere_mass(SmallBed::rho_p, SmallBed::d);
  const double weight_per_area = SmallBed::n * m * (1.0 - kRhoF / SmallBed::rho_p) * 9.81 / (SmallBed::width * SmallBed::d);
  constexpr int beds = 3;
  double dp_of_beds = 0.0;
  for (std::uint64_t seed = 1; seed <= beds; ++seed) {
    CfdDem s = SmallBed::make(2.0 * u_mf, seed);
    const double h0 = measure_bed(s.dem()).height;
    double h_sum = 0.0;
    int samples = 0;
    while (s.time() < 1.2) {
      s.step();
      if (s.time() < 0.4) continue;  // start-up
      h_sum += measure_bed(s.dem()).height;
      ++samples;
    }
    // The probe (at 0.3 m, above the bed) recorded every gas step.
    const auto& series = s.pressure_history();
    ASSERT_EQ(series.size(), static_cast<std::size_t>(std::lround(s.time() / s.fluid_dt())));
    EXPECT_DOUBLE_EQ(series.back().dp, s.gas().pressure_drop(0.3));
    double dp_sum = 0.0;
    int dp_samples = 0;
    for (const PressureSample& sample : series)
      if (sample.t >= 0.4) {
        dp_sum += sample.dp;
        ++dp_samples;
      }
    dp_of_beds += dp_sum / dp_samples / beds;
    EXPECT_GT(h_sum / samples, 1.05 * h0) << "a fluidized bed expands (seed " << seed << ")";
  }
  EXPECT_NEAR(dp_of_beds, weight_per_area, 0.03 * weight_per_area);
}

TEST(Coupling, DragLawIsChosenByNameAndAnUnknownNameListsTheKnownOnes) {
  DemSystem dem(dem_config(0.01, 0.01, 1e-3, 2650.0));
  dem.add_particle({.x = 0.005, .y = 0.005, .d = 1e-3, .mass = sphere_mass(2650.0, 1e-3)});
  try {
    CfdDem s(std::move(dem), gas_config(0.01, 0.01, 4, 4, 1e-3, 0.0), {.drag = "ergun_wenyu"});
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ergun_wenyu"), std::string::npos) << msg;
    EXPECT_NE(msg.find("di_felice"), std::string::npos) << msg;
  }
}

TEST(Coupling, CellsSmallerThanAParticleAreRefused) {
  DemSystem dem(dem_config(0.01, 0.01, 3e-3, 2650.0));
  dem.add_particle({.x = 0.005, .y = 0.005, .d = 3e-3, .mass = sphere_mass(2650.0, 3e-3)});
  EXPECT_THROW(CfdDem(std::move(dem), gas_config(0.01, 0.01, 8, 8, 3e-3, 0.0), {}), ParameterError);
}

TEST(Coupling, OneAndTwoThreadsGiveTheSameBits) {
  for (double bandwidth : {0.0, 0.006}) {
    auto run = [bandwidth](int threads) {
      return with_threads(threads, [bandwidth] {
        const double d = 2e-3;
        DemSystem bed = pour_bed(dem_config(0.06, 0.12, d, 2650.0), {.n = 400, .d = d, .rho_p = 2650.0});
        CfdDem s(std::move(bed), gas_config(0.06, 0.12, 12, 24, d, 2.0), {.bandwidth = bandwidth});
        for (int k = 0; k < 30; ++k) s.step();
        return std::make_pair(s.dem().particles(), s.gas().p());
      });
    };
    const auto one = run(1), two = run(2);
    EXPECT_TRUE(same_state_bitwise(one.first, two.first)) << "b = " << bandwidth;
    EXPECT_EQ(one.second, two.second) << "b = " << bandwidth;
  }
}

// ---- The averaging length (coupling/diffusion_filter.hpp) ----------------------------
// Group D at the nightly's mesh: original d = 1 mm, cells 7 mm, and the representative of
// m = 6 (d' = 6 mm, 1.17 d' per cell) in a bed one d' deep.
constexpr double kDOriginal = 1e-3, kCell = 0.007, kRhoD = 2650.0;

struct LoneParticle {
  SpaScaling spa;
  double bandwidth;
};

// The drag a lone particle (of spa's m) feels at (x, y) in a still 0.14 x 0.28 m column,
// over the single-particle drag (ε → 1), at a slip w (m/s).
double lone_drag_ratio(const LoneParticle& c, double x, double y, double w) {
  DemConfig cfg = dem_config(0.14, 0.28, kDOriginal, kRhoD);
  cfg.material = c.spa.contact(cfg.material);
  DemSystem dem(cfg);
  ParticleSpec p = c.spa.particle(x, y, kDOriginal, kRhoD);
  p.vy = -w;
  dem.add_particle(p);
  const double d_rep = p.d;
  CfdDem s(std::move(dem), gas_config(0.14, 0.28, 20, 40, d_rep, 0.0),
           {.bandwidth = c.bandwidth, .spa = c.spa});
  s.step_gas();
  const double eps = s.particle_voidage()[0];
  const auto& law = s.drag_model();
  return particle_drag_coefficient(law, c.spa, eps, d_rep, kMuF, kRhoF, w) /
         particle_drag_coefficient(law, c.spa, 1.0 - 1e-12, d_rep, kMuF, kRhoF, w);
}

// The largest drag ratio over 5 x 5 places within one cell in the middle of the column (a
// cell corner at 0.07, 0.14 m) and the slips of the Group D bed (0.3 and 8 m/s).
double worst_lone_drag_ratio(const LoneParticle& c) {
  double worst = 0.0;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b)
      for (double w : {0.3, 8.0})
        worst = std::max(worst, lone_drag_ratio(c, 0.07 + 0.2 * a * kCell, 0.14 + 0.2 * b * kCell, w));
  return worst;
}

const SpaScaling kM6{.m = 6}, kM1{.m = 1};
// The Group D scenarios' bandwidth, 15 mm (2.5 d' at m = 6). The lone representative
// would pass from 13.3 mm on; the tiled bed below needs 15 mm (at 14 mm its worst cell is
// 0.0101 off), and that is what set it.
constexpr double kBandwidthD = 0.015;

TEST(Bandwidth, ALoneRepresentativeFeelsTheSingleParticleDragWhereverItSits) {
  EXPECT_LE(worst_lone_drag_ratio({kM6, kBandwidthD}), 1.10);
}

// The original particle needs no rule of its own: the kernel that m = 6 needs is wider
// than its own would be. (Leaving a particle's own volume out of the voidage it sees would
// also give ε → 1 when alone, but in a cell of one or two representatives it would shift
// the dense bed's voidage by a whole particle, so the kernel, not an exclusion, does it.)
TEST(Bandwidth, ALoneOriginalParticleFeelsTheSingleParticleDragToo) {
  EXPECT_LE(worst_lone_drag_ratio({kM1, kBandwidthD}), 1.10);
}

// The defect the kernel removes: the footprint alone on cells 1.17 d' wide.
TEST(Bandwidth, WithoutTheKernelALoneRepresentativeSeesItsOwnSolid) {
  EXPECT_GT(worst_lone_drag_ratio({kM6, 0.0}), 1.20);
}

TEST(Bandwidth, ABandwidthNarrowerThanTheParticleNeedsIsRefused) {
  DemSystem dem(dem_config(0.14, 0.28, kDOriginal, kRhoD));
  dem.add_particle(kM6.particle(0.07, 0.14, kDOriginal, kRhoD));
  try {
    CfdDem s(std::move(dem), gas_config(0.14, 0.28, 20, 40, 0.006, 0.0), {.bandwidth = 0.010, .spa = kM6});
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("too narrow"), std::string::npos) << msg;
    EXPECT_NE(msg.find("use at least 0.0133"), std::string::npos) << msg;
  }
}

// A box tiled by touching m = 6 representatives (square lattice, 21 x 14 in 0.126 x
// 0.084 m, cells 7 mm: the lattice and the mesh out of step), voidage 1 − π/6.
std::vector<double> lattice_voidage(double bandwidth) {
  const double a = 6 * kDOriginal, w = 21 * a, h = 14 * a;
  DemConfig cfg = dem_config(w, h, kDOriginal, kRhoD);
  cfg.material = kM6.contact(cfg.material);
  DemSystem dem(cfg);
  for (int j = 0; j < 14; ++j)
    for (int i = 0; i < 21; ++i) dem.add_particle(kM6.particle((i + 0.5) * a, (j + 0.5) * a, kDOriginal, kRhoD));
  const CfdDem s(std::move(dem), gas_config(w, h, 18, 12, a, 0.0), {.bandwidth = bandwidth, .spa = kM6});
  return s.voidage();
}

double worst_deviation(const std::vector<double>& eps, double target) {
  double worst = 0.0;
  for (double e : eps) worst = std::max(worst, std::abs(e - target));
  return worst;
}

TEST(Bandwidth, AUniformBedOfRepresentativesGivesItsVoidageInEveryCell) {
  const double bed = 1.0 - std::numbers::pi / 6.0;
  EXPECT_LE(worst_deviation(lattice_voidage(kBandwidthD), bed), 0.01);
  // The footprint alone puts 0, 1 or 2 footprint columns in a cell out of step with them.
  EXPECT_GT(worst_deviation(lattice_voidage(0.0), bed), 0.02);
}

// Particles touching the walls and sitting in the corners: the kernel keeps their solid
// in the box (no-flux walls), so the grid holds what the particles hold.
TEST(Bandwidth, TheGridHoldsTheParticlesSolidVolumeNextToWallsToo) {
  const double r = 3 * kDOriginal, w = 0.14, h = 0.28;
  DemConfig cfg = dem_config(w, h, kDOriginal, kRhoD);
  cfg.material = kM6.contact(cfg.material);
  DemSystem dem(cfg);
  const double places[][2] = {{r, r}, {w - r, r}, {r, h - r}, {w - r, h - r}, {r, 0.1}, {w - r, 0.13},
                              {0.05, r}, {0.09, h - r}, {0.07, 0.14}, {0.0731, 0.2034}};
  for (const auto& xy : places) dem.add_particle(kM6.particle(xy[0], xy[1], kDOriginal, kRhoD));
  const CfdDem s(std::move(dem), gas_config(w, h, 20, 40, 2 * r, 0.0), {.bandwidth = kBandwidthD, .spa = kM6});
  double solid = 0.0;
  for (double e : s.voidage()) solid += (1.0 - e) * kCell * kCell * 2 * r;
  const double particles = std::size(places) * std::numbers::pi / 6.0 * std::pow(2 * r, 3);
  EXPECT_NEAR(solid, particles, 1e-12 * particles);
}

TEST(Coupling, RestartFromACheckpointContinuesBitwise) {
  const double d = 2e-3;
  const DemSystem bed = pour_bed(dem_config(0.06, 0.12, d, 2650.0), {.n = 400, .d = d, .rho_p = 2650.0});
  const GasConfig gas = gas_config(0.06, 0.12, 12, 24, d, 2.0);
  CfdDem straight(bed, gas, {});
  for (int k = 0; k < 30; ++k) straight.step();

  CfdDem first(bed, gas, {});
  for (int k = 0; k < 15; ++k) first.step();
  const std::string path = (std::filesystem::temp_directory_path() / ("spa_cfd_ckpt_" + std::to_string(::getpid()))).string();
  first.save_checkpoint(path);
  const std::unique_ptr<CfdDem> resumed = CfdDem::load_checkpoint(path, gas, {});
  std::filesystem::remove(path);
  for (int k = 0; k < 15; ++k) resumed->step();

  EXPECT_TRUE(same_state_bitwise(resumed->dem().particles(), straight.dem().particles()));
  EXPECT_EQ(resumed->gas().p(), straight.gas().p());
  EXPECT_EQ(resumed->gas().v(), straight.gas().v());
  EXPECT_EQ(resumed->pressure_history().size(), straight.pressure_history().size());
  EXPECT_EQ(resumed->time(), straight.time());
}

}  // namespace
}  // namespace spa::test
