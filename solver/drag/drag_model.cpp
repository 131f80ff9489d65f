#include "drag_model.hpp"

#include <array>
#include "../params.hpp"
#include "../registry.hpp"
#include "di_felice.hpp"
#include "ergun_wen_yu.hpp"

namespace spa::drag {
namespace {

// constexpr, so the table is constant-initialised: no static-initialisation order to
// worry about when another translation unit's static looks a law up.
constexpr std::array kModels{
    DragModel{"ergun_wen_yu", "Ergun below eps = 0.8, Wen & Yu above (the default)",
              "Ergun 1952 Chem. Eng. Prog. 48:89; Wen & Yu 1966 Chem. Eng. Prog. Symp. Ser. 62:100; "
              "switch at eps = 0.8 as in Tsuji, Kawaguchi & Tanaka 1993 Powder Technol. 77:79",
              &ErgunWenYu::beta},
    DragModel{"di_felice", "Di Felice voidage function, one law over the whole eps range",
              "Di Felice 1994 Int. J. Multiphase Flow 20:153", &DiFelice::beta},
};

}  // namespace

void validate(const DragInput& in) {
  require_in("eps (local voidage)", in.eps, "", open_closed(0.0, 1.0));
  require_in("d_p (particle diameter)", in.d_p, "m", positive());
  require_in("mu_f (gas viscosity)", in.mu_f, "Pa s", positive());
  require_in("rho_f (gas density)", in.rho_f, "kg/m^3", positive());
  require_in("slip (|u - v|)", in.slip, "m/s", non_negative());
}

std::span<const DragModel> drag_models() { return kModels; }

const DragModel& find_drag_model(std::string_view name) { return find_by_name(kModels, name, "drag"); }

double relaxation_time(const DragModel& law, double eps, double d_p, double rho_p, double mu_f, double rho_f) {
  const DragInput in{.eps = eps, .d_p = d_p, .mu_f = mu_f, .rho_f = rho_f, .slip = 0.0};
  validate(in);
  // At eps = 1 there is no solid to relax: (1 − ε)/β is 0/0 for laws whose β carries (1 − ε).
  require_in("eps (bed voidage)", eps, "", Interval{0.0, 1.0, false, false});
  require_in("rho_p (particle density)", rho_p, "kg/m^3", positive());
  return rho_p * (1.0 - eps) / law.beta(in);
}

double static_bed_gradient(const DragModel& law, double eps, double d_p, double mu_f, double rho_f, double u0) {
  const DragInput in{.eps = eps, .d_p = d_p, .mu_f = mu_f, .rho_f = rho_f, .slip = u0 / eps};
  validate(in);
  return law.beta(in) * in.slip / eps;
}

}  // namespace spa::drag
