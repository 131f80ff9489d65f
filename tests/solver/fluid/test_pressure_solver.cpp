// The pressure equation's solver (MGPCG) against a sparse direct solve of the same system,
// its cost in iterations as the grid grows, and its bits on one and two threads.

#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>

#include "../dem/fixtures.hpp"
#include "solver/fluid/pressure_solver.hpp"

namespace spa::test {
namespace {

// A bed-like system: links varying over two decades (dense bed against freeboard, as
// ε d / h² does), walls and distributor closed, the outlet open; a random right-hand side.
FivePointSystem bed_like_system(int nx, int ny, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FivePointSystem s(nx, ny);
  auto link = [&](double y) { return (y < 0.5 ? 0.01 : 1.0) * (0.5 + u(rng)); };
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) s.ax[static_cast<std::size_t>(j) * (nx + 1) + i] = link((j + 0.5) / ny);
  for (int j = 1; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) s.ay[static_cast<std::size_t>(j) * nx + i] = link(static_cast<double>(j) / ny);
  for (double& b : s.b) b = u(rng) - 0.5;
  return s;
}

std::vector<double> direct_solve(const FivePointSystem& s) {
  const int n = s.nx * s.ny;
  std::vector<Eigen::Triplet<double>> t;
  auto P = [&](int i, int j) { return j * s.nx + i; };
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      const double w = s.ax[static_cast<std::size_t>(j) * (s.nx + 1) + i], e = s.ax[static_cast<std::size_t>(j) * (s.nx + 1) + i + 1];
      const double so = s.ay[static_cast<std::size_t>(j) * s.nx + i], no = s.ay[static_cast<std::size_t>(j + 1) * s.nx + i];
      t.emplace_back(P(i, j), P(i, j), w + e + so + no);
      if (i > 0) t.emplace_back(P(i, j), P(i - 1, j), -w);
      if (i + 1 < s.nx) t.emplace_back(P(i, j), P(i + 1, j), -e);
      if (j > 0) t.emplace_back(P(i, j), P(i, j - 1), -so);
      if (j + 1 < s.ny) t.emplace_back(P(i, j), P(i, j + 1), -no);
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  const Eigen::VectorXd x = ldlt.solve(Eigen::Map<const Eigen::VectorXd>(s.b.data(), n));
  return {x.data(), x.data() + n};
}

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff += (a[k] - b[k]) * (a[k] - b[k]);
    norm += b[k] * b[k];
  }
  return std::sqrt(diff / norm);
}

TEST(PressureSolver, AgreesWithADirectSolveOnOddAndEvenGrids) {
  for (auto [nx, ny] : {std::pair{42, 125}, std::pair{7, 9}, std::pair{64, 64}, std::pair{1, 30}}) {
    const FivePointSystem s = bed_like_system(nx, ny, 7);
    std::vector<double> p(s.size(), 0.0);
    PressureSolver solver;
    const PressureSolveStats stats = solver.solve(s, p, 0.0);
    EXPECT_LE(stats.relative_residual, PressureSolver::kRelativeTolerance) << nx << " x " << ny;
    // The field's error is bounded by the residual times the condition number (1e5 here).
    EXPECT_LT(relative_difference(p, direct_solve(s)), 1e-6) << nx << " x " << ny;
  }
}

TEST(PressureSolver, IterationsDoNotGrowWithTheGrid) {
  // Multigrid's point: the cost per cell stays flat. Plain CG's count would double with
  // each doubling of the cells across.
  std::vector<int> counts;
  for (int scale : {1, 2, 4}) {
    const FivePointSystem s = bed_like_system(25 * scale, 75 * scale, 3);
    std::vector<double> p(s.size(), 0.0);
    counts.push_back(PressureSolver().solve(s, p, 0.0).iterations);
  }
  EXPECT_LE(counts[2], counts[0] + 4) << counts[0] << ", " << counts[1] << ", " << counts[2] << " iterations";
  EXPECT_LE(counts[2], 40);
}

TEST(PressureSolver, StartsFromTheGivenFieldAndStopsAtOnceWhenItSolves) {
  const FivePointSystem s = bed_like_system(20, 40, 5);
  std::vector<double> p(s.size(), 0.0);
  PressureSolver solver;
  solver.solve(s, p, 0.0);
  EXPECT_EQ(solver.solve(s, p, 0.0).iterations, 0);
}

TEST(PressureSolver, OneAndTwoThreadsGiveTheSameBits) {
  const FivePointSystem s = bed_like_system(42, 125, 11);
  auto solve = [&](int threads) {
    return with_threads(threads, [&] {
      std::vector<double> p(s.size(), 0.0);
      PressureSolver().solve(s, p, 0.0);
      return p;
    });
  };
  EXPECT_EQ(solve(1), solve(2));
}

TEST(PressureSolver, AnIndefiniteSystemIsAnErrorNamingTheTime) {
  FivePointSystem s = bed_like_system(20, 40, 5);
  for (double& a : s.ay) a = -a;
  std::vector<double> p(s.size(), 0.0);
  try {
    PressureSolver().solve(s, p, 0.125);
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("t = 0.125 s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spa::test
