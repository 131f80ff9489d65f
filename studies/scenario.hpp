#pragma once
// From a scenario's settings and a magnification to the solver's set-up: the one place
// where a scenario file becomes particle, gas and coupling configurations. The SPA layer
// (solver/spa/scaling.hpp) does the scaling; this only reads and routes values.

#include <span>

#include "defluidization.hpp"
#include "settings.hpp"
#include "solver/bed.hpp"
#include "solver/coupling/cfd_dem.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::studies {

// The scenario schema (studies/scenarios/*.ini): the scenario's own keys, and the laws'
// parameters ([contact], the gas's rho_f and mu_f, [cohesion]) as the laws declare them
// (solver's kContactParams, kGasParams, each cohesion law's kParams), defaults included.
std::span<const KeyDecl> scenario_schema();

struct RunSetup {
  SpaScaling spa;
  BedSpec bed;         // representative particles: n/m², d' = m d
  DemConfig dem;       // k' = m³ k (spa mode), cohesion through the layer, dt = dt_over_tc · t_c of the original pair
  GasConfig gas;       // depth d', cells gas.cell_size, or gas.cell_over_d · d'
  CouplingConfig coupling;
  double t_end = 0.0;  // s; with a stepped defluidization, its limit (the run ends with the last hold)
  std::optional<SteppedProtocol> stepped;  // defluidization.protocol = stepped
  int analysis_nx = 1, analysis_ny = 1;  // the voidage snapshots' grid (analysis.cell_size or cell_over_d)
};

// Throws ParameterError when the settings do not validate, a model name is unknown, or a
// physical grid cannot hold the footprint of the largest d' that shares it (that of
// max(m, largest_m), largest_m being the top of the study's magnifications).
RunSetup make_run_setup(const Settings& s, const SpaScaling& spa, std::uint64_t seed,
                        int largest_m = kPaperMagnifications.back());

// Throws ParameterError when the coupling's bandwidth (coupling.bandwidth; 0: the gas cell)
// is too narrow for the largest d' of the ladder (max(m, largest_m)): a lone representative
// would see more than kMaxSelfSolid of its own solid (solver/coupling/diffusion_filter.hpp).
// Apart from make_run_setup because it guards new runs only: a run recorded before the
// bandwidth existed (b = 0 on 7 d cells at m = 6) is still described by its inputs.
void check_coupling_bandwidth(const Settings& s, const RunSetup& r, int largest_m = kPaperMagnifications.back());

// "t:u0, t:u0, ..." (s:m/s) into an inlet table; errors name the key's origin.
InletTable parse_inlet(const std::string& text, const std::string& origin);

}  // namespace spa::studies
