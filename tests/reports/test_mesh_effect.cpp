// The mesh effect beside the SPA effect (reports/mesh_effect.hpp) on constructed studies with
// known answers: the original bed on twice finer gas cells fluidizes 10% lower and its H_L
// reads 10% higher, while SPA errs by +10% / +20% (u_mf) and 20% (H_L); the same mesh twice,
// or a mesh study of other scenarios, is an error rather than a table of zeros.

#include <gtest/gtest.h>

#include <string>

#include "reports/mesh_effect.hpp"
#include "solver/params.hpp"
#include "studies/scenario.hpp"
#include "studies/settings.hpp"

namespace spa::reports {
namespace {

using analysis::RunAnalysis, analysis::Study;

// The nightly Group D bed's inputs on gas cells of `cell` (7 mm: 20 across, 3.5 mm: 40).
std::string inputs(double cell) {
  studies::Settings s(studies::scenario_schema());
  s.load_file(SPA_SOURCE_DIR "/studies/scenarios/group_d_dry.ini");
  s.set("bed.width=0.14");
  s.set("gas.cell_size=" + std::to_string(cell));
  return s.write();
}

RunAnalysis run(int m, int seed, double u_mf, double H_L, double cell = 0.007) {
  RunAnalysis r;
  r.id = {"group_d_dry", m, SpaMode::spa, RotationFrom::original, static_cast<std::uint64_t>(seed)};
  r.scenario = "group_d_dry";
  r.m = m;
  r.seed = seed;
  r.inputs = inputs(cell);
  r.defluidization = {{0.0, 0.1, 1.0}};
  r.umf = analysis::UmfFit{.u_mf = u_mf};
  r.t = {0.0, 1.0, 2.0};
  r.H_L = {H_L, H_L, H_L};
  return r;
}

Study study_of(std::vector<RunAnalysis> runs, const std::string& dir) {
  Study st;
  st.dir = dir;
  st.runs = std::move(runs);
  return st;
}

TEST(MeshEffect, TheOriginalBedOnAFinerMeshBesideSpaOnTheCommonOne) {
  const Study common = study_of({run(1, 1, 0.70, 0.10), run(3, 1, 0.77, 0.12), run(6, 1, 0.84, 0.12)}, "nightly");
  const Study fine = study_of({run(1, 1, 0.63, 0.11, 0.0035)}, "mesh_fine");
  const std::vector<MeshEffect> rows = mesh_effects(common, fine);
  ASSERT_EQ(rows.size(), 2u);
  const MeshEffect &u = rows[0], &h = rows[1];
  EXPECT_EQ(u.quantity, "u_mf");
  EXPECT_EQ(u.cells_common, 20);
  EXPECT_EQ(u.cells_fine, 40);
  EXPECT_NEAR(u.mesh.mean, -0.10, 1e-12);
  EXPECT_NEAR(u.spa_m3.mean, 0.10, 1e-12);
  EXPECT_NEAR(u.spa_m6.mean, 0.20, 1e-12);
  EXPECT_EQ(h.quantity, "H_L");
  EXPECT_NEAR(h.mesh.mean, 0.10, 1e-12);
  EXPECT_NEAR(h.spa_m3.mean, 0.20, 1e-12);
  const std::string html = mesh_effect_html(fine, rows);
  EXPECT_NE(html.find("<td>group_d_dry</td><td>u_mf</td><td>20 → 40</td><td>-10.0%</td><td>+10.0%</td><td>+20.0%</td>"),
            std::string::npos) << html;
}

TEST(MeshEffect, TheSameMeshOrOtherScenariosAreAnError) {
  const Study common = study_of({run(1, 1, 0.70, 0.10), run(3, 1, 0.77, 0.12)}, "nightly");
  try {
    mesh_effects(common, study_of({run(1, 1, 0.71, 0.10)}, "again"));
    ADD_FAILURE() << "the same mesh measures no mesh effect";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("again ran group_d_dry on the mesh of nightly (20 gas cells across)"),
              std::string::npos) << e.what();
  }
  Study other = study_of({run(1, 2, 0.63, 0.11, 0.0035)}, "seed_2_only");
  EXPECT_THROW(mesh_effects(common, other), ParameterError) << "no seed in common";
}

}  // namespace
}  // namespace spa::reports
