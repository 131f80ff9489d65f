#include "cohesion_model.hpp"

#include <array>

#include "../registry.hpp"
#include "liquid_bridge_mikami.hpp"
#include "van_der_waals.hpp"

namespace spa::cohesion {

namespace {

class NoCohesion final : public BatchedLaw<NoCohesion> {
 public:
  explicit NoCohesion(const CohesionParams&) {}
  double force(double, double) const final { return 0.0; }
  double range(double) const override { return 0.0; }
  double contact_force_per_radius() const override { return 0.0; }
};

CohesionParams same(const CohesionParams& p) { return p; }

template <class Law>
std::unique_ptr<CohesionLaw> make(const CohesionParams& p) {
  return std::make_unique<Law>(p);
}

const std::array<CohesionModel, 3> kModels{{
    {"none", "dry particles: no cohesion", "-", false, {}, &make<NoCohesion>, &same},
    {"liquid_bridge_mikami", "pendular liquid bridge, forms at contact, ruptures at h_c",
     "Mikami, Kamiya & Horio 1998, Chem. Eng. Sci. 53:1927; rupture: Lian et al. 1993", true,
     LiquidBridgeMikami::kParams, &make<LiquidBridgeMikami>, &LiquidBridgeMikami::wall_params},
    {"van_der_waals", "Hamaker sphere-sphere attraction with a gap floor and cut-off",
     "Hamaker 1937, Physica 4:1058", false, VanDerWaals::kParams, &make<VanDerWaals>, &VanDerWaals::wall_params},
}};

}  // namespace

std::span<const CohesionModel> cohesion_models() { return kModels; }

const CohesionModel& find_cohesion_model(std::string_view name) { return find_by_name(kModels, name, "cohesion"); }

}  // namespace spa::cohesion
