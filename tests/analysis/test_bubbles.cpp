// Bubble detection, the D_b histogram and tracking on synthetic voidage fields: a dense
// bed ε = 0.4 ± 0.02 (deterministic noise) under a flat surface with freeboard ε = 1
// above, discs of ε = 1 for bubbles. 100 x 300 cells of 1 mm, surface at 250 mm.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include "analysis/bubbles.hpp"
#include "solver/params.hpp"

namespace spa::analysis {
namespace {

constexpr int kNx = 100, kNy = 300, kSurface = 250;  // cells
constexpr double kDx = 0.001;                          // m
constexpr double kEpsBcl = 0.8;

// The bed on cells of dx (m): the same 0.1 m x 0.3 m.
ScalarField bed(double dx = kDx) {
  ScalarField f;
  f.nx = static_cast<int>(std::lround(kNx * kDx / dx));
  f.ny = static_cast<int>(std::lround(kNy * kDx / dx));
  f.dx = f.dy = dx;
  f.x0 = f.y0 = 0.5 * dx;  // cell centres
  f.name = "voidage";
  f.values.resize(static_cast<std::size_t>(f.nx) * f.ny);
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i)
      f.at(i, j) = (j + 0.5) * dx >= kSurface * kDx ? 1.0 : 0.4 + 0.02 * std::sin(12.9898 * i + 78.233 * j);
  return f;
}

bool in_disc(const ScalarField& f, int i, int j, double cx, double cy, double d) {
  const double x = f.x0 + i * f.dx, y = f.y0 + j * f.dy;
  return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= 0.25 * d * d;
}

// Sets ε in the disc of diameter d (m) centred at (cx, cy) (m); returns the cells set.
int disc(ScalarField& f, double cx, double cy, double d, double eps = 1.0) {
  int n = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i)
      if (in_disc(f, i, j, cx, cy, d)) {
        f.at(i, j) = eps;
        ++n;
      }
  return n;
}

TEST(FindBubbles, DiscsOfKnownDiameterAndNoFreeboard) {
  ScalarField f = bed();
  disc(f, 0.030, 0.080, 0.020);
  disc(f, 0.070, 0.180, 0.008);
  const auto bubbles = find_bubbles(f, kEpsBcl);
  ASSERT_EQ(bubbles.size(), 2u);  // the freeboard above 250 mm is not among them
  EXPECT_NEAR(bubbles[0].D_b, 0.020, kDx);
  EXPECT_NEAR(bubbles[0].x, 0.030, 0.5 * kDx);
  EXPECT_NEAR(bubbles[0].y, 0.080, 0.5 * kDx);
  EXPECT_NEAR(bubbles[1].D_b, 0.008, kDx);
  EXPECT_NEAR(bubbles[1].x, 0.070, 0.5 * kDx);
  EXPECT_NEAR(bubbles[1].y, 0.180, 0.5 * kDx);
  for (const Bubble& b : bubbles) {
    EXPECT_DOUBLE_EQ(b.area, b.cells * kDx * kDx);
    EXPECT_DOUBLE_EQ(b.D_b, std::sqrt(4.0 * b.area / std::numbers::pi));
  }
}

TEST(FindBubbles, EmptyBedHasNoBubbles) { EXPECT_TRUE(find_bubbles(bed(), kEpsBcl).empty()); }

TEST(FindBubbles, EruptingBubbleAndChannelToTopAreFreeboard) {
  ScalarField f = bed();
  disc(f, 0.030, 0.250, 0.020);  // breaking through the surface
  for (int j = 0; j < kNy; ++j)  // a gas channel 3 cells wide from 100 mm to the top
    for (int i = 80; i < 83; ++i)
      if (j >= 100) f.at(i, j) = 0.9;
  disc(f, 0.055, 0.236, 0.010);  // just below the surface, one dense row above it: a bubble
  const auto bubbles = find_bubbles(f, kEpsBcl);
  ASSERT_EQ(bubbles.size(), 1u);
  EXPECT_NEAR(bubbles[0].y, 0.236, 0.5 * kDx);
}

TEST(FindBubbles, FreeboardRuleUsesColumnSurfaceNotAFixedHeight) {
  // No freeboard at all (bed fills the column) but a bubble touching the top row: the
  // top boundary still makes it freeboard.
  ScalarField f = bed();
  for (double& v : f.values) v = v > 0.9 ? 0.4 : v;
  disc(f, 0.050, 0.299, 0.010);
  EXPECT_TRUE(find_bubbles(f, kEpsBcl).empty());
}

// Issue 32: a region holding a cell of the bottom row is a jet at the distributor, not a
// bubble; one a row above it is a bubble, and so is one at a side wall.
TEST(FindBubbles, AJetAtTheDistributorIsNotABubble) {
  ScalarField f = bed();
  disc(f, 0.030, 0.004, 0.010);  // reaches the bottom row (centres at 0.5 mm)
  disc(f, 0.070, 0.007, 0.010);  // its lowest cells in the third row: two dense rows below it
  disc(f, 0.003, 0.120, 0.010);  // at the left wall
  const auto bubbles = find_bubbles(f, kEpsBcl);
  ASSERT_EQ(bubbles.size(), 2u);
  EXPECT_NEAR(bubbles[0].x, 0.070, 0.5 * kDx);
  EXPECT_NEAR(bubbles[1].y, 0.120, 0.5 * kDx);
}

TEST(FindBubbles, TouchingDiscsAreOneBubbleWithTheUnionArea) {
  ScalarField f = bed();
  disc(f, 0.040, 0.100, 0.020);
  disc(f, 0.058, 0.100, 0.020);
  int union_cells = 0;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i)
      union_cells += in_disc(f, i, j, 0.040, 0.100, 0.020) || in_disc(f, i, j, 0.058, 0.100, 0.020);
  const auto bubbles = find_bubbles(f, kEpsBcl);
  ASSERT_EQ(bubbles.size(), 1u);
  EXPECT_EQ(bubbles[0].cells, union_cells);
  EXPECT_DOUBLE_EQ(bubbles[0].area, union_cells * kDx * kDx);
  EXPECT_NEAR(bubbles[0].x, 0.049, 0.5 * kDx);
}

TEST(FindBubbles, DenseHoleIsSubtracted) {
  ScalarField f = bed();
  const int outer = disc(f, 0.050, 0.120, 0.020);
  const int hole = disc(f, 0.050, 0.120, 0.008, 0.45);
  ASSERT_GT(hole, 30);
  const auto bubbles = find_bubbles(f, kEpsBcl);
  ASSERT_EQ(bubbles.size(), 1u);
  EXPECT_EQ(bubbles[0].cells, outer - hole);
  EXPECT_DOUBLE_EQ(bubbles[0].area, (outer - hole) * kDx * kDx);
}

TEST(FindBubbles, ComponentsBelowMinCellsAreDropped) {
  ScalarField f = bed();
  for (int i = 10; i < 13; ++i) f.at(i, 50) = 0.9;  // 3 cells: dropped at min_cells = 4
  for (int j = 80; j < 82; ++j)
    for (int i = 60; i < 62; ++i) f.at(i, j) = 0.9;  // 2 x 2 = 4 cells: kept
  auto bubbles = find_bubbles(f, kEpsBcl);
  ASSERT_EQ(bubbles.size(), 1u);
  EXPECT_EQ(bubbles[0].cells, 4);
  EXPECT_NEAR(bubbles[0].x, 0.061, 1e-12);
  EXPECT_NEAR(bubbles[0].y, 0.081, 1e-12);
  BubbleOptions o;
  o.min_cells = 1;
  EXPECT_EQ(find_bubbles(f, kEpsBcl, o).size(), 2u);
  o.min_cells = 5;
  EXPECT_TRUE(find_bubbles(f, kEpsBcl, o).empty());
}

TEST(FindBubbles, ConnectivityDecidesCornerContacts) {
  ScalarField f = bed();
  for (int k = 0; k < 2; ++k)  // two 2x2 blocks touching only at a corner
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) f.at(40 + 2 * k + i, 40 + 2 * k + j) = 0.9;
  EXPECT_EQ(find_bubbles(f, kEpsBcl).size(), 1u);
  BubbleOptions o;
  o.connectivity = 4;
  EXPECT_EQ(find_bubbles(f, kEpsBcl, o).size(), 2u);
}

TEST(FindBubbles, InvalidInputThrows) {
  ScalarField f = bed();
  EXPECT_THROW(find_bubbles(f, 1.0), ParameterError);
  EXPECT_THROW(find_bubbles(f, 0.0), ParameterError);
  BubbleOptions o;
  o.connectivity = 6;
  EXPECT_THROW(find_bubbles(f, kEpsBcl, o), ParameterError);
  f.values.pop_back();
  EXPECT_THROW(find_bubbles(f, kEpsBcl), ParameterError);
  f = bed();
  f.at(3, 3) = std::nan("");
  EXPECT_THROW(find_bubbles(f, kEpsBcl), ParameterError);
}

TEST(FindBubbles, WallTimeOnOneField) {
  ScalarField f = bed();
  disc(f, 0.030, 0.080, 0.020);
  disc(f, 0.070, 0.180, 0.008);
  constexpr int reps = 200;
  std::size_t n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) n += find_bubbles(f, kEpsBcl).size();
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  EXPECT_EQ(n, 2u * reps);
  std::cout << "find_bubbles on " << kNx << " x " << kNy << ": " << us << " us per call\n";
  RecordProperty("find_bubbles_us", std::to_string(us));
}

TEST(Histogram, BinsEdgesAndOverflow) {
  const Histogram h = histogram({0.0, 0.005, 0.0099, 0.010, 0.025, 0.199, 0.2, 0.5}, 0.010, 0.2);
  ASSERT_EQ(h.counts.size(), 20u);
  ASSERT_EQ(h.edges.size(), 21u);
  EXPECT_DOUBLE_EQ(h.edges[1], 0.010);
  EXPECT_DOUBLE_EQ(h.edges.back(), 0.2);
  EXPECT_EQ(h.counts[0], 3);
  EXPECT_EQ(h.counts[1], 1);
  EXPECT_EQ(h.counts[2], 1);
  EXPECT_EQ(h.counts[19], 1);
  EXPECT_EQ(h.overflow, 2);
  EXPECT_EQ(histogram({}, 0.01, 0.05).counts.size(), 5u);
  EXPECT_EQ(histogram({0.01}, 0.03, 0.05).counts.size(), 2u);  // last edge 0.06 covers max
  EXPECT_THROW(histogram({0.01}, 0.0, 0.05), ParameterError);
  EXPECT_THROW(histogram({-0.01}, 0.01, 0.05), ParameterError);
  EXPECT_THROW(histogram({std::nan("")}, 0.01, 0.05), ParameterError);
}

// 0, 1, …, 99: quartiles 24.75 and 74.25 (linear interpolation), so 2 · 49.5 / 100^(1/3).
TEST(Histogram, TheSampleSetsTheBinWidth) {
  std::vector<double> x;
  for (int k = 99; k >= 0; --k) x.push_back(k);  // the order does not matter
  EXPECT_NEAR(sample_bin_width(x), 99.0 / std::cbrt(100.0), 1e-12);
  // Eight times the sample, the same spread: bins half as wide.
  std::vector<double> many;
  for (int r = 0; r < 8; ++r) many.insert(many.end(), x.begin(), x.end());
  EXPECT_NEAR(sample_bin_width(many), 0.5 * sample_bin_width(x), 1e-3 * sample_bin_width(x));
  EXPECT_DOUBLE_EQ(sample_bin_width({1.0, 2.0, 4.0}), 0.3);            // fewer than 4: a tenth of the range
  EXPECT_DOUBLE_EQ(sample_bin_width({1.0, 1.0, 1.0, 1.0, 1.0, 3.0}), 0.2);  // no spread between the quartiles
  EXPECT_EQ(sample_bin_width({}), 0.0);
  EXPECT_EQ(sample_bin_width({2.0, 2.0, 2.0, 2.0}), 0.0);
}

constexpr double kDt = 0.0256;  // s

// Snapshot s of bubbles moving straight up (or down) at constant speed.
struct Mover {
  double x, y0, d, u;  // m, m, m, m/s
};

std::vector<std::vector<Bubble>> movie(const std::vector<Mover>& movers, int n, std::vector<double>& times) {
  std::vector<std::vector<Bubble>> snaps;
  times.clear();
  for (int s = 0; s < n; ++s) {
    ScalarField f = bed();
    for (const Mover& m : movers) disc(f, m.x, m.y0 + m.u * s * kDt, m.d);
    snaps.push_back(find_bubbles(f, kEpsBcl));
    times.push_back(1.0 + s * kDt);
  }
  return snaps;
}

TEST(Track, RiseVelocitiesOfTwoBubbles) {
  // The 8-cell disc's pixelated centroid wobbles by ~0.1 cell as it moves 5.12 cells a
  // step, so its u_b scatters by up to ~5% (0.195–0.209 m/s); the 20-cell disc by < 1%.
  std::vector<double> times;
  const auto snaps = movie({{0.030, 0.040, 0.020, 0.5}, {0.070, 0.060, 0.008, 0.2}}, 5, times);
  const auto rows = track(snaps, times);
  ASSERT_EQ(rows.size(), 10u);
  for (std::size_t s = 0; s < 5; ++s) {
    const TrackedBubble& a = rows[2 * s];
    const TrackedBubble& b = rows[2 * s + 1];
    EXPECT_EQ(a.snapshot, s);
    EXPECT_DOUBLE_EQ(a.t, times[s]);
    EXPECT_EQ(a.track, 0);  // the big one sits lower, so it is found first
    EXPECT_EQ(b.track, 1);
    EXPECT_NEAR(a.D_b, 0.020, kDx);
    EXPECT_NEAR(b.D_b, 0.008, kDx);
    if (s == 0) {
      EXPECT_TRUE(std::isnan(a.u_b_step));
      EXPECT_TRUE(std::isnan(b.u_b_step));
    } else {
      EXPECT_NEAR(a.u_b_step, 0.5, 0.05 * 0.5) << "snapshot " << s;
      EXPECT_NEAR(b.u_b_step, 0.2, 0.05 * 0.2) << "snapshot " << s;
    }
    // The fit over five snapshots, the same on every row of the track.
    EXPECT_NEAR(a.u_b, 0.5, 0.01 * 0.5) << "snapshot " << s;
    EXPECT_NEAR(b.u_b, 0.2, 0.01 * 0.2) << "snapshot " << s;
    EXPECT_DOUBLE_EQ(a.u_b, rows[0].u_b);
  }
}

TEST(Track, BubbleMovingDownHasNegativeRiseVelocity) {
  std::vector<double> times;
  const auto snaps = movie({{0.050, 0.200, 0.015, -0.3}}, 5, times);
  const auto rows = track(snaps, times);
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t s = 1; s < 5; ++s) {
    EXPECT_EQ(rows[s].track, 0);
    EXPECT_NEAR(rows[s].u_b_step, -0.3, 0.05 * 0.3);
    EXPECT_NEAR(rows[s].u_b, -0.3, 0.01 * 0.3);
  }
}

TEST(Track, PredictionMovesTheGate) {
  // A (D = 8 mm) rises 5 mm per step. At the third snapshot X sits where A's velocity puts
  // it and Y 4 mm below A's last centroid: both within a gate around that centroid, but Y
  // 9 mm from the prediction. X continues A's track alone; Y is new.
  const double D = 0.008, area = std::numbers::pi * D * D / 4.0;
  auto at = [&](double y) { return Bubble{.x = 0.05, .y = y, .area = area, .D_b = D, .cells = 50}; };
  const auto rows = track({{at(0.100)}, {at(0.105)}, {at(0.110), at(0.101)}}, {0.0, 0.02, 0.04});
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].track, 0);
  EXPECT_NEAR(rows[1].u_b_step, 0.25, 1e-12);
  EXPECT_EQ(rows[2].track, 0);
  EXPECT_DOUBLE_EQ(rows[2].y, 0.110);
  EXPECT_NEAR(rows[2].u_b_step, 0.25, 1e-9);
  EXPECT_NEAR(rows[2].u_b, 0.25, 1e-9);  // three collinear points: the fit is exact
  EXPECT_NEAR(rows[2].u_b_se, 0.0, 1e-9);
  EXPECT_EQ(rows[3].track, 1);
  EXPECT_DOUBLE_EQ(rows[3].y, 0.101);
  EXPECT_TRUE(std::isnan(rows[3].u_b_step));
  EXPECT_TRUE(std::isnan(rows[3].u_b));  // seen once
}

TEST(Track, UnmatchedBubblesStartNewTracksAndGatingHolds) {
  Bubble a{.x = 0.05, .y = 0.05, .area = 1e-4, .D_b = std::sqrt(4e-4 / std::numbers::pi), .cells = 100};
  Bubble far = a;
  far.y += 0.1;  // ~9 D_b away: not the same bubble
  const auto rows = track({{a}, {far}, {}, {a}}, {0.0, 0.1, 0.2, 0.3});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].track, 0);
  EXPECT_EQ(rows[1].track, 1);
  EXPECT_TRUE(std::isnan(rows[1].u_b_step));
  EXPECT_EQ(rows[2].track, 2);  // a gap of two snapshots ends a track
  EXPECT_THROW(track({{a}, {a}}, {0.0, 0.0}), ParameterError);
  EXPECT_THROW(track({{a}}, {0.0, 1.0}), ParameterError);
}

// A voidage field as a coarse-grained solver writes it: each cell's ε is the bed's plus
// (1 − bed) times the fraction of the cell the bubble covers (16 x 16 sub-samples in the
// cells the edge crosses), so a bubble moving a fraction of a cell changes the field.
void smooth_disc(ScalarField& f, double cx, double cy, double d) {
  const double r = 0.5 * d, h = 0.5 * std::hypot(f.dx, f.dy);
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const double x = f.x0 + i * f.dx, y = f.y0 + j * f.dy, rc = std::hypot(x - cx, y - cy);
      if (rc >= r + h) continue;
      double covered = 1.0;
      if (rc > r - h) {
        int in = 0;
        for (int a = 0; a < 16; ++a)
          for (int b = 0; b < 16; ++b)
            in += std::hypot(x + ((a + 0.5) / 16 - 0.5) * f.dx - cx, y + ((b + 0.5) / 16 - 0.5) * f.dy - cy) < r;
        covered = in / 256.0;
      }
      f.at(i, j) += (1.0 - f.at(i, j)) * covered;
    }
}

// Bubbles of `movie`'s movers drawn by smooth_disc on a bed of cell size dx.
std::vector<std::vector<Bubble>> smooth_movie(const std::vector<Mover>& movers, int n, double dx,
                                              std::vector<double>& times) {
  std::vector<std::vector<Bubble>> snaps;
  times.clear();
  for (int s = 0; s < n; ++s) {
    ScalarField f = bed(dx);
    for (const Mover& m : movers) smooth_disc(f, m.x, m.y0 + m.u * s * kDt, m.d);
    snaps.push_back(find_bubbles(f, kEpsBcl));
    times.push_back(1.0 + s * kDt);
  }
  return snaps;
}

// The bubbles of n snapshots kDt apart, each a bed on which draw(field, s) puts them.
template <class Draw>
std::vector<std::vector<Bubble>> drawn(int n, Draw draw, std::vector<double>& times) {
  std::vector<std::vector<Bubble>> snaps;
  times.clear();
  for (int s = 0; s < n; ++s) {
    ScalarField f = bed();
    draw(f, s);
    snaps.push_back(find_bubbles(f, kEpsBcl));
    times.push_back(s * kDt);
  }
  return snaps;
}

TEST(FindBubbles, CentroidOfACoarseGrainedDiscWithinAFractionOfACell) {
  // 20 sub-cell offsets of an 8 mm disc on 1 mm cells: the worst is 0.12 cells. The mean
  // of the 0/1 mask is off by up to 0.18.
  for (double o = 0.0; o < 1.0; o += 0.05) {
    ScalarField f = bed();
    const double x = 0.0503 + 0.3 * o * kDx, y = 0.1 + o * kDx;
    smooth_disc(f, x, y, 0.008);
    const auto b = find_bubbles(f, kEpsBcl);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_LT(std::hypot(b[0].x - x, b[0].y - y), 0.15 * kDx) << "offset " << o << " cells";
  }
}

TEST(Track, RiseVelocityWithinThreePercentFromHalfACellToThreeCellsASnapshot) {
  // An 8 mm bubble on 1 mm cells, five snapshots, at four sub-cell starting offsets. The
  // centroid of a 0/1 mask moves in whole cells, so over half a cell per snapshot its
  // steps jump between 0 and 2x the truth. Measured: within 0.25% at 20 offsets a cell.
  for (double cells_per_snapshot : {0.5, 1.0, 2.0, 3.0})
    for (double offset : {0.0, 0.25, 0.5, 0.75}) {
      const double u = cells_per_snapshot * kDx / kDt;
      std::vector<double> times;
      const auto snaps = smooth_movie({{0.0503 + 0.3 * offset * kDx, 0.1 + offset * kDx, 0.008, u}}, 5, kDx, times);
      const auto rows = track(snaps, times);
      ASSERT_EQ(rows.size(), 5u) << cells_per_snapshot << " cells per snapshot, offset " << offset;
      EXPECT_EQ(rows.back().track, 0);
      EXPECT_NEAR(rows[0].u_b, u, 0.03 * u) << cells_per_snapshot << " cells per snapshot, offset " << offset;
    }
}

TEST(Track, TheSameFieldAtTwiceTheResolutionGivesTheSameRiseVelocity) {
  const double u = 1.5 * kDx / kDt;
  std::vector<double> t1, t2;
  const auto coarse = track(smooth_movie({{0.0502, 0.1003, 0.009, u}}, 6, kDx, t1), t1);
  const auto fine = track(smooth_movie({{0.0502, 0.1003, 0.009, u}}, 6, 0.5 * kDx, t2), t2);
  ASSERT_EQ(coarse.size(), 6u);
  ASSERT_EQ(fine.size(), 6u);
  EXPECT_NEAR(coarse[0].u_b, fine[0].u_b, 0.03 * fine[0].u_b);
  EXPECT_NEAR(fine[0].u_b, u, 0.03 * u);
}

TEST(Track, ABubbleAtRestHasZeroRiseVelocityWithinTwoStandardErrors) {
  // Its voidage flickers by up to ±0.05 from snapshot to snapshot, as a real bubble's does,
  // so its centroid jitters by a fraction of a cell.
  std::vector<std::vector<Bubble>> snaps;
  std::vector<double> times;
  for (int s = 0; s < 8; ++s) {
    ScalarField f = bed();
    smooth_disc(f, 0.0503, 0.1007, 0.010);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i)
        if (f.at(i, j) > kEpsBcl && j < kSurface) f.at(i, j) -= 0.05 * (1.0 + std::sin(3.1 * i + 7.7 * j + 5.3 * s)) / 2.0;
    snaps.push_back(find_bubbles(f, kEpsBcl));
    times.push_back(s * kDt);
  }
  const auto rows = track(snaps, times);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows.back().track, 0);
  EXPECT_GT(rows[0].u_b_se, 0.0);
  EXPECT_LT(rows[0].u_b_se, 0.1 * kDx / kDt);  // a tenth of a cell per snapshot
  EXPECT_LE(std::abs(rows[0].u_b), 2.0 * rows[0].u_b_se);
}

TEST(Track, ASplitEndsTheTrackAndStartsOneForEachFragment) {
  // A 14 mm bubble rises 2 mm per snapshot for four snapshots, then is two 9 mm bubbles
  // 11 mm either side of where it would be: both within the parent's gate.
  std::vector<double> times;
  const auto snaps = drawn(7, [](ScalarField& f, int s) {
    const double y = 0.100 + 0.002 * s;
    if (s < 4) smooth_disc(f, 0.050, y, 0.014);
    else smooth_disc(f, 0.039, y, 0.009), smooth_disc(f, 0.061, y, 0.009);
  }, times);
  const auto rows = track(snaps, times);
  ASSERT_EQ(rows.size(), 4u + 2 * 3);
  for (const TrackedBubble& r : rows) EXPECT_EQ(r.track == 0, r.snapshot < 4) << "snapshot " << r.snapshot;
  const auto tracks = tracks_of(rows);
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[0].snapshots, 4u);
  EXPECT_NEAR(tracks[0].D_b, 0.014, 0.05 * 0.014);
  for (int k : {1, 2}) {
    EXPECT_EQ(tracks[k].snapshots, 3u);
    EXPECT_NEAR(tracks[k].u_b, 0.002 / kDt, 0.03 * 0.002 / kDt);
    EXPECT_NEAR(tracks[k].D_b, 0.009, 0.05 * 0.009);
  }
}

TEST(Track, AMergeEndsBothTracksAndStartsOne) {
  // Two 9 mm bubbles side by side rise 2 mm per snapshot and become one 14 mm bubble
  // between them: the greedy matcher of old handed it to one of them.
  std::vector<double> times;
  const auto snaps = drawn(7, [](ScalarField& f, int s) {
    const double y = 0.100 + 0.002 * s;
    if (s < 3) smooth_disc(f, 0.044, y, 0.009), smooth_disc(f, 0.0564, y, 0.009);
    else smooth_disc(f, 0.050, y, 0.014);
  }, times);
  const auto rows = track(snaps, times);
  ASSERT_EQ(rows.size(), 2 * 3 + 4u);
  for (const TrackedBubble& r : rows) EXPECT_EQ(r.track == 2, r.snapshot >= 3) << "snapshot " << r.snapshot;
  const auto tracks = tracks_of(rows);
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[2].snapshots, 4u);
  EXPECT_NEAR(tracks[2].u_b, 0.002 / kDt, 0.03 * 0.002 / kDt);
  EXPECT_NEAR(tracks[0].u_b, 0.002 / kDt, 0.03 * 0.002 / kDt);
}

TEST(Track, TheFitAndItsStandardErrorOnThreeKnownPoints) {
  // y = 0, 1, 3 mm at t = 0, 1, 2 s: slope 1.5 mm/s, residuals 1/6, −1/3, 1/6 mm, so
  // se = sqrt((1/6) / (3 − 2) / 2) = sqrt(1/12) mm/s.
  Bubble a{.x = 0.05, .y = 0.05, .area = 1e-4, .D_b = std::sqrt(4e-4 / std::numbers::pi), .cells = 100};
  auto up = [&](double dy) { Bubble b = a; b.y += dy; return b; };
  const auto rows = track({{up(0.0)}, {up(0.001)}, {up(0.003)}}, {0.0, 1.0, 2.0});
  ASSERT_EQ(rows.size(), 3u);
  for (const TrackedBubble& r : rows) {
    EXPECT_NEAR(r.u_b, 1.5e-3, 1e-15);
    EXPECT_NEAR(r.u_b_se, std::sqrt(1.0 / 12.0) * 1e-3, 1e-15);
  }
  EXPECT_NEAR(rows[2].u_b_step, 2e-3, 1e-15);
  const auto two = track({{up(0.0)}, {up(0.001)}}, {0.0, 1.0});  // below kMinTrackSnapshots
  EXPECT_TRUE(std::isnan(two[1].u_b));
  EXPECT_TRUE(std::isnan(two[1].u_b_se));
  EXPECT_NEAR(two[1].u_b_step, 1e-3, 1e-15);
}

TEST(Track, AOneSnapshotGapIsBridged) {
  // The bubble is missing from snapshot 2 (below min_cells, say): one track of four rows,
  // its u_b_step at snapshot 3 over the two intervals. With max_gap = 0 it is two tracks.
  Bubble a{.x = 0.05, .y = 0.05, .area = 1e-4, .D_b = std::sqrt(4e-4 / std::numbers::pi), .cells = 100};
  auto up = [&](double dy) { Bubble b = a; b.y += dy; return b; };
  const std::vector<std::vector<Bubble>> snaps{{up(0.0)}, {up(0.002)}, {}, {up(0.006)}, {up(0.008)}};
  const std::vector<double> times{0.0, 0.01, 0.02, 0.03, 0.04};
  const auto rows = track(snaps, times);
  ASSERT_EQ(rows.size(), 4u);
  for (const TrackedBubble& r : rows) EXPECT_EQ(r.track, 0);
  EXPECT_NEAR(rows[2].u_b_step, 0.2, 1e-9);
  EXPECT_NEAR(rows[0].u_b, 0.2, 1e-9);
  const auto strict = track(snaps, times, {.max_distance = 1.0, .max_gap = 0});
  ASSERT_EQ(strict.size(), 4u);
  EXPECT_EQ(strict[2].track, 1);
  EXPECT_THROW(track(snaps, times, {.max_distance = 1.0, .max_gap = -1}), ParameterError);
}

TEST(AnalyseSnapshots, EachTrackCountsOnceInTheRiseVelocities) {
  // A bubble rising through five snapshots, and one seen in the last two only: one u_b.
  std::vector<ScalarField> fields;
  std::vector<double> times;
  for (int s = 0; s < 5; ++s) {
    fields.push_back(bed());
    smooth_disc(fields.back(), 0.030, 0.100 + 0.002 * s, 0.010);
    if (s >= 3) smooth_disc(fields.back(), 0.070, 0.150, 0.010);
    times.push_back(s * kDt);
  }
  const auto levels = analyse_snapshots(fields, times, {kEpsBcl}, 0.005, 0.05);
  ASSERT_EQ(levels.size(), 1u);
  EXPECT_EQ(levels[0].bubbles.size(), 7u);
  ASSERT_EQ(levels[0].tracks.size(), 2u);
  EXPECT_EQ(levels[0].tracks[0].snapshots, 5u);
  EXPECT_EQ(levels[0].tracks[1].snapshots, 2u);
  EXPECT_DOUBLE_EQ(levels[0].tracks[1].t_first, 3 * kDt);
  const std::vector<double> u = rise_velocities(levels[0]);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_NEAR(u[0], 0.002 / kDt, 0.03 * 0.002 / kDt);
}

}  // namespace
}  // namespace spa::analysis
