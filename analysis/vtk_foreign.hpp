#pragma once
// Voidage fields from other solvers, read by VTK itself (Debian's libvtk9-dev; built when
// SPA_WITH_VTK is on, the default): VTK XML image (.vti), rectilinear (.vtr), structured
// (.vts), unstructured (.vtu) and poly data (.vtp) files, and legacy .vtk files of any
// dataset (MFiX writes .vtu or legacy UNSTRUCTURED_GRID; CFDEM's foamToVTK, unstructured
// cells). Legacy STRUCTURED_POINTS still goes through analysis/vtk.hpp, with its messages.
//
// A 2D uniform image (.vti, or a rectilinear grid of even spacing) is taken as it is, on its
// points or cells as the file has it. Anything else is resampled onto a uniform grid over
// its bounds (vtkResampleToImage: each grid point takes the value of the cell it falls in,
// interpolated for point data), of cell size `cell_size` (m) or, when that is 0, the
// smallest spacing of a rectilinear grid or sqrt(area / cells) of any other; the returned
// field's `resampled` says so, and its dx is the size used. The field names and TIME are
// those of vtk.hpp. Errors are std::runtime_error whose message starts with the file path.

#include <string>

#include "analysis/vtk.hpp"

namespace spa::analysis {

// Whether this build can read more than legacy STRUCTURED_POINTS.
bool foreign_vtk_available();

// Any VTK file a voidage field may come in; without VTK in the build, legacy
// STRUCTURED_POINTS only (and a message naming the option for anything else).
ScalarField read_any_vtk(const std::string& path, const std::string& field = "", double cell_size = 0.0);

}  // namespace spa::analysis
