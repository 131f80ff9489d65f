#pragma once
// The mesh effect beside the SPA effect, as the paper shows it (Fig 4's broken line: the
// original bed on a finer fluid mesh): how much the original bed (m = 1) moves when only
// its gas mesh is refined, next to how much SPA moves it at m = 3 and 6 on the common mesh.
// An SPA error no larger than the mesh effect is below what the common mesh resolves.
//
// Two results folders: the study (e.g. the nightly) and a mesh study of it (the `mesh-fine`
// preset: the same scenarios at m = 1 on finer gas cells). Per scenario that both ran at
// m = 1, for u_mf (fit) and H_L(t), over the seeds both hold:
//   mesh effect = fine − common at m = 1 (u_mf: relative error; H_L: mean relative error)
//   SPA effect  = the study's "u_mf error vs m=1" / "H_L error vs m=1" at m = 3 and 6
// with the same estimators as the verdicts (analysis/metrics.hpp).

#include <string>
#include <vector>

#include "analysis/study.hpp"
#include "findings.hpp"

namespace spa::reports {

struct MeshEffect {
  std::string scenario, quantity;   // "u_mf" or "H_L"
  int cells_common = 0, cells_fine = 0;  // gas cells across at m = 1
  SeedMean mesh;                     // -, over the seeds both folders ran at m = 1
  SeedMean spa_m3, spa_m6;           // -, over the study's seeds
};

// Throws spa::ParameterError when the mesh study shares no scenario at m = 1 with the
// study, or ran one on the study's own mesh (then it measures no mesh effect).
std::vector<MeshEffect> mesh_effects(const analysis::Study& study, const analysis::Study& mesh_study);

// The report's section: a table and what to read from it.
std::string mesh_effect_html(const analysis::Study& mesh_study, const std::vector<MeshEffect>& rows);

}  // namespace spa::reports
