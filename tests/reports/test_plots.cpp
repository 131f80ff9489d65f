// The report's plots from a small synthetic study (every id drawn, real PNG and SVG files,
// missing data dropping plots rather than failing), the comparison overlay, gnuplot's
// failure message, and the particle snapshot reader against the solver's writer.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/vtk.hpp"
#include "reports/gnuplot.hpp"
#include "reports/plots.hpp"
#include "analysis/vtk_particles.hpp"
#include "solver/params.hpp"
#include "tests/scratch.hpp"

namespace spa::reports {
namespace {

namespace fs = std::filesystem;
using analysis::Study, analysis::RunAnalysis, analysis::BubbleLevel, analysis::ParticleSnapshot,
    analysis::read_particles_vtk, analysis::write_particles_vtk;

// One folder per process and test (ctest runs tests side by side), with a space in its
// name because results folders may have one.
fs::path temp_dir(const std::string& name) {
  static const spa::testing::ScratchDir scratch("spa_test_plots ");
  const fs::path dir = scratch.path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A bed of n_x × n_y particles of diameter d (m), lower rows tagged 0, upper rows 1.
Particles bed(int n_x, int n_y, double d, double shift) {
  Particles p;
  for (int j = 0; j < n_y; ++j)
    for (int i = 0; i < n_x; ++i) {
      ParticleSpec s;
      s.x = d * (i + 0.5) + (j % 2) * shift;
      s.y = d * (j + 0.5);
      s.d = d;
      s.mass = sphere_mass(2500.0, d);
      s.vx = 0.01 * i;
      s.vy = -0.02 * j;
      s.tag = j < n_y / 2 ? 0 : 1;
      p.push_back(s);
    }
  return p;
}

// Voidage of a 40 mm × 80 mm bed in 5 mm cells: packed (0.4), a round bubble centred at
// y_bubble, freeboard above 60 mm.
analysis::ScalarField voidage(double y_bubble, double t) {
  analysis::ScalarField f;
  f.nx = 8;
  f.ny = 16;
  f.dx = f.dy = 0.005;
  f.x0 = f.y0 = 0.0025;
  f.name = "voidage";
  f.time = t;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const double x = f.x0 + i * f.dx, y = f.y0 + j * f.dy;
      const double r = std::hypot(x - 0.02, y - y_bubble);
      f.values.push_back(y > 0.06 ? 1.0 : r < 0.01 ? 0.9 : 0.4);
    }
  return f;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunAnalysis run(const fs::path& dir, const std::string& scenario, int m, bool with_branch) {
  RunAnalysis r;
  r.scenario = scenario;
  r.m = m;
  r.seed = 1;
  r.dir = (dir / (scenario + "_m" + std::to_string(m))).string();
  fs::create_directories(r.dir);
  r.d = 0.002;
  r.bed_width = 0.04;
  r.umf_wen_yu = 0.55;
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.05 * k;
    r.t.push_back(t);
    r.u0.push_back(1.0);
    r.dP.push_back(3000.0);
    r.H_L.push_back(0.015 + 0.005 * (1.0 - std::exp(-t * m)));
    r.bed_height.push_back(0.06);
  }
  if (with_branch) {
    // dP = a u0 + b u0² below u_mf, the plateau above it.
    const double a = 4000.0, b = 2000.0, plateau = 3000.0 + 10.0 * m;
    for (int k = 0; k <= 20; ++k) {
      const double u = 0.05 * k;
      r.defluidization.push_back({2.0 - 0.05 * k, u, std::min(a * u + b * u * u, plateau)});
    }
    analysis::UmfFit fit;
    fit.a = a;
    fit.b = b;
    fit.plateau_dP = plateau;
    fit.u_mf = 2 * plateau / (a + std::sqrt(a * a + 4 * b * plateau));
    r.umf = fit;
  }
  for (double eps : {0.7, 0.8}) {
    BubbleLevel level;
    level.eps_bcl = eps;
    for (int k = 0; k < 4; ++k) {
      analysis::TrackedBubble b;
      b.snapshot = static_cast<std::size_t>(k);
      b.t = 1.0 + 0.1 * k;
      b.track = k;  // one row per track, the first too short for a u_b
      b.y = 0.02 + 0.01 * k;
      b.D_b = 0.012 + 0.004 * k * eps;
      b.area = M_PI / 4 * b.D_b * b.D_b;
      b.u_b = k == 0 ? kNaN : 0.25 + 0.02 * k + 0.01 * m;
      b.u_b_se = k == 0 ? kNaN : 0.01;
      level.bubbles.push_back(b);
    }
    level.tracks = analysis::tracks_of(level.bubbles);
    level.histogram.edges = {0.0, 0.01, 0.02, 0.03};
    level.histogram.counts = {0, 3, 1};
    level.histogram.overflow = m == 6 ? 1 : 0;
    r.bubbles.push_back(level);
  }
  for (int k = 0; k < 2; ++k) {
    const double t = 0.8 + 0.5 * k;
    const std::string v = r.dir + "/voidage_000" + std::to_string(k) + ".vtk";
    analysis::write_vtk_scalar(v, voidage(0.02 + 0.015 * k, t), false);
    r.voidage.push_back({v, t});
    const std::string p = r.dir + "/particles_000" + std::to_string(k) + ".vtk";
    const double d = 0.002 * m;
    write_particles_vtk(p, bed(static_cast<int>(0.04 / d), static_cast<int>(0.05 / d), d, 0.3 * d * k), m, t);
    r.particle_snapshots.push_back({p, t});
  }
  return r;
}

Study study(const fs::path& dir, const std::string& scenario, bool with_branch) {
  Study s;
  s.dir = dir.string();
  for (int m : {1, 3, 6}) s.runs.push_back(run(dir, scenario, m, with_branch));
  return s;
}

std::set<std::string> ids(const std::vector<Plot>& plots) {
  std::set<std::string> out;
  for (const Plot& p : plots) out.insert(p.id);
  return out;
}

void expect_pictures(const fs::path& dir, const std::vector<Plot>& plots) {
  for (const Plot& p : plots) {
    SCOPED_TRACE(p.id);
    EXPECT_FALSE(p.title.empty());
    const std::string png = read_text(dir / p.png), svg = read_text(dir / p.svg);
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(0, 4), "\x89PNG");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_TRUE(fs::is_regular_file(dir / (p.id + ".dat")));
    EXPECT_TRUE(fs::is_regular_file(dir / (p.id + ".gp")));
  }
}

const std::set<std::string> kAllGroupDDry = {
    "defluidization_group_d_dry", "H_L_group_d_dry", "bubble_sizes_group_d_dry", "bubble_cdf_group_d_dry",
    "rise_velocity_group_d_dry",
    "bed_group_d_dry_0",          "bed_group_d_dry_1", "bed_group_d_dry_2",      "voidage_group_d_dry"};

TEST(Plots, DrawsEveryPlotOfASyntheticStudy) {
  const fs::path dir = temp_dir("every");
  const Study s = study(dir / "results", "group_d_dry", true);
  const std::vector<Plot> plots = draw_plots(s, (dir / "plots").string());
  EXPECT_EQ(ids(plots), kAllGroupDDry);
  for (const Plot& p : plots) EXPECT_EQ(p.scenario, "group_d_dry");
  expect_pictures(dir / "plots", plots);
  // The curves the data allows are all there: three m, the fits and Wen-Yu.
  const std::string script = read_text(dir / "plots" / "defluidization_group_d_dry.gp");
  for (const char* key : {"'m = 1'", "'m = 3'", "'m = 6'", "Wen-Yu", "u_mf = "})
    EXPECT_NE(script.find(key), std::string::npos) << key;
  // The distributions the KS bands test: a step curve per m, its seeds and bubbles named.
  const std::string cdf = read_text(dir / "plots" / "bubble_cdf_group_d_dry.gp");
  EXPECT_NE(cdf.find("with steps"), std::string::npos) << cdf;
  EXPECT_NE(cdf.find("'m = 3 (seeds 1: "), std::string::npos) << cdf;
  // The histograms bin by the width the panel's pooled bubbles support, one for every m:
  // at eps_bcl 0.7 the three runs' 12 bubbles, D_b 12, 14.8, 17.6 and 20.4 mm each, give
  // 2 IQR / 12^(1/3) = 2 (18.3 - 14.1) / 2.289 = 3.7 mm, in three boxes side by side.
  const std::string sizes_gp = read_text(dir / "plots" / "bubble_sizes_group_d_dry.gp");
  EXPECT_NE(sizes_gp.find("ε_bcl = 0.7: 3.7 mm bins, 12 bubbles"), std::string::npos) << sizes_gp;
  std::istringstream sizes(read_text(dir / "plots" / "bubble_sizes_group_d_dry.dat"));
  int in_block = 0, counted = 0;
  for (std::string line; std::getline(sizes, line);) {
    if (line.find("# ") == 0) in_block = line.find("m = 1, eps_bcl = 0.7:") != std::string::npos;
    if (!in_block || line.empty() || line[0] == '#') continue;
    double centre = 0.0, n_b = 0.0, width = 0.0;
    std::istringstream(line) >> centre >> n_b >> width;
    EXPECT_NEAR(width, 2.0 * 0.0042 / std::cbrt(12.0) * 1e3 / 3.0, 1e-9) << line;
    counted += static_cast<int>(n_b);
  }
  EXPECT_EQ(counted, 4) << "every bubble of the m = 1 run in a bin";
  // The bed at 2.36 s shows the nearest snapshot, 1.3 s, and says so in the panels and in
  // the title (issue 32); the bed at 0.79 s has its snapshot at 0.8 s and names the paper's time.
  const std::string bed = read_text(dir / "plots" / "bed_group_d_dry_2.gp");
  EXPECT_NE(bed.find("t = 1.3 s"), std::string::npos);
  EXPECT_NE(bed.find("with circles"), std::string::npos);
  for (const Plot& p : plots) {
    if (p.id == "bed_group_d_dry_2")
      EXPECT_NE(p.title.find("the snapshot nearest t = 2.36 s (Fig 3 of the paper): none within 0.05 s"), std::string::npos) << p.title;
    if (p.id == "bed_group_d_dry_0") EXPECT_EQ(p.title.find("none within"), std::string::npos) << p.title;
  }
}

// Issue 32: a branch whose fit failed says so on the plot.
TEST(Plots, ABranchWithoutAFitSaysSo) {
  const fs::path dir = temp_dir("nofit");
  Study s = study(dir / "results", "group_d_dry", true);
  s.runs[1].umf.reset();
  s.runs[1].umf_error = "u_mf fit: no plateau";
  draw_plots(s, (dir / "plots").string());
  const std::string script = read_text(dir / "plots" / "defluidization_group_d_dry.gp");
  EXPECT_NE(script.find("'m = 3, no u_mf fit (the verdict''s note says why)'"), std::string::npos) << script;
  EXPECT_EQ(script.find("'m = 1, no u_mf fit"), std::string::npos) << "m = 1 has its fit";
}

TEST(Plots, StudyWithoutRunsGivesNoPlots) {
  const fs::path dir = temp_dir("empty");
  EXPECT_TRUE(draw_plots(Study{}, (dir / "plots").string()).empty());
}

TEST(Plots, MissingDataDropsPlotsNotTheRest) {
  const fs::path dir = temp_dir("missing");
  Study s = study(dir / "results", "custom_bed", false);
  for (RunAnalysis& r : s.runs) r.bubbles.clear();
  s.runs.erase(s.runs.begin() + 1);  // no m = 3 run
  const std::vector<Plot> plots = draw_plots(s, (dir / "plots").string());
  // No branch: no defluidization plot; no bubbles: no histogram or rise velocity; a
  // scenario without paper instants: one bed picture at the last snapshot.
  EXPECT_EQ(ids(plots), (std::set<std::string>{"H_L_custom_bed", "bed_custom_bed_0", "voidage_custom_bed"}));
  expect_pictures(dir / "plots", plots);
  EXPECT_EQ(read_text(dir / "plots" / "H_L_custom_bed.gp").find("'m = 3'"), std::string::npos);
}

TEST(Plots, ComparisonOverlaysTwoStudies) {
  const fs::path dir = temp_dir("compare");
  const Study a = study(dir / "a", "group_d_dry", true);
  Study b = study(dir / "b", "group_d_dry", true);
  for (RunAnalysis& r : b.runs)
    for (double& h : r.H_L) h *= 1.1;
  const std::vector<Plot> plots = draw_comparison_plots(a, b, "before", "after", (dir / "plots").string());
  EXPECT_EQ(ids(plots), kAllGroupDDry);
  expect_pictures(dir / "plots", plots);
  const std::string script = read_text(dir / "plots" / "H_L_group_d_dry.gp");
  EXPECT_NE(script.find("'before: m = 1'"), std::string::npos);
  EXPECT_NE(script.find("'after: m = 6'"), std::string::npos);
  EXPECT_NE(script.find("dt 2"), std::string::npos);
}

TEST(Plots, GnuplotFailureNamesTheScriptAndQuotesTheLog) {
  const fs::path dir = temp_dir("failure");
  const std::string script = (dir / "broken.gp").string();
  std::ofstream(script) << "set terminal dumb\nplot no_such_function(x)\n";
  try {
    run_gnuplot(script);
    ADD_FAILURE() << "a broken script did not throw";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(script), std::string::npos) << what;
    EXPECT_NE(what.find("undefined function"), std::string::npos) << what;
  }
}

TEST(ParticlesVtk, RoundTripsTheSolverWriter) {
  const fs::path dir = temp_dir("round_trip");
  const Particles p = bed(5, 4, 0.0021, 0.0003);
  const std::string path = (dir / "particles_0001.vtk").string();
  write_particles_vtk(path, p, 3, 1.2345678901234567);
  const ParticleSnapshot s = read_particles_vtk(path);
  EXPECT_EQ(s.time, 1.2345678901234567);
  EXPECT_EQ(s.m, 3);
  ASSERT_EQ(s.x.size(), p.size());
  ASSERT_EQ(s.y.size(), p.size());
  ASSERT_EQ(s.d.size(), p.size());
  ASSERT_EQ(s.half_set.size(), p.size());
  ASSERT_EQ(s.vx.size(), p.size());
  ASSERT_EQ(s.vy.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(s.x[i], p.x[i]);
    EXPECT_EQ(s.y[i], p.y[i]);
    EXPECT_EQ(s.d[i], 2.0 * p.radius[i]);
    EXPECT_EQ(s.vx[i], p.vx[i]);
    EXPECT_EQ(s.vy[i], p.vy[i]);
    EXPECT_EQ(s.half_set[i], p.tag[i]);
  }
}

// Message of the ParameterError reading `text` as a snapshot throws; fails the test if none.
std::string read_error(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  try {
    read_particles_vtk(path.string());
  } catch (const ParameterError& e) {
    return e.what();
  }
  ADD_FAILURE() << "reading " << path << " did not throw";
  return "";
}

TEST(ParticlesVtk, MalformedFilesThrowNamingTheFile) {
  const fs::path dir = temp_dir("malformed");
  const std::string path = (dir / "particles_0002.vtk").string();
  write_particles_vtk(path, bed(3, 2, 0.002, 0.0), 1, 0.5);
  const std::string good = read_text(path);

  const std::string truncated = read_error(path, good.substr(0, good.size() / 2));
  EXPECT_EQ(truncated.rfind(path, 0), 0u) << truncated;

  std::string bad_number = good;
  bad_number.replace(bad_number.find("SCALARS diameter double 1\nLOOKUP_TABLE default\n") + 47, 5, "abcde");
  const std::string number = read_error(path, bad_number);
  EXPECT_EQ(number.rfind(path, 0), 0u) << number;
  EXPECT_NE(number.find("diameter of point 0"), std::string::npos) << number;

  std::string no_velocity = good;
  no_velocity.replace(no_velocity.find("VECTORS velocity"), 16, "VECTORS momentum");
  EXPECT_NE(read_error(path, no_velocity).find("no VECTORS velocity"), std::string::npos);

  const std::string no_half = read_error(path, good.substr(0, good.find("SCALARS half_set")));
  EXPECT_NE(no_half.find("no SCALARS half_set"), std::string::npos) << no_half;

  std::string bad_half = good;
  bad_half.replace(bad_half.rfind("\n1\n"), 3, "\n7\n");
  EXPECT_NE(read_error(path, bad_half).find("neither 0 (lower) nor 1 (upper)"), std::string::npos);

  EXPECT_NE(read_error(path, "not a vtk file\n").find("not a VTK legacy file"), std::string::npos);
  EXPECT_NE(read_error(path, "").find("not a VTK legacy file"), std::string::npos);
  EXPECT_THROW(read_particles_vtk((dir / "absent.vtk").string()), ParameterError);
}

}  // namespace
}  // namespace spa::reports
