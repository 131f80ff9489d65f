// The force pass on a bed of several blocks (neighbor_list.hpp's kBlock): every particle
// feels the sum of its contacts, whichever block each partner lies in, as an O(N²) sum
// over all pairs with the contact law itself finds it (and the pull of the pairs within a
// cohesion law's reach, as the law finds it); and the bits do not depend on the
// number of threads, dry or wet, through list rebuilds and re-sorting.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "fixtures.hpp"

namespace spa::test {
namespace {

// 2,400 particles (over two blocks) on a lattice of pitch_over_d diameters, jittered by
// ±1% of d, moving and spinning at random, clear of the walls and without gravity: at the
// default 2% tighter than their diameter, most neighbours touch, in every direction.
DemSystem jostled_bed(std::uint64_t seed, const CohesionConfig& cohesion = {}, double pitch_over_d = 0.98) {
  DemConfig c = config_for(0.9, 0.3, 0.05, 0.2, 0.15, 0.0);
  c.cohesion = cohesion;
  DemSystem s(c);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.01 * kD, 0.01 * kD), v(-0.5, 0.5), w(-100.0, 100.0);
  const double pitch = pitch_over_d * kD;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 40; ++j)
      s.add_particle({.x = 0.01 + i * pitch + jitter(rng), .y = 0.01 + j * pitch + jitter(rng), .d = kD, .mass = kMass(),
                      .vx = v(rng), .vy = v(rng), .omega = w(rng)});
  return s;
}

TEST(ForcePass, EveryParticleFeelsTheSumOfItsContactsAcrossBlocks) {
  DemSystem s = jostled_bed(5);
  s.prepare();  // forces at t = 0: the springs start unstretched, the velocities are the prediction
  const Particles& p = s.particles();
  ASSERT_GT(p.size(), 2 * kBlock);
  const HookeContact& law = s.contact_law();
  const std::size_t n = p.size();
  std::vector<double> fx(n, 0.0), fy(n, 0.0), torque(n, 0.0);
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dist = std::hypot(dx, dy);
      const double r_sum = p.radius[i] + p.radius[j];
      if (dist >= r_sum) continue;
      ++contacts;
      const double nx = dx / dist, ny = dy / dist, dvx = p.vx[i] - p.vx[j], dvy = p.vy[i] - p.vy[j];
      const ContactKinematics c{r_sum - dist, dvx * nx + dvy * ny,
                                -dvx * ny + dvy * nx + p.omega[i] * p.lever[i] + p.omega[j] * p.lever[j]};
      const ContactForce f = law.force(c, law.eta(p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])), 0.0, 0.0);
      const double gx = -f.normal * nx - f.tangential * ny, gy = -f.normal * ny + f.tangential * nx;
      fx[i] += gx, fy[i] += gy, torque[i] += p.lever[i] * f.tangential;
      fx[j] -= gx, fy[j] -= gy, torque[j] += p.lever[j] * f.tangential;
    }
  ASSERT_GT(contacts, 3 * n / 2) << "most lattice neighbours must touch";
  double f_max = 0.0, t_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) f_max = std::max({f_max, std::abs(fx[i]), std::abs(fy[i])});
  for (std::size_t i = 0; i < n; ++i) t_max = std::max(t_max, std::abs(torque[i]));
  // The pass sums the same terms in another order: round-off of the largest force.
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(s.forces().fx[i], fx[i], 1e-12 * f_max) << "particle " << i << " (block " << i / kBlock << ")";
    EXPECT_NEAR(s.forces().fy[i], fy[i], 1e-12 * f_max) << "particle " << i << " (block " << i / kBlock << ")";
    EXPECT_NEAR(s.forces().torque[i], torque[i], 1e-12 * t_max) << "particle " << i << " (block " << i / kBlock << ")";
  }
}

// The pull of pairs apart but within the cohesion law's reach: on a lattice 3% wider than
// the diameter no pair touches, and every lattice neighbour is pulled (van der Waals acts
// without a contact), hundreds of pairs to a block, through the law's radius, gap and force
// factors.
TEST(ForcePass, EveryParticleFeelsThePullOfItsNeighboursInReachAcrossBlocks) {
  const CohesionConfig coh{.model = "van_der_waals", .radius_ratio = 0.5, .force_factor = 3.0, .gap_ratio = 0.5};
  DemSystem s = jostled_bed(5, coh, 1.03);
  s.prepare();
  const Particles& p = s.particles();
  ASSERT_GT(p.size(), 2 * kBlock);
  const auto law = cohesion::find_cohesion_model(coh.model).make(coh.params);
  const std::size_t n = p.size();
  std::vector<double> fx(n, 0.0), fy(n, 0.0);
  std::size_t pulled = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dist = std::hypot(dx, dy);
      const double gap = dist - p.radius[i] - p.radius[j];
      ASSERT_GT(gap, 0.0) << "no pair may touch";
      const double f = coh.force_factor * law->force(coh.radius_ratio * std::sqrt(p.radius[i] * p.radius[j]), coh.gap_ratio * gap);
      pulled += f > 0.0;
      fx[i] += f * dx / dist, fy[i] += f * dy / dist;
      fx[j] -= f * dx / dist, fy[j] -= f * dy / dist;
    }
  ASSERT_GT(pulled, 3 * n / 2) << "most lattice neighbours must be within reach";
  double f_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) f_max = std::max({f_max, std::abs(fx[i]), std::abs(fy[i])});
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(s.forces().fx[i], fx[i], 1e-12 * f_max) << "particle " << i << " (block " << i / kBlock << ")";
    EXPECT_NEAR(s.forces().fy[i], fy[i], 1e-12 * f_max) << "particle " << i << " (block " << i / kBlock << ")";
  }
}

class ThreadCounts : public ::testing::TestWithParam<bool> {};

TEST_P(ThreadCounts, OneTwoAndThreeThreadsGiveTheSameBitsOverSeveralBlocks) {
  const bool wet = GetParam();
  auto run_with = [wet](int threads) {
    return with_threads(threads, [wet] {
      DemSystem s = jostled_bed(7, wet ? CohesionConfig{.model = "liquid_bridge_mikami", .gap_ratio = 0.5} : CohesionConfig{});
      s.run(400);
      return s;
    });
  };
  const DemSystem one = run_with(1);
  ASSERT_GT(one.particles().size(), 2 * kBlock);
  ASSERT_GT(one.neighbor_list().builds(), 2) << "the run must rebuild and re-sort the list";
  EXPECT_TRUE(same_state_bitwise(one.particles(), run_with(2).particles()));
  EXPECT_TRUE(same_state_bitwise(one.particles(), run_with(3).particles()));
}

INSTANTIATE_TEST_SUITE_P(DryAndWet, ThreadCounts, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Wet" : "Dry"; });

}  // namespace
}  // namespace spa::test
