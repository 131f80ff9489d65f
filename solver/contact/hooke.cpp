#include "hooke.hpp"

#include "../params.hpp"

namespace spa {

void ContactMaterial::validate() const { require_params(*this, kContactParams); }

HookeContact::HookeContact(const ContactMaterial& m)
    : k_n(m.k_n), k_t(m.kt_over_kn * m.k_n), mu(m.mu), zeta(damping_ratio(m.e)) {}

}  // namespace spa
