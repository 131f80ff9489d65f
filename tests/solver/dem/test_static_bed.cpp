// A poured and settled bed is static: its weight rests on the walls, and its packing is a
// dense random 2D disc packing (between random close packing ≈ 0.82 and hexagonal 0.907).

#include <gtest/gtest.h>

#include "fixtures.hpp"

namespace spa::test {
namespace {

BedStats settled_bed(std::uint64_t seed) {
  // Wide and shallow (W ≈ 20 H): friction on the side walls carries a random share of
  // the weight, up or down, that shrinks as 1/W — up to 0.6% at W = 0.4 m, within 0.3% in
  // six seeds at W = 0.8 m — so the bottom wall carries the rest. In a square bed the
  // side walls take several percent (the demo prints the share).
  DemConfig cfg;
  cfg.width = 0.8;
  cfg.height = 0.1;
  const double d = 2e-3;
  cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * sphere_mass(2650.0, d));
  const DemSystem s = pour_bed(cfg, {.n = 8000, .d = d, .rho_p = 2650.0, .seed = seed});
  return measure_bed(s);
}

class StaticBed : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(StaticBed, WallsCarryTheWeightAndPackingIsDense) {
  const BedStats st = settled_bed(GetParam());
  EXPECT_NEAR(st.bottom_force, st.weight, 0.005 * st.weight);
  // All walls together, friction included: static equilibrium, far tighter.
  EXPECT_NEAR(st.wall_vertical, st.weight, 0.001 * st.weight);
  EXPECT_GE(st.packing_fraction, 0.80);
  EXPECT_LE(st.packing_fraction, 0.91);
  EXPECT_GT(st.coordination, 3.0) << "a static frictional disc packing needs about 3 or more contacts per disc";
}

INSTANTIATE_TEST_SUITE_P(Seeds, StaticBed, ::testing::Values(1u, 2u));

TEST(StaticBed, HalfSetsSplitTheBedAtItsMedianHeight) {
  DemConfig cfg;
  cfg.width = 0.06;
  cfg.height = 0.1;
  cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * kMass());
  DemSystem s = pour_bed(cfg, {.n = 301, .d = kD, .rho_p = kRho});
  tag_half_sets(s);
  const Particles& p = s.particles();
  double top_of_lower = 0.0, bottom_of_upper = 1.0;
  int lower = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.tag[i] == static_cast<std::int32_t>(HalfSet::lower)) {
      ++lower;
      top_of_lower = std::max(top_of_lower, p.y[i]);
    } else {
      bottom_of_upper = std::min(bottom_of_upper, p.y[i]);
    }
  EXPECT_EQ(lower, 150);
  EXPECT_LE(top_of_lower, bottom_of_upper);
  s.run(200);  // tags travel with their particles through re-sorting
  int still_lower = 0;
  for (std::int32_t t : s.particles().tag) still_lower += t == static_cast<std::int32_t>(HalfSet::lower);
  EXPECT_EQ(still_lower, 150);
}

// A stop request is asked before every DEM step of the pour (so a 270,000 bed stops within
// one step, not at the next t_g of settling), and asking changes nothing in the bed.
TEST(StaticBed, APourStopsBeforeItsNextStepAndAskingChangesNothing) {
  DemConfig cfg;
  cfg.width = 0.06;
  cfg.height = 0.1;
  cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * kMass());
  const BedSpec bed{.n = 301, .d = kD, .rho_p = kRho};
  const auto steps_per_progress = static_cast<long>(std::sqrt(kD / kGravity) / cfg.dt);  // every t_g
  long asked = 0, asked_at_first_progress = -1;
  const DemSystem a = pour_bed(
      cfg, bed, [&](double, double) { if (asked_at_first_progress < 0) asked_at_first_progress = asked; },
      [&] { return ++asked < 0; });
  EXPECT_EQ(asked_at_first_progress, steps_per_progress) << "asked once per step";
  EXPECT_EQ(asked, a.steps());
  const DemSystem b = pour_bed(cfg, bed);
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_EQ(a.particles().x[i], b.particles().x[i]) << i;
    EXPECT_EQ(a.particles().vy[i], b.particles().vy[i]) << i;
  }
  // Stop on the 7th question: no progress report comes, the pour ends there.
  long calls = 0, progress_calls = 0;
  EXPECT_THROW(pour_bed(cfg, bed, [&](double, double) { ++progress_calls; }, [&] { return ++calls == 7; }), PourStopped);
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(progress_calls, 0);
}

// Feeding the falling lattice row by row changes nothing but the cost. In a one-disc-wide
// column (every centre at x = d/2, so every contact is head-on and nothing turns) the fed
// pour must follow the pour of the whole lattice: the same largest speed at each report
// through the first landings, rest at the same step, the same stack. A row that joined
// late, early, with the wrong velocity or force would not. Even this column amplifies
// round-off: the two part at 1e-10 of the speed at the first landing and at 1e-3 later,
// the ringing below the rest threshold differs by a few 1e-6 d, and from about 20 discs
// on, the rest step differs too.
TEST(StaticBed, TheFedPourIsThePourOfTheWholeLattice) {
  DemConfig cfg;
  cfg.width = kD;
  cfg.height = 0.3;
  cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * kMass());
  constexpr std::size_t n = 10;
  BedSpec bed{.n = n, .d = kD, .rho_p = kRho};
  std::vector<double> v_fed, v_whole;
  const DemSystem fed = pour_bed(cfg, bed, [&](double, double v) { v_fed.push_back(v); });
  bed.feed_lattice = false;
  const DemSystem whole = pour_bed(cfg, bed, [&](double, double v) { v_whole.push_back(v); });
  ASSERT_EQ(fed.particles().size(), n);
  ASSERT_GE(v_fed.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(v_fed[k], v_whole[k], 1e-8 * v_whole[k]) << "report " << k;
  EXPECT_EQ(fed.steps(), whole.steps());
  std::vector<double> y_fed(n), y_whole(n);
  for (std::size_t i = 0; i < n; ++i) {
    y_fed[static_cast<std::size_t>(fed.particles().id[i])] = fed.particles().y[i];
    y_whole[static_cast<std::size_t>(whole.particles().id[i])] = whole.particles().y[i];
  }
  for (std::size_t k = 0; k < n; ++k) EXPECT_NEAR(y_fed[k], y_whole[k], 1e-4 * kD) << "id " << k;
}

// The pour adds no length or time of its own (solver/bed.hpp), so a bed m times larger in
// every length, with springs m² stiffer (the same overlap relative to d under its weight)
// and a step sqrt(m) longer, is the same pour in units of d and t_g. With m = 4 every
// operation of the two pours differs by an exact power of two, so they agree to the bit:
// any absolute time (a drag of fixed τ, a progress cadence in seconds) breaks this.
TEST(StaticBed, ThePourHasNoScaleOfItsOwn) {
  constexpr double m = 4.0;
  auto pour = [&](double scale) {
    DemConfig cfg;
    cfg.width = 0.05 * scale;
    cfg.height = 0.1 * scale;
    cfg.material.k_n *= scale * scale;
    cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * sphere_mass(kRho, scale * kD));
    return pour_bed(cfg, {.n = 120, .d = scale * kD, .rho_p = kRho, .seed = 3});
  };
  const DemSystem a = pour(1.0), b = pour(m);
  ASSERT_EQ(a.steps(), b.steps());
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_EQ(m * a.particles().x[i], b.particles().x[i]) << i;
    EXPECT_EQ(m * a.particles().y[i], b.particles().y[i]) << i;
  }
  EXPECT_EQ(measure_bed(a).packing_fraction, measure_bed(b).packing_fraction);
}

TEST(StaticBed, TooManyParticlesForTheBoxIsAnError) {
  DemConfig cfg;
  cfg.width = 0.02;
  cfg.height = 0.02;
  cfg.dt = 1e-5;
  try {
    pour_bed(cfg, {.n = 5000, .d = 2e-3, .rho_p = 2650.0});
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spa::test

namespace spa::test {
namespace {

// A 400-particle bed of the 3 mm test particles, poured at rest (BedSpec::rest_ke).
DemSystem small_poured_bed() {
  DemConfig cfg;
  cfg.width = 0.06;
  cfg.height = 0.1;
  cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * kMass());
  return pour_bed(cfg, {.n = 400, .d = kD, .rho_p = kRho});
}

double max_speed_over(DemSystem s, double seconds) {
  double v = 0.0;
  while (s.time() < seconds) {
    s.step();
    v = std::max(v, s.max_speed());
  }
  return v;
}

TEST(StaticBed, ThePourEndsAtRestByItsKineticEnergy) {
  const DemSystem s = small_poured_bed();
  const BedSpec spec{};
  EXPECT_LT(kinetic_over_weight(s, kD), spec.rest_ke);
  EXPECT_GT(s.time(), 0.0) << "the pour's length is the system's time";
}

// Continued, the poured bed keeps its velocities and tangential springs and stays at rest;
// rebuilt from its positions alone (springs dropped), the same bed slips as its friction
// takes up the load again.
TEST(StaticBed, AContinuedBedStaysAtRestWhereARebuiltOneSlips) {
  const DemSystem poured = small_poured_bed();
  DemConfig run = poured.config();
  run.dt *= 0.5;  // another step, as the runs use
  const double t_g = std::sqrt(kD / 9.81), v_scale = std::sqrt(9.81 * kD);
  const double continued = max_speed_over(poured.continued_with(run), 2.0 * t_g);
  DemSystem rebuilt(run);
  const Particles& p = poured.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    rebuilt.add_particle({.x = p.x[i], .y = p.y[i], .d = 2.0 * p.radius[i], .mass = p.mass[i], .tag = p.tag[i]});
  const double from_positions = max_speed_over(std::move(rebuilt), 2.0 * t_g);
  EXPECT_LT(continued, 2e-3 * v_scale) << "rebuilt: " << from_positions / v_scale << " sqrt(g d)";
  EXPECT_GT(from_positions, 5.0 * continued) << "continued: " << continued / v_scale << " sqrt(g d)";
}

}  // namespace
}  // namespace spa::test

namespace spa::test {
namespace {

// A square lattice of touching discs of diameter d, `cols` x `rows`, from the floor up, and
// one disc splashed far above it.
struct LatticeBed {
  std::vector<double> x, y, r;
};
LatticeBed lattice_with_splash(double d, int cols, int rows, double splash_y) {
  LatticeBed b;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      b.x.push_back((i + 0.5) * d);
      b.y.push_back((j + 0.5) * d);
      b.r.push_back(0.5 * d);
    }
  b.x.push_back(0.5 * cols * d);
  b.y.push_back(splash_y);
  b.r.push_back(0.5 * d);
  return b;
}

// The surface comes from the area-fraction profile: the splashed disc 40 mm above a 60 mm
// bed moves it by nothing (the mean of column tops rose by 4 mm); and the window is in
// metres, 3 d_w from walls, floor and surface, whatever the discs' own size.
TEST(BedShape, TheSurfaceIsTheProfilesAndTheWindowIsInMetres) {
  const double d_w = 0.006;
  for (double d : {0.001, 0.002}) {
    const LatticeBed b = lattice_with_splash(d, static_cast<int>(0.06 / d), static_cast<int>(0.060 / d), 0.1);
    const BedShape s = measure_bed_shape(b.x, b.y, b.r, 0.06, d_w);
    EXPECT_NEAR(s.height, 0.060, 1e-7) << "d = " << d;  // the passes' residue
    EXPECT_DOUBLE_EQ(s.x_lo, 0.018);
    EXPECT_DOUBLE_EQ(s.x_hi, 0.042);
    EXPECT_DOUBLE_EQ(s.y_lo, 0.018);
    EXPECT_NEAR(s.y_hi, 0.042, 1e-7);
    EXPECT_NEAR(s.packing_fraction, std::numbers::pi / 4.0, 1e-6) << "whole lattice cells in the window, d = " << d;
  }
}

}  // namespace
}  // namespace spa::test
