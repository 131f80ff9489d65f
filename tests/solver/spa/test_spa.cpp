// The SPA layer (spa/scaling.hpp), proved on the probes of the original system: a
// representative particle at m = 3 or 6 must move like the original one (eq 14).

#include <gtest/gtest.h>

#include <cmath>

#include "../dem/fixtures.hpp"
#include "solver/coupling/cfd_dem.hpp"
#include "solver/drag/drag_model.hpp"
#include "solver/params.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::test {
namespace {

constexpr double kMuF = 1.75e-5, kRhoF = 1.15;

TEST(SpaLayer, SpaModeUsesOriginalPropertiesTimesMCubed) {
  const SpaScaling s{.m = 3};
  EXPECT_DOUBLE_EQ(s.law_diameter(3e-3), 1e-3);
  EXPECT_DOUBLE_EQ(s.force_factor(), 27.0);
  EXPECT_DOUBLE_EQ(s.rotation_ratio(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.contact(ContactMaterial{.k_n = 800.0}).k_n, 27.0 * 800.0);
  const ParticleSpec p = s.particle(0.1, 0.2, 1e-3, 2650.0);
  EXPECT_DOUBLE_EQ(p.d, 3e-3);
  EXPECT_NEAR(p.mass, 27.0 * sphere_mass(2650.0, 1e-3), 1e-18);
  EXPECT_DOUBLE_EQ(p.lever, 0.5e-3) << "rotation from the original radius";
}

TEST(SpaLayer, NaiveModeIsTheBigParticleWithItsOwnPhysics) {
  const SpaScaling s{.m = 6, .mode = SpaMode::naive};
  EXPECT_DOUBLE_EQ(s.law_diameter(6e-3), 6e-3);
  EXPECT_DOUBLE_EQ(s.force_factor(), 1.0);
  EXPECT_DOUBLE_EQ(s.rotation_ratio(), 1.0);
  EXPECT_DOUBLE_EQ(s.contact(ContactMaterial{.k_n = 800.0}).k_n, 800.0);
}

TEST(SpaLayer, MagnificationBelowOneIsRefused) {
  try {
    SpaScaling{.m = 0}.validate();
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("m (SPA magnification)"), std::string::npos) << e.what();
  }
}

// Every registered drag law, evaluated through the layer for a representative particle
// d' = m d, gives m³ times the original particle's drag coefficient at the same ε and slip.
TEST(SpaLayer, EveryDragLawSeesTheOriginalDiameterAndMCubed) {
  const double d = 1e-3;
  for (const drag::DragModel& law : drag::drag_models())
    for (int m : {3, 6})
      for (double eps : {0.45, 0.9})
        for (double slip : {0.0, 0.5, 3.0}) {
          const double original = particle_drag_coefficient(law, SpaScaling{.m = 1}, eps, d, kMuF, kRhoF, slip);
          const double represented = particle_drag_coefficient(law, SpaScaling{.m = m}, eps, m * d, kMuF, kRhoF, slip);
          EXPECT_NEAR(represented, m * m * m * original, 1e-12 * m * m * m * original)
              << law.name << " m = " << m << " eps = " << eps << " slip = " << slip;
        }
}

TEST(SpaCollision, RestitutionAndContactTimeEqualTheOriginalPairs) {
  const ContactMaterial original{.k_n = 800.0, .e = 0.9, .mu = 0.3};
  const double d = 1e-3, rho = 2650.0, v0 = 0.5;
  auto collide = [&](int m) {
    const SpaScaling s{.m = m};
    DemConfig cfg;
    cfg.width = cfg.height = 0.1;
    cfg.material = s.contact(original);
    const ParticleSpec p = s.particle(0.0, 0.0, d, rho);
    cfg.dt = 0.02 * HookeContact(cfg.material).contact_time(0.5 * p.mass);
    return head_on(cfg, p, v0);
  };
  const CollisionResult base = collide(1);
  for (int m : {3, 6}) {
    const CollisionResult r = collide(m);
    EXPECT_NEAR(r.restitution, base.restitution, 0.01 * base.restitution) << "m = " << m;
    EXPECT_NEAR(r.duration, base.duration, 0.01 * base.duration) << "m = " << m;
  }
}

// Sliding on the floor, friction μ M' g acts at the lever arm l: angular acceleration
// α = μ M' g l / (2/5 M' l²) = 5 μ g / (2 l). Rotation from d (l = r'/m) spins up m times
// faster than from d' (l = r'), and the final rolling speed is 5/7 v0 either way.
TEST(SpaRolling, RotationFromTheOriginalDiameterSpinsUpMTimesFaster) {
  const int m = 3;
  const double d = 1e-3, rho = 2650.0, mu = 0.3, g = 9.81, v0 = 0.3;
  auto slide = [&](RotationFrom rotation, double time) {
    const SpaScaling s{.m = m, .rotation = rotation};
    DemConfig cfg;
    cfg.width = 1.0;
    cfg.height = 0.1;
    cfg.material = s.contact(ContactMaterial{.k_n = 800.0, .e = 0.9, .mu = mu});
    ParticleSpec p = s.particle(0.05, 0.0, d, rho);
    p.y = 0.5 * p.d - p.mass * g / cfg.material.k_n;  // resting overlap
    p.vx = v0;
    cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * p.mass);
    DemSystem sys(cfg);
    sys.add_particle(p);
    while (sys.time() < time) sys.step();
    return std::make_pair(sys.particles().omega[0], sys.particles().vx[0]);
  };
  const double t_slide = 2.0 * v0 / (7.0 * mu * g);  // sliding ends here
  const auto [w_orig, v_orig] = slide(RotationFrom::original, 0.5 * t_slide);
  const auto [w_rep, v_rep] = slide(RotationFrom::representative, 0.5 * t_slide);
  EXPECT_NEAR(w_orig / w_rep, m, 0.01 * m) << "ω after the same sliding time";
  EXPECT_NEAR(v_orig, v_rep, 1e-3 * v0) << "the translation does not depend on the lever";
  EXPECT_NEAR(std::abs(w_orig), 5.0 * mu * g / (2.0 * 0.5 * d) * 0.5 * t_slide, 0.02 * std::abs(w_orig));
  EXPECT_NEAR(slide(RotationFrom::original, 4.0 * t_slide).second, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(slide(RotationFrom::representative, 4.0 * t_slide).second, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
}

// Eq 14: a representative particle settling in still gas (one-way) reaches the original's
// terminal velocity; the naive big particle reaches its own, much larger one.
double terminal_velocity(const SpaScaling& s, double d, double rho_p) {
  const ParticleSpec p = s.particle(0.0, 0.0, d, rho_p);
  const double cell = 8.0 * p.d, width = 8 * cell, height = 40 * cell;
  DemConfig cfg;
  cfg.width = width;
  cfg.height = height;
  cfg.material.k_n = 1e-3;  // never touches anything: a soft spring allows a long step
  cfg.dt = 0.02 * HookeContact(cfg.material).contact_time(0.5 * p.mass);
  DemSystem dem(cfg);
  ParticleSpec placed = p;
  placed.x = 0.5 * width;
  placed.y = 0.75 * height;
  dem.add_particle(placed);
  GasConfig g;
  g.width = width;
  g.height = height;
  g.nx = 8;
  g.ny = 40;
  g.depth = p.d;
  CfdDem sim(std::move(dem), g, {.dem_substeps = 1, .two_way = false, .spa = s});
  while (sim.time() < 0.05) sim.step();  // 8 relaxation times of the 50 µm original
  return -sim.dem().particles().vy[0];
}

TEST(SpaSettling, VelocityCongruityAtMagnificationsThreeAndSix) {
  const double d = 50e-6, rho = 800.0;
  const double w1 = terminal_velocity(SpaScaling{.m = 1}, d, rho);
  for (int m : {3, 6}) EXPECT_NEAR(terminal_velocity(SpaScaling{.m = m}, d, rho), w1, 0.01 * w1) << "m = " << m;
  const double naive = terminal_velocity(SpaScaling{.m = 3, .mode = SpaMode::naive}, d, rho);
  EXPECT_GT(naive, 1.2 * w1) << "the naive big particle settles at its own, faster, terminal velocity";
}

// A frozen hexagonal packing of representative particles (touching, rows d'·√3/2 apart),
// box, bed and gas cells (4 d') all in units of d': the same geometry at every m, so any
// difference in ΔP per height comes from the force scaling, not from the packing. (In one
// box of fixed size the m = 3 bed's wall gaps would raise its voidage by ~0.01 and lower
// ΔP/L by ~11% — a real limit of coarse graining near walls, but not this test's subject.)
// Returns the pressure gradient in the middle of the bed (Pa/m) and the voidage there.
std::pair<double, double> packed_bed_gradient(const SpaScaling& s, double d, double u0) {
  const double d_rep = s.m * d, width = 36 * d_rep, bed_height = 40 * d_rep, height = 60 * d_rep;
  DemConfig cfg;
  cfg.width = width;
  cfg.height = height;
  cfg.dt = 0.05 * HookeContact(s.contact(cfg.material)).contact_time(0.5 * sphere_mass(2650.0, d_rep));
  DemSystem dem(cfg);
  const int cols = static_cast<int>(width / d_rep) - 1;
  const double row_step = d_rep * std::sqrt(3.0) / 2.0;
  for (int row = 0; 0.5 * d_rep + row * row_step + 0.5 * d_rep <= bed_height; ++row)
    for (int c = 0; c < cols; ++c) {
      ParticleSpec p = s.particle(0.5 * d_rep + (c + 0.5 * (row % 2)) * d_rep, 0.5 * d_rep + row * row_step, d, 2650.0);
      dem.add_particle(p);
    }
  GasConfig g;
  g.width = width;
  g.height = height;
  g.nx = static_cast<int>(width / (4.0 * d_rep));
  g.ny = static_cast<int>(height / (4.0 * d_rep));
  g.depth = d_rep;
  g.inlet = {{{0.0, u0}}};
  CfdDem sim(std::move(dem), g, {.dem_substeps = static_cast<int>(std::ceil(2e-4 / cfg.dt)), .spa = s});
  while (sim.time() < 0.1 * s.m) sim.step_gas();  // several flushes of the box
  const double y1 = 0.25 * bed_height, y2 = 0.75 * bed_height;
  double eps = 0.0;
  int n = 0;
  for (int j = 0; j < g.ny; ++j) {
    const double y = (j + 0.5) * g.dy();
    if (y < y1 || y > y2) continue;
    for (int i = 0; i < g.nx; ++i, ++n) eps += sim.gas().voidage()[sim.gas().cell(i, j)];
  }
  return {(sim.gas().pressure_drop(y2) - sim.gas().pressure_drop(y1)) / (y2 - y1), eps / n};
}

double ergun(double U, double eps, double d) {
  const double s = 1.0 - eps;
  return 150.0 * s * s * kMuF * U / (eps * eps * eps * d * d) + 1.75 * s * kRhoF * U * U / (eps * eps * eps * d);
}

TEST(SpaPackedBed, PressureGradientAtMThreeEqualsTheOriginalBeds) {
  const double d = 1e-3, u0 = 0.2;
  const auto [original, eps1] = packed_bed_gradient(SpaScaling{.m = 1}, d, u0);
  const auto [represented, eps3] = packed_bed_gradient(SpaScaling{.m = 3}, d, u0);
  EXPECT_NEAR(represented, original, 0.03 * original) << "voidage " << eps1 << " vs " << eps3;
  EXPECT_NEAR(original, ergun(u0, eps1, d), 0.03 * original) << "and both follow Ergun for d";

  const auto [naive, eps_naive] = packed_bed_gradient(SpaScaling{.m = 3, .mode = SpaMode::naive}, d, u0);
  EXPECT_NEAR(naive, ergun(u0, eps_naive, 3.0 * d), 0.03 * naive) << "naive follows Ergun for d'";
  EXPECT_LT(naive, 0.5 * original);
}

}  // namespace
}  // namespace spa::test
