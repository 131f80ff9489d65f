// Area weights: a particle's footprint is shared between at most two control volumes per
// axis, the shares sum to one, move continuously as the particle crosses an edge, and the
// end volumes of a face grid are half volumes.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
