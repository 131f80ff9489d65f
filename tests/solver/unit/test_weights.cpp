// Area weights: a particle's footprint is shared between at most two control volumes per
// axis, the shares sum to one, move continuously as the particle crosses an edge, and the
// end volumes of a face grid are half volumes. Spreading particles onto a grid by rows.

#include <gtest/gtest.h>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "solver/coupling/weights.hpp"

namespace spa {
namespace {

double total(const AxisWeights& w) { return w.weight[0] + w.weight[1]; }

TEST(AreaWeights, FootprintInsideOneCellGoesToThatCell) {
  const Axis cells{0.0, 1.0, 10, 10.0};
  const AxisWeights w = axis_weights(cells, 3.5, 0.2);
  ASSERT_EQ(w.count, 1);
  EXPECT_EQ(w.index[0], 3);
  EXPECT_DOUBLE_EQ(w.weight[0], 1.0);
}

TEST(AreaWeights, StraddlingFootprintSplitsByOverlap) {
  const Axis cells{0.0, 1.0, 10, 10.0};
  const AxisWeights w = axis_weights(cells, 4.1, 0.2);  // [3.9, 4.3]: 0.1 in cell 3, 0.3 in cell 4
  ASSERT_EQ(w.count, 2);
  EXPECT_EQ(w.index[0], 3);
  EXPECT_NEAR(w.weight[0], 0.25, 1e-12);
  EXPECT_EQ(w.index[1], 4);
  EXPECT_NEAR(w.weight[1], 0.75, 1e-12);
}

TEST(AreaWeights, SharesSumToOneAndMoveContinuously) {
  const Axis faces{-0.5, 1.0, 11, 10.0};  // half volumes at both ends
  double last_share_of_5 = -1.0;
  for (double x = 4.3; x <= 5.7; x += 1e-3) {
    const AxisWeights w = axis_weights(faces, x, 0.3);
    EXPECT_NEAR(total(w), 1.0, 1e-12);
    double share = 0.0;
    for (int k = 0; k < w.count; ++k)
      if (w.index[static_cast<std::size_t>(k)] == 5) share = w.weight[static_cast<std::size_t>(k)];
    if (last_share_of_5 >= 0.0) {
      EXPECT_LT(std::abs(share - last_share_of_5), 0.01) << "x = " << x;
    }
    last_share_of_5 = share;
  }
}

TEST(AreaWeights, FootprintAtTheWallIsClippedToTheBox) {
  const Axis faces{-0.5, 1.0, 11, 10.0};
  const AxisWeights w = axis_weights(faces, 0.25, 0.3);  // [-0.05, 0.55] → [0, 0.55]
  EXPECT_NEAR(total(w), 1.0, 1e-12);
  EXPECT_EQ(w.index[0], 0);
  EXPECT_NEAR(w.weight[0], 0.5 / 0.55, 1e-12);
}

TEST(AreaWeights, FootprintHasTheDiscsArea) {
  const double d = 2e-3, s = footprint_side(d);
  EXPECT_NEAR(s * s, std::numbers::pi / 4.0 * d * d, 1e-18);
}

}  // namespace
}  // namespace spa

namespace spa::test {
namespace {

// RowSpread's promise: rows whose reach (first .. first + 2) overlaps are never visited at
// the same time, and every control volume sees its particles in one order, whatever the
// threads. Each visit holds its three rows for a moment; a second visitor of a held row
// counts as a clash.
std::vector<std::vector<std::size_t>> visit_order(int threads, std::int64_t& clashes) {
  const int rows = 40;
  std::vector<int> first(600);
  for (std::size_t i = 0; i < first.size(); ++i) first[i] = static_cast<int>((i * 7919) % (rows - 2));
  const RowSpread spread(first, rows);
  std::vector<std::atomic<int>> busy(rows);
  std::vector<std::vector<std::size_t>> order(rows);
  std::atomic<std::int64_t> clash{0};
  omp_set_num_threads(threads);
  spread.for_each([&](std::size_t i) {
    for (int r = first[i]; r < first[i] + 3; ++r)
      if (busy[static_cast<std::size_t>(r)].fetch_add(1) != 0) ++clash;
    for (int r = first[i]; r < first[i] + 3; ++r) order[static_cast<std::size_t>(r)].push_back(i);
    std::this_thread::sleep_for(std::chrono::microseconds(20));
    for (int r = first[i]; r < first[i] + 3; ++r) busy[static_cast<std::size_t>(r)].fetch_sub(1);
  });
  omp_set_num_threads(1);
  clashes = clash;
  return order;
}

TEST(RowSpread, RowsThatShareAControlVolumeAreNeverSpreadAtOnceAndTheOrderIsFixed) {
  std::int64_t clashes_1 = 0, clashes_2 = 0;
  const auto one = visit_order(1, clashes_1), two = visit_order(2, clashes_2);
  EXPECT_EQ(clashes_2, 0);
  EXPECT_EQ(one, two);
  std::size_t visits = 0;
  for (const auto& row : one) visits += row.size();
  EXPECT_EQ(visits, 3u * 600u);
}

}  // namespace
}  // namespace spa::test
