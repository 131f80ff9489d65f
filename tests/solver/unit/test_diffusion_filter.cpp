// The coupling's averaging kernel (solver/coupling/diffusion_filter.hpp) on its own: what it
// must keep (uniform fields, volume-weighted sums, the symmetry the momentum balance rests
// on), the width it gives (variance b²/2 per axis), and the bandwidth rule's numbers.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include "solver/coupling/diffusion_filter.hpp"
#include "solver/params.hpp"

namespace spa::test {
namespace {

// The gas phase's three staggered grids on a 0.14 m x 0.21 m box of 7 mm cells.
constexpr double kW = 0.14, kH = 0.21, kH_cell = 0.007;
const Axis kCellX{0.0, kH_cell, 20, kW}, kCellY{0.0, kH_cell, 30, kH};
const Axis kFaceX{-0.5 * kH_cell, kH_cell, 21, kW}, kFaceY{-0.5 * kH_cell, kH_cell, 31, kH};

// Control-volume width of volume k of an axis (the face grids' end volumes are halves).
double width_of(const Axis& a, int k) {
  return std::min(a.first_lo + (k + 1) * a.h, a.length) - std::max(a.first_lo + k * a.h, 0.0);
}

double weighted_sum(const Axis& x, const Axis& y, const std::vector<double>& f, const std::vector<double>& g) {
  double s = 0.0;
  for (int j = 0; j < y.n; ++j)
    for (int i = 0; i < x.n; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * x.n + i;
      s += width_of(x, i) * width_of(y, j) * f[k] * g[k];
    }
  return s;
}

std::vector<double> random_field(const Axis& x, const Axis& y, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> f(static_cast<std::size_t>(x.n) * y.n);
  for (double& v : f) v = u(rng);
  return f;
}

struct GridCase {
  const char* name;
  Axis x, y;
};
const GridCase kGrids[] = {{"cells", kCellX, kCellY}, {"x_faces", kFaceX, kCellY}, {"y_faces", kCellX, kFaceY}};

TEST(DiffusionFilter, AUniformFieldIsUnchangedWhateverTheWidth) {
  for (const GridCase& g : kGrids)
    for (double b : {0.003, 0.007, 0.014, 0.05}) {
      const DiffusionFilter filter(g.x, g.y, b);
      std::vector<double> f(static_cast<std::size_t>(g.x.n) * g.y.n, 0.4477);
      filter.apply(f);
      for (double v : f) ASSERT_NEAR(v, 0.4477, 1e-15) << g.name << " b = " << b;
    }
}

TEST(DiffusionFilter, KeepsTheVolumeWeightedSumToRoundOff) {
  const std::vector<double> ones(31 * 21, 1.0);
  for (const GridCase& g : kGrids) {
    std::vector<double> f = random_field(g.x, g.y, 7);
    const double before = weighted_sum(g.x, g.y, f, ones);
    DiffusionFilter(g.x, g.y, 0.02).apply(f);
    EXPECT_NEAR(weighted_sum(g.x, g.y, f, ones), before, 1e-14 * before) << g.name;
  }
}

// Σ V (G f) g = Σ V f (G g): spreading a drag with G and reading the gas velocity back
// through G are one transfer, which is why the coupling conserves momentum.
TEST(DiffusionFilter, IsSelfAdjointInTheVolumeWeightedProduct) {
  for (const GridCase& g : kGrids) {
    const DiffusionFilter filter(g.x, g.y, 0.02);
    const std::vector<double> f = random_field(g.x, g.y, 1), h = random_field(g.x, g.y, 2);
    std::vector<double> gf = f, gh = h;
    filter.apply(gf);
    filter.apply(gh);
    const double a = weighted_sum(g.x, g.y, gf, h), b = weighted_sum(g.x, g.y, f, gh);
    EXPECT_NEAR(a, b, 1e-14 * std::abs(a)) << g.name;
  }
}

// Sun & Xiao's bandwidth: the diffusion to τ = b²/4 is the Gaussian exp(−r²/b²), variance
// b²/2 per axis. A unit source in the middle of a large grid, far from the walls.
TEST(DiffusionFilter, ASourceSpreadsToVarianceHalfTheBandwidthSquaredPerAxis) {
  const double h = 0.001;
  const Axis x{0.0, h, 201, 201 * h}, y{0.0, h, 201, 201 * h};
  for (double b : {0.0025, 0.006, 0.011}) {
    std::vector<double> f(201 * 201, 0.0);
    f[100 * 201 + 100] = 1.0;
    DiffusionFilter(x, y, b).apply(f);
    double mass = 0.0, var_x = 0.0, var_y = 0.0;
    for (int j = 0; j < 201; ++j)
      for (int i = 0; i < 201; ++i) {
        const double w = f[static_cast<std::size_t>(j) * 201 + i];
        mass += w;
        var_x += w * std::pow((i - 100) * h, 2);
        var_y += w * std::pow((j - 100) * h, 2);
      }
    EXPECT_NEAR(mass, 1.0, 1e-13);
    EXPECT_NEAR(var_x, 0.5 * b * b, 1e-12 * b * b) << "b = " << b;
    EXPECT_NEAR(var_y, 0.5 * b * b, 1e-12 * b * b) << "b = " << b;
  }
}

TEST(DiffusionFilter, ZeroBandwidthLeavesTheFieldAsItIs) {
  std::vector<double> f = random_field(kCellX, kCellY, 3);
  const std::vector<double> before = f;
  DiffusionFilter(kCellX, kCellY, 0.0).apply(f);
  EXPECT_EQ(f, before);
  EXPECT_THROW(DiffusionFilter(kCellX, kCellY, -0.001), ParameterError);
}

// The numbers of the header: the m = 6 Group D representative (d' = 6 mm, one d' deep)
// fills 38% of a 7 mm cell; it needs b ≥ d'/√(6 · 0.034) = 13.3 mm.
TEST(BandwidthRule, TheHeadersNumbers) {
  const double d = 0.006;
  EXPECT_NEAR(self_solid_fraction(d, d, 0.007, 0.007, 0.0), std::numbers::pi * 36.0 / (6.0 * 49.0), 1e-12);
  EXPECT_NEAR(self_solid_fraction(d, d, 0.007, 0.007, 0.0), 0.385, 0.001);
  EXPECT_NEAR(min_bandwidth(d, d), 0.0133, 0.0001);
  EXPECT_NEAR(self_solid_fraction(d, d, 0.007, 0.007, min_bandwidth(d, d)), kMaxSelfSolid, 1e-12);
  // The default drag's Stokes-limit ε^−2.7 at 1 − kMaxSelfSolid: at most 10% above the
  // single particle.
  EXPECT_LE(std::pow(1.0 - kMaxSelfSolid, -2.7), 1.10);
  EXPECT_GT(std::pow(1.0 - kMaxSelfSolid, -2.7), 1.09);
}

}  // namespace
}  // namespace spa::test
