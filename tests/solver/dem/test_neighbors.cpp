// The Verlet list against an O(N²) brute force: on random polydisperse configurations
// filling a walled box (particles against walls and in corners), in any storage order,
// the list holds exactly the pairs within the cutoff, and after moves below skin/2 it
// still holds every touching pair; the force pass's reverse index holds the pairs across
// its blocks.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include "solver/neighbor_list.hpp"

namespace spa {
namespace {

using PairSet = std::set<std::pair<std::int32_t, std::int32_t>>;

Particles random_particles(std::uint64_t seed, int n, double w, double h) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> rad(0.5e-3, 1.5e-3);
  Particles p;
  for (int i = 0; i < n; ++i) {
    const double r = rad(rng);
    // A tenth of the particles sit against a wall or in a corner.
    std::uniform_real_distribution<double> ux(r, w - r), uy(r, h - r);
    double x = ux(rng), y = uy(rng);
    if (i % 10 == 0) x = (i % 20 == 0) ? r : w - r;
    if (i % 30 == 0) y = (i % 60 == 0) ? r : h - r;
    p.push_back({.x = x, .y = y, .d = 2 * r, .mass = 1e-6});
  }
  return p;
}

PairSet brute_force(const Particles& p, double extra) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + extra;
      if (std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) < cut)
        s.insert({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
    }
  return s;
}

PairSet listed(const NeighborList& l) {
  PairSet s;
  const auto& start = l.row_start();
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (auto k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = l.neighbors()[static_cast<std::size_t>(k)];
      EXPECT_GT(j, static_cast<std::int32_t>(i)) << "half list: j > i";
      s.insert({static_cast<std::int32_t>(i), j});
    }
  return s;
}

class AgainstBruteForce : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(AgainstBruteForce, ListEqualsAllPairsWithinCutoff) {
  const double w = 0.03, h = 0.02, skin = 0.4e-3, range = 0.2e-3;
  Particles p = random_particles(GetParam(), 400, w, h);
  NeighborList list(w, h);
  list.set_cutoff(skin, range);
  list.build(p);  // insertion order: not spatially sorted
  EXPECT_EQ(listed(list), brute_force(p, skin + range));

  p.permute(list.cell_order(p));
  list.build(p);
  EXPECT_EQ(listed(list), brute_force(p, skin + range));
  for (std::size_t i = 0; i + 1 < list.row_start().size(); ++i)
    EXPECT_TRUE(std::is_sorted(list.neighbors().begin() + list.row_start()[i], list.neighbors().begin() + list.row_start()[i + 1]))
        << "rows ascend in cell order";
}

// The force pass's indices on a bed of several blocks (kBlock particles each): first()
// names each pair's first partner, and the reverse index holds exactly the pairs whose
// partners lie in different blocks, each once, under its second partner.
TEST_P(AgainstBruteForce, TheReverseIndexHoldsThePairsAcrossBlocks) {
  const double w = 0.12, h = 0.08;
  Particles p = random_particles(GetParam(), 3 * static_cast<int>(kBlock) + 100, w, h);
  NeighborList list(w, h);
  list.set_cutoff(0.4e-3, 0.0);
  p.permute(list.cell_order(p));
  list.build(p);
  const auto& start = list.row_start();
  const auto& nbr = list.neighbors();
  std::set<std::int32_t> across;
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (auto k = start[i]; k < start[i + 1]; ++k) {
      EXPECT_EQ(list.first()[static_cast<std::size_t>(k)], static_cast<std::int32_t>(i));
      if (static_cast<std::size_t>(nbr[static_cast<std::size_t>(k)]) / kBlock != i / kBlock) across.insert(k);
    }
  ASSERT_GT(across.size(), 100u) << "the bed must have pairs across blocks to test them";
  std::multiset<std::int32_t> reversed;
  for (std::size_t j = 0; j + 1 < list.reverse_start().size(); ++j)
    for (auto k = list.reverse_start()[j]; k < list.reverse_start()[j + 1]; ++k) {
      const std::int32_t pair = list.reverse_pairs()[static_cast<std::size_t>(k)];
      EXPECT_EQ(nbr[static_cast<std::size_t>(pair)], static_cast<std::int32_t>(j)) << "filed under its second partner";
      reversed.insert(pair);
    }
  EXPECT_EQ(reversed, std::multiset<std::int32_t>(across.begin(), across.end()));
}

TEST_P(AgainstBruteForce, StaysCompleteForMovesBelowHalfTheSkin) {
  const double w = 0.03, h = 0.02, skin = 0.4e-3;
  Particles p = random_particles(GetParam() + 100, 400, w, h);
  NeighborList list(w, h);
  list.set_cutoff(skin, 0.0);
  list.build(p);
  std::mt19937_64 rng(GetParam());
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a = angle(rng), step = 0.499 * skin;
    p.x[i] += step * std::cos(a);
    p.y[i] += step * std::sin(a);
  }
  EXPECT_FALSE(list.needs_rebuild(p));
  const PairSet in_list = listed(list);
  for (const auto& pair : brute_force(p, 0.0)) EXPECT_TRUE(in_list.count(pair)) << pair.first << "-" << pair.second;

  p.x[0] = list.x_ref()[0] + 0.51 * skin;
  p.y[0] = list.y_ref()[0];
  EXPECT_TRUE(list.needs_rebuild(p));
}

INSTANTIATE_TEST_SUITE_P(Configurations, AgainstBruteForce, ::testing::Values(1u, 2u, 3u, 4u));

TEST(CellOrder, IsAPermutation) {
  const Particles p = random_particles(9, 300, 0.03, 0.02);
  NeighborList list(0.03, 0.02);
  list.set_cutoff(0.3e-3, 0.0);
  std::vector<std::int32_t> order = list.cell_order(p);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], static_cast<std::int32_t>(i));
}

}  // namespace
}  // namespace spa
