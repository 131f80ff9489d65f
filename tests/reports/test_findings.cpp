// The u_mf findings table (reports/findings.hpp) on a constructed study with known
// answers: SPA errors of +8, +10 and +12% over three seeds give +10.0% ± 5.0% (Student t,
// 2 degrees of freedom: 4.30 · 0.02 / √3), the seeds' spread, the packing, W/d' and the
// gas cells the recorded inputs set up, tau/t_g' from the drag law; a scenario without a defluidization branch has no row.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "reports/findings.hpp"
#include "reports/verdicts.hpp"
#include "studies/settings.hpp"
#include "studies/scenario.hpp"

namespace spa::reports {
namespace {

using analysis::RunAnalysis, analysis::Study;

std::string nightly_inputs(const std::string& scenario) {
  studies::Settings s(studies::scenario_schema());
  s.load_file(SPA_SOURCE_DIR "/studies/scenarios/" + scenario + ".ini");
  s.set("bed.width=0.14");
  return s.write();
}

RunAnalysis run(const std::string& scenario, int m, int seed, double umf_fit, double umf_weight) {
  RunAnalysis r;
  r.id = {scenario, m, SpaMode::spa, RotationFrom::original, static_cast<std::uint64_t>(seed)};
  r.scenario = scenario;
  r.m = m;
  r.seed = seed;
  r.d = 1e-3;
  r.rho_p = 2500.0;
  r.mu_f = 1.75e-5;
  r.rho_f = 1.15;
  r.bed_width = 0.14;
  r.inputs = nightly_inputs(scenario);
  r.defluidization = {{0.0, 0.1, 1.0}};
  r.umf = analysis::UmfFit{.u_mf = umf_fit};
  r.umf_weight_line = analysis::UmfFit{.u_mf = umf_weight};
  r.packing.voidage = m == 1 ? 0.445 : 0.451;
  r.eps_mf = 0.44;
  return r;
}

TEST(Findings, TheUmfTableHasTheSpaErrorWithItsIntervalOverTheSeeds) {
  Study st;
  st.dir = "constructed";
  st.record.preset = "nightly";
  // Fit: errors +8, +10, +12%; weight line: +9, +10, +11% on other m = 1 values.
  const double u1[] = {0.70, 0.72, 0.68}, err[] = {0.08, 0.10, 0.12};
  const double w1[] = {0.70, 0.71, 0.69}, err_w[] = {0.09, 0.10, 0.11};
  for (int k = 0; k < 3; ++k) {
    st.runs.push_back(run("group_d_dry", 1, k + 1, u1[k], w1[k]));
    st.runs.push_back(run("group_d_dry", 3, k + 1, u1[k] * (1.0 + err[k]), w1[k] * (1.0 + err_w[k])));
  }
  RunAnalysis homogeneous = run("group_a_homogeneous", 1, 1, 0.0, 0.0);
  homogeneous.defluidization.clear();
  homogeneous.umf.reset();
  st.runs.push_back(homogeneous);

  const std::vector<UmfFinding> rows = umf_findings(st);
  ASSERT_EQ(rows.size(), 2u) << "group_d_dry at m = 1 and 3; no row without a branch";
  const UmfFinding &m1 = rows[0], &m3 = rows[1];
  EXPECT_EQ(m1.m, 1);
  EXPECT_EQ(m3.m, 3);
  EXPECT_EQ(m3.seeds, 3);
  EXPECT_NEAR(m3.error_fit.mean, 0.10, 1e-12);
  EXPECT_NEAR(m3.error_fit.sd, 0.02, 1e-12);
  EXPECT_NEAR(m3.error_fit.half95, t_quantile_975(2) * 0.02 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t_quantile_975(2), 4.3027, 1e-3);
  EXPECT_NEAR(m3.error_weight.mean, 0.10, 1e-12);
  EXPECT_NEAR(m3.error_weight.half95, t_quantile_975(2) * 0.01 / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(std::isnan(m1.error_fit.mean)) << "no error of m = 1 against itself";
  EXPECT_NEAR(m1.umf_fit.sd, 0.02, 1e-12);
  EXPECT_NEAR(m1.umf_weight.sd, 0.01, 1e-12);
  EXPECT_NEAR(m3.W_over_d, 140.0 / 3.0, 1e-9);
  EXPECT_EQ(m1.gas_cells, 20) << "0.14 m in the scenario's 7 mm cells";
  EXPECT_EQ(m3.gas_cells, 20) << "the same mesh at every m";
  EXPECT_NEAR(m3.eps_0.mean, 0.451, 1e-12);
  // Ergun at zero slip: rho_p eps d² / (150 (1 − eps) μ_f) = 0.78238 s at eps_0 = 0.451, over
  // sqrt(d'/g) = 17.487 ms at m = 3; at m = 1 (eps_0 = 0.445), 0.76362 s over 10.096 ms.
  EXPECT_NEAR(m3.tau_over_tg.mean, 44.739, 1e-3);
  EXPECT_NEAR(m1.tau_over_tg.mean, 75.633, 1e-3);

  const std::string md = umf_findings_markdown(st, rows);
  for (const char* piece : {"| group_d_dry | 3 | 3 | 47 | 20 | 0.7699 ± 0.04813 | +10.0 ± 5.0% | ",
                            " | +10.0 ± 2.5% | ",
                            "| group_d_dry | 1 | 3 | 140 | 20 | 0.7 ± 0.04969 | - | ",
                            " | 0.02 / 0.01 | n/a | n/a | 0.4450",
                            "| n/a | n/a | 0.4510 ± 0.0000 | 0.440 ± 0.000 | n/a | 44.74 ± 0.00 |"})
    EXPECT_NE(md.find(piece), std::string::npos) << piece << "\n" << md;
}

// A linear branch dP = min(plateau, a (u0 + u_c)) from 2 u_mf down to 0, binned as the fit saw it.
std::vector<analysis::UmfSample> linear_branch(double a, double u_c, double plateau) {
  const double u_mf = plateau / a - u_c;
  std::vector<analysis::UmfSample> b;
  for (int i = 50; i >= 0; --i) {
    const double u0 = 2.0 * u_mf * i / 50.0;
    b.push_back({50.0 - i, u0, std::min(plateau, a * (u0 + u_c))});
  }
  return b;
}

TEST(Findings, TheStaticBedsLineWhereTheDragIsViscousOnly) {
  Study st;
  // Group A (d = 0.1 mm, rho_p = 800): Ergun's inertial term is 0.05% of β at u_mf = 4 mm/s.
  RunAnalysis a = run("group_a_bubbling", 1, 1, 62.0 / 14000.0 - 3e-4, 0.0);
  a.d = 1e-4;
  a.rho_p = 800.0;
  a.defluidization = linear_branch(14000.0, 3e-4, 62.0);
  // Group D (d = 1 mm) at u_mf = 0.7 m/s: 97%. The same straight branch gets no line.
  RunAnalysis d = run("group_d_dry", 1, 1, 0.7, 0.0);
  d.defluidization = linear_branch(7800.0 / 0.7, 0.0, 7800.0);
  st.runs = {a, d};
  const std::vector<UmfFinding> rows = umf_findings(st);
  ASSERT_EQ(rows.size(), 2u);
  const UmfFinding& ga = rows[0].scenario == "group_a_bubbling" ? rows[0] : rows[1];
  const UmfFinding& gd = rows[0].scenario == "group_a_bubbling" ? rows[1] : rows[0];
  EXPECT_NEAR(ga.static_slope.mean, 14000.0, 1e-6);
  EXPECT_NEAR(ga.static_intercept.mean, 4.2, 1e-9);
  EXPECT_TRUE(std::isnan(gd.static_slope.mean)) << gd.static_slope.mean;
  EXPECT_TRUE(std::isnan(gd.static_intercept.mean));
}

TEST(Findings, OneSeedHasNoInterval) {
  const SeedMean one = seed_mean({0.1});
  EXPECT_EQ(one.mean, 0.1);
  EXPECT_TRUE(std::isnan(one.half95));
  const SeedMean none = seed_mean({std::nan(""), std::nan("")});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

}  // namespace
}  // namespace spa::reports
