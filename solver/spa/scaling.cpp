#include "scaling.hpp"

#include <sstream>

#include "../params.hpp"
#include "../registry.hpp"

namespace spa {

std::string_view mode_name(SpaMode mode) {
  for (const SpaModeRow& row : kSpaModes)
    if (row.mode == mode) return row.name;
  return "?";
}

void SpaScaling::validate() const { require_in("m (SPA magnification)", m, "", Interval{1.0, 1000.0, true, true}); }

ContactMaterial SpaScaling::contact(const ContactMaterial& original) const {
  ContactMaterial c = original;
  c.k_n *= force_factor();
  return c;
}

BridgeGap parse_bridge_gap(std::string_view name, const std::string& origin) {
  try {
    return find_by_name(kBridgeGaps, name, "bridge gap").gap;
  } catch (const ParameterError& e) {
    throw ParameterError(origin + ": " + e.what());
  }
}

BridgeStress parse_bridge_stress(std::string_view name, const std::string& origin) {
  try {
    return find_by_name(kBridgeStress, name, "bridge stress rule").rule;
  } catch (const ParameterError& e) {
    throw ParameterError(origin + ": " + e.what());
  }
}

CohesionConfig SpaScaling::cohesion(const std::string& model, const cohesion::CohesionParams& params,
                                    BridgeGap gap, BridgeStress walls, BridgeStress pairs) const {
  const double gap_ratio = gap == BridgeGap::scaled ? law_diameter(1.0) : 1.0;
  const auto factor = [&](BridgeStress rule) {
    return mode == SpaMode::spa && rule == BridgeStress::m2 ? force_factor() / m : force_factor();
  };
  return {.model = model, .params = params, .radius_ratio = law_diameter(1.0), .force_factor = factor(pairs),
          .wall_force_factor = factor(walls), .gap_ratio = gap_ratio};
}

ParticleSpec SpaScaling::particle(double x, double y, double d, double rho_p) const {
  const double d_rep = m * d;
  return {.x = x, .y = y, .d = d_rep, .mass = sphere_mass(rho_p, d_rep), .lever = rotation_ratio() * 0.5 * d_rep};
}

std::string SpaScaling::describe() const {
  std::ostringstream s;
  s << mode_name(mode) << " m=" << m
    << " rotation=" << (rotation == RotationFrom::original ? "original" : "representative");
  return s.str();
}

}  // namespace spa
