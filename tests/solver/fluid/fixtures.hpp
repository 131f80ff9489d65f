#pragma once
// Set-ups shared by the coupled (gas and particle) tests: a DEM box stepping at 0.05 of
// the contact time of its particles, and a gas grid over the same box with a steady inlet.

#include "../dem/fixtures.hpp"
#include "solver/fluid/gas_phase.hpp"

namespace spa::test {

inline DemConfig dem_config(double width, double height, double d, double rho_p) {
  DemConfig c;
  c.width = width;
  c.height = height;
  c.dt = 0.05 * HookeContact(c.material).contact_time(0.5 * sphere_mass(rho_p, d));
  return c;
}

inline GasConfig gas_config(double width, double height, int nx, int ny, double depth, double u0) {
  GasConfig g;
  g.width = width;
  g.height = height;
  g.nx = nx;
  g.ny = ny;
  g.depth = depth;
  g.inlet = {{{0.0, u0}}};
  return g;
}

}  // namespace spa::test
