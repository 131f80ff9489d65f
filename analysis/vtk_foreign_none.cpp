// vtk_foreign.hpp in a build without VTK (SPA_WITH_VTK off): legacy STRUCTURED_POINTS only.
#include <filesystem>
#include <stdexcept>

#include "vtk_foreign.hpp"

namespace spa::analysis {

bool foreign_vtk_available() { return false; }

ScalarField read_any_vtk(const std::string& path, const std::string& field, double /*cell_size*/) {
  if (std::filesystem::path(path).extension() != ".vtk")
    throw std::runtime_error(path + ": only legacy .vtk STRUCTURED_POINTS is read by this build; configure with "
                                    "-DSPA_WITH_VTK=ON (Debian's libvtk9-dev) for VTK XML and unstructured files");
  return read_vtk_scalar(path, field);
}

}  // namespace spa::analysis
