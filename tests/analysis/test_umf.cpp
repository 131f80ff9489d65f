// u_mf from synthetic pressure-drop curves of beds with a known u_mf: a Group D bed with a
// strong inertial (b u0²) term and a Group A bed where the viscous term dominates, with
// ±1% multiplicative noise from a fixed seed; then the error cases and the CSV reader.
//
// Group D: plateau 7800 Pa, u_mf = 0.65 m/s, the viscous and inertial terms each half the
//   plateau at u_mf: a = 3900 / 0.65 = 6000 Pa s/m, b = 3900 / 0.65² = 9230.769 Pa s²/m².
// Group A: plateau 2200 Pa, u_mf = 3 mm/s, b = 1e6 Pa s²/m² (b u_mf² = 9 Pa, 0.4%),
//   a = (2200 − 9) / 0.003 = 730333.3 Pa s/m.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/umf.hpp"
#include "solver/params.hpp"

namespace spa::analysis {
namespace {

struct Bed {
  double plateau, a, b;
  double u_mf() const { return 2.0 * plateau / (a + std::sqrt(a * a + 4.0 * b * plateau)); }
  double dP(double u) const { return std::min(plateau, a * u + b * u * u); }
};

const Bed kGroupD{7800.0, 6000.0, 3900.0 / (0.65 * 0.65)};
const Bed kGroupA{2200.0, (2200.0 - 9.0) / 0.003, 1e6};

// Uniform in [−1, 1] straight from mt19937's 32-bit output, so the noise is the same on
// every standard library.
struct Noise {
  std::mt19937 rng;
  explicit Noise(std::uint32_t seed) : rng(seed) {}
  double operator()() { return 2.0 * static_cast<double>(rng()) / 4294967295.0 - 1.0; }
};

// A run in time order: u0 rises 0 → 2 u_mf over n_up samples with a packed-bed overshoot
// (1.3× the Ergun coefficients, capped 12% above the plateau), holds at 2 u_mf for n_hold,
// then decreases to 0 over n_down samples along the defluidization curve. ±1% noise.
std::vector<UmfSample> run(const Bed& bed, int n_up, int n_hold, int n_down, std::uint32_t seed) {
  Noise noise(seed);
  const double umax = 2.0 * bed.u_mf(), dt = 0.1;
  std::vector<UmfSample> s;
  double t = 0.0;
  for (int i = 0; i < n_up; ++i, t += dt) {
    const double u = umax * i / n_up;
    const double packed = 1.3 * (bed.a * u + bed.b * u * u);
    const double dp = packed < 1.12 * bed.plateau && u < 1.1 * bed.u_mf() ? packed : bed.plateau;
    s.push_back({t, u, dp * (1.0 + 0.01 * noise())});
  }
  for (int i = 0; i < n_hold; ++i, t += dt) s.push_back({t, umax, bed.plateau * (1.0 + 0.01 * noise())});
  for (int i = 0; i <= n_down; ++i, t += dt) {
    const double u = umax * (1.0 - static_cast<double>(i) / n_down);
    s.push_back({t, u, bed.dP(u) * (1.0 + 0.01 * noise())});
  }
  return s;
}

// A decreasing sweep of n points from u_hi to 0, as a file holding only that sweep would.
std::vector<UmfSample> sweep(const Bed& bed, double u_hi, int n, std::uint32_t seed) {
  Noise noise(seed);
  std::vector<UmfSample> s;
  for (int i = 0; i < n; ++i) {
    const double u = u_hi * (1.0 - static_cast<double>(i) / (n - 1));
    s.push_back({static_cast<double>(i), u, bed.dP(u) * (1.0 + 0.01 * noise())});
  }
  return s;
}

void expect_rel(double actual, double expected, double rel) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "relative tolerance " << rel;
}

TEST(Umf, TestBedsHaveTheStatedUmf) {
  EXPECT_NEAR(kGroupD.u_mf(), 0.65, 1e-12);
  EXPECT_NEAR(kGroupA.u_mf(), 0.003, 1e-12);
}

TEST(Umf, GroupDFromAFullRun) {
  // 300 up, 100 hold, 400 down: the branch (501 samples) is binned to 100 points.
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const UmfFit f = fit_umf(run(kGroupD, 300, 100, 400, seed));
    SCOPED_TRACE(seed);
    expect_rel(f.u_mf, 0.65, 0.02);
    expect_rel(f.plateau_dP, 7800.0, 0.01);
    expect_rel(f.a, kGroupD.a, 0.25);
    expect_rel(f.b, kGroupD.b, 0.25);
    EXPECT_LT(f.rms_plateau, 0.01 * 7800.0);
    EXPECT_LT(f.rms_fixed_bed, 0.01 * 7800.0);
    EXPECT_GE(f.n_plateau, 3u);
    EXPECT_GE(f.n_fixed_bed, 3u);
    EXPECT_EQ(f.n_plateau + f.n_fixed_bed, 100u);
  }
}

TEST(Umf, GroupAFromAFullRun) {
  for (std::uint32_t seed : {4u, 5u, 6u}) {
    const UmfFit f = fit_umf(run(kGroupA, 300, 100, 400, seed));
    SCOPED_TRACE(seed);
    expect_rel(f.u_mf, 0.003, 0.02);
    expect_rel(f.plateau_dP, 2200.0, 0.01);
    expect_rel(f.a, kGroupA.a, 0.05);
  }
}

// A slugging bed: while fluidized, dP swings about the bed's weight as slugs pass (here
// ±A at a slug period of 1/2.5 of the sweep's plateau part, at every phase), on top of the
// ±1% noise. The fitted plateau follows whichever swings the plateau points catch; the
// weight line does not move. Group D, sweep 1.3 m/s → 0 in 200 points, A = 600 Pa (8% of
// the plateau): measured, the fitted plateau puts u_mf up to 2.0% off over 16 phases, the
// weight line 0.14%.
std::vector<UmfSample> slugging_sweep(const Bed& bed, double amplitude, double phase, std::uint32_t seed) {
  Noise noise(seed);
  std::vector<UmfSample> s;
  const double u_hi = 2.0 * bed.u_mf();
  for (int i = 0; i < 200; ++i) {
    const double u = u_hi * (1.0 - i / 199.0);
    const double slug = u > bed.u_mf() ? amplitude * std::sin(2.5 * 2.0 * M_PI * (u_hi - u) / (u_hi - bed.u_mf()) + phase) : 0.0;
    s.push_back({static_cast<double>(i), u, std::min(bed.dP(u) * (1.0 + 0.01 * noise()), bed.plateau + slug)});
  }
  return s;
}

TEST(Umf, TheWeightLineHoldsOnASluggingBed) {
  double worst_fit = 0.0, worst_weight = 0.0;
  for (int k = 0; k < 16; ++k) {
    const std::vector<UmfSample> s = slugging_sweep(kGroupD, 600.0, 2.0 * M_PI * k / 16.0, 10u + k);
    const UmfFit fitted = fit_umf_curve(s), weight = fit_umf_weight_line(s, kGroupD.plateau);
    EXPECT_EQ(weight.plateau_dP, kGroupD.plateau);
    worst_fit = std::max(worst_fit, std::abs(fitted.u_mf / 0.65 - 1.0));
    worst_weight = std::max(worst_weight, std::abs(weight.u_mf / 0.65 - 1.0));
  }
  std::printf("worst |u_mf error| over 16 slug phases: fitted plateau %.4f, weight line %.4f\n", worst_fit, worst_weight);
  EXPECT_LT(worst_weight, 0.01);
  EXPECT_GT(worst_fit, 2.0 * worst_weight);
  // Without slugs both find the same u_mf.
  const std::vector<UmfSample> calm = sweep(kGroupD, 1.3, 200, 7u);
  expect_rel(fit_umf_weight_line(calm, kGroupD.plateau).u_mf, 0.65, 0.005);
  expect_rel(fit_umf_curve(calm).u_mf, 0.65, 0.005);
  EXPECT_THROW(fit_umf_weight_line(calm, 0.0), ParameterError);
  EXPECT_THROW(fit_umf_weight_line(sweep(kGroupD, 0.5, 50, 8u), kGroupD.plateau), ParameterError)
      << "a fixed bed that never reaches its weight below the largest u0";
}

TEST(Umf, FewPointsNoBinning) {
  // 25 points, below max_points: fitted as they are.
  const UmfFit f = fit_umf(sweep(kGroupD, 1.3, 25, 9));
  expect_rel(f.u_mf, 0.65, 0.02);
  expect_rel(f.plateau_dP, 7800.0, 0.01);
  EXPECT_EQ(f.n_plateau + f.n_fixed_bed, 25u);
  // Noise-free, the split is exact and so is the fit.
  std::vector<UmfSample> clean;
  for (int i = 0; i <= 20; ++i) clean.push_back({double(i), 1.3 * (1.0 - i / 20.0), kGroupD.dP(1.3 * (1.0 - i / 20.0))});
  const UmfFit g = fit_umf(clean);
  EXPECT_NEAR(g.u_mf, 0.65, 1e-9);
  EXPECT_NEAR(g.a, kGroupD.a, 1e-6);
  EXPECT_NEAR(g.b, kGroupD.b, 1e-6);
  EXPECT_NEAR(g.rms_plateau, 0.0, 1e-9);
  EXPECT_EQ(g.n_plateau, 11u);  // u0 = 0.65 (on both curves) … 1.3
}

TEST(Umf, UsesTheDecreasingBranch) {
  const auto r = run(kGroupD, 300, 100, 400, 1);
  const auto branch = defluidization_branch(r);
  EXPECT_EQ(branch.size(), 501u);  // hold + down
  for (std::size_t i = 1; i < branch.size(); ++i) EXPECT_LE(branch[i - 1].u0, branch[i].u0);
  // The rising branch with its overshoot alone would give another u_mf.
  const std::vector<UmfSample> up(r.begin(), r.begin() + 300);
  const UmfFit f_up = fit_umf(up);
  EXPECT_GT(std::abs(f_up.u_mf - 0.65) / 0.65, 0.05) << f_up.u_mf;
}

TEST(Umf, ALinearFixedBedMisplacesUmf) {
  // With b = 0 the line through the origin is too steep near u_mf (it averages the
  // curvature over the fixed bed) and the intersection moves out, ≈ 0.74 m/s.
  UmfOptions linear;
  linear.inertial_term = false;
  const auto r = run(kGroupD, 300, 100, 400, 1);
  const double err_quad = std::abs(fit_umf(r).u_mf - 0.65) / 0.65;
  double err_lin = 1.0;
  try {
    err_lin = std::abs(fit_umf(r, linear).u_mf - 0.65) / 0.65;
  } catch (const ParameterError&) {
    // also acceptable: the straight line does not even give a plateau
  }
  EXPECT_GT(err_lin, 0.05);
  EXPECT_GT(err_lin, 5.0 * err_quad);
}

TEST(Umf, TooFewPoints) {
  const auto s = sweep(kGroupD, 1.3, 5, 1);
  try {
    fit_umf(s);
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("5 points"), std::string::npos) << m;
    EXPECT_NE(m.find("at least 6"), std::string::npos) << m;
  }
}

TEST(Umf, NoPlateau) {
  // A bed that never fluidizes: dP keeps rising as a u0 + b u0² to 2.6 m/s.
  Noise noise(3);
  std::vector<UmfSample> s;
  for (int i = 0; i <= 60; ++i) {
    const double u = 2.6 * (1.0 - i / 60.0);
    s.push_back({double(i), u, (kGroupD.a * u + kGroupD.b * u * u) * (1.0 + 0.01 * noise())});
  }
  try {
    fit_umf(s);
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("no plateau"), std::string::npos) << e.what();
  }
  // Same without noise.
  for (auto& p : s) p.dP = kGroupD.a * p.u0 + kGroupD.b * p.u0 * p.u0;
  EXPECT_THROW(fit_umf(s), ParameterError);
}

// A wet plug held at its weight while u0 falls to 0.13 m/s, then on the distributor: the
// best split leaves three "fixed-bed" points that a quadratic through the origin fits only
// with a negative viscous term. That is no packed bed, and no u_mf (nightly wet bed, m = 3,
// b194540: the fit read 0.033 m/s).
TEST(Umf, AFixedBedWithoutAPositiveViscousTermIsRefused) {
  std::vector<UmfSample> s;
  for (int i = 1; i <= 60; ++i) {
    const double u = 0.01 * i;
    s.push_back({double(i), u, i == 1 ? 25.0 : i == 2 ? 600.0 : i == 3 ? 1850.0 : 1860.0 + 20.0 * ((i % 3) - 1)});
  }
  try {
    const UmfFit f = fit_umf_curve(s);
    FAIL() << "accepted u_mf = " << f.u_mf << " with a = " << f.a;
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("no positive viscous term"), std::string::npos) << e.what();
  }
}

TEST(Umf, NonPositiveU0Range) {
  std::vector<UmfSample> s;
  for (int i = 0; i < 10; ++i) s.push_back({double(i), 0.0, 100.0});
  EXPECT_THROW(fit_umf(s), ParameterError);
  for (int i = 0; i < 10; ++i) s[i].u0 = 0.5;
  EXPECT_THROW(fit_umf(s), ParameterError);
  s[3].u0 = -0.1;
  EXPECT_THROW(fit_umf(s), ParameterError);
}

TEST(Umf, SamplesOutOfTimeOrder) {
  auto s = sweep(kGroupD, 1.3, 20, 1);
  std::swap(s[3].t, s[4].t);
  EXPECT_THROW(fit_umf(s), ParameterError);
}

TEST(FixedBedLine, SlopeIsThePermeabilityAndInterceptTheCompactionFlow) {
  // The soft original Group A bed of the nightly (studies/findings.md, section 7): a bed at
  // rest of slope 14000 Pa s/m through which its own compaction pushes 0.3 mm/s of gas,
  // dP = min(62 Pa, 14000 (u0 + 0.0003)): u_mf = 62 / 14000 − 0.0003 = 4.129 mm/s.
  const double a = 14000.0, u_c = 3e-4, plateau = 62.0, u_mf = plateau / a - u_c;
  std::vector<UmfSample> branch;
  for (int i = 0; i <= 50; ++i) {
    const double u = 0.006 * (1.0 - i / 50.0);
    branch.push_back({double(i), u, std::min(plateau, a * (u + u_c))});
  }
  const FixedBedLine line = fixed_bed_line(branch, 0.5 * u_mf);
  expect_rel(line.slope, a, 1e-9);
  expect_rel(line.intercept, a * u_c, 1e-9);
  EXPECT_EQ(line.n, 17u) << "u0 = 0.12 ... 2.04 mm/s: the points at rest, none of the kink, not u0 = 0";
  // A bed at rest without compaction reads a line through the origin.
  for (UmfSample& p : branch) p.dP = std::min(plateau, a * p.u0);
  EXPECT_NEAR(fixed_bed_line(branch, 0.5 * u_mf).intercept, 0.0, 1e-9 * plateau);
}

TEST(FixedBedLine, NeedsThreePointsAtTwoU0) {
  const std::vector<UmfSample> two = {{0.0, 2e-3, 28.0}, {1.0, 1e-3, 14.0}, {2.0, 0.0, 0.0}};
  try {
    fixed_bed_line(two, 0.01);
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("2 point(s) with 0 < u0"), std::string::npos) << e.what();
  }
  const std::vector<UmfSample> one_u0 = {{0.0, 1e-3, 14.0}, {1.0, 1e-3, 15.0}, {2.0, 1e-3, 13.0}};
  EXPECT_THROW(fixed_bed_line(one_u0, 0.01), ParameterError);
}

TEST(BinByU0, AveragesWithinEqualWidthBins) {
  // u0 in [0, 1], 2 bins: [0, 0.5) and [0.5, 1].
  const std::vector<UmfSample> s{{0, 0.0, 0}, {1, 0.2, 10}, {2, 0.5, 20}, {3, 1.0, 40}};
  const auto b = bin_by_u0(s, 2);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_DOUBLE_EQ(b[0].u0, 0.1);
  EXPECT_DOUBLE_EQ(b[0].dP, 5.0);
  EXPECT_DOUBLE_EQ(b[0].t, 0.5);
  EXPECT_DOUBLE_EQ(b[1].u0, 0.75);
  EXPECT_DOUBLE_EQ(b[1].dP, 30.0);
  EXPECT_EQ(bin_by_u0(s, 10).size(), 4u);  // empty bins dropped
}

class UmfCsv : public ::testing::Test {
 protected:
  std::filesystem::path path_;
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("spa_umf_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".csv");
  }
  void TearDown() override { std::filesystem::remove(path_); }
  void write(const std::string& text) { std::ofstream(path_) << text; }
};

TEST_F(UmfCsv, ColumnsInAnyOrderExtraColumnsIgnored) {
  write("# defluidization of a Group D bed\n"
        "dP, bubbles ,t,u0\r\n"
        "7800,3,0.0,1.3\n"
        "\n"
        "# a comment between rows\n"
        "3900.5,x,0.1,0.5\n"
        "0,,0.2,0\n");
  const auto s = read_umf_csv(path_.string());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].dP, 7800.0);
  EXPECT_DOUBLE_EQ(s[0].u0, 1.3);
  EXPECT_DOUBLE_EQ(s[1].t, 0.1);
  EXPECT_DOUBLE_EQ(s[1].dP, 3900.5);
  EXPECT_DOUBLE_EQ(s[2].u0, 0.0);
}

TEST_F(UmfCsv, WithoutTimeColumnTheRowIndexIsTime) {
  write("u0,dP\n1.0,5\n0.5,3\n");
  const auto s = read_umf_csv(path_.string());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].t, 0.0);
  EXPECT_DOUBLE_EQ(s[1].t, 1.0);
}

TEST_F(UmfCsv, RoundTripThroughTheFit) {
  std::ofstream out(path_);
  out << "t,u0,dP\n";
  out.precision(17);
  for (const auto& p : run(kGroupD, 300, 100, 400, 2)) out << p.t << ',' << p.u0 << ',' << p.dP << '\n';
  out.close();
  expect_rel(fit_umf(read_umf_csv(path_.string())).u_mf, 0.65, 0.02);
}

TEST_F(UmfCsv, BadNumberNamesFileAndLine) {
  write("# header follows\nt,u0,dP\n0,1.0,7800\n1,0.9,78OO\n");
  try {
    read_umf_csv(path_.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path_.string() + ":4:"), std::string::npos) << m;
    EXPECT_NE(m.find("dP"), std::string::npos) << m;
    EXPECT_NE(m.find("78OO"), std::string::npos) << m;
  }
}

TEST_F(UmfCsv, MissingDpColumn) {
  write("t,u0,pressure\n0,1,7800\n");
  try {
    read_umf_csv(path_.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path_.string() + ":1:"), std::string::npos) << m;
    EXPECT_NE(m.find("'dP'"), std::string::npos) << m;
  }
}

TEST_F(UmfCsv, OtherErrors) {
  write("u0,dP\n1.0\n");  // short row
  EXPECT_THROW(read_umf_csv(path_.string()), std::runtime_error);
  write("# only comments\n");
  EXPECT_THROW(read_umf_csv(path_.string()), std::runtime_error);
  EXPECT_THROW(read_umf_csv((path_.parent_path() / "no_such_dir_spa" / "x.csv").string()), std::runtime_error);
}

}  // namespace
}  // namespace spa::analysis
