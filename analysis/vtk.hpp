#pragma once
// 2D scalar fields (voidage ε) in the VTK legacy format, DATASET STRUCTURED_POINTS.
// Source: "VTK File Formats", VTK User's Guide 11th ed. (Kitware 2010), legacy section:
// header line, title, ASCII|BINARY, DATASET, then POINT_DATA n / CELL_DATA n sections
// holding SCALARS, FIELD and other attributes; BINARY data is big-endian.
//
// Geometry: DIMENSIONS Nx Ny 1 counts the points; ORIGIN is the first point, SPACING the
// point spacing (m). POINT_DATA has Nx·Ny values on the points; CELL_DATA has
// (Nx−1)(Ny−1) values on the cells, whose centres start at ORIGIN + SPACING/2. The reader
// returns the field on whichever it is, with x0, y0, dx, dy of those sample locations, so
// sample (i, j) sits at (x0 + i dx, y0 + j dy) either way.
//
// Field names: with none asked for, the first present of "voidage" (this harness),
// "EP_G" (MFiX) and "voidfraction" (CFDEM) is taken, in that order of preference. A
// FIELD array named TIME with one value gives the snapshot time (s), as ParaView writes it.
//
// Supported: SCALARS name type [ncomp] (only ncomp = 1 can be returned) with LOOKUP_TABLE
// default or a named one; FIELD arrays with one component; VECTORS, NORMALS, TENSORS,
// TEXTURE_COORDINATES and LOOKUP_TABLE sections are skipped. Types: float, double,
// (unsigned_)char, (unsigned_)short, (unsigned_)int, (unsigned_)long (8 bytes in BINARY,
// as vtkDataWriter writes vtkTypeInt64) and vtktypeint/uint/float 8–64. Only 2D data
// (Nz = 1) is read; a 3D file is an error, not a silent slice.
//
// Errors are std::runtime_error whose message starts with the file path.
//
// Other formats (VTK XML, unstructured grids) are read through VTK itself: vtk_foreign.hpp.

#include <optional>
#include <string>
#include <vector>

namespace spa::analysis {

enum class Location { points, cells };

struct ScalarField {
  int nx = 0, ny = 0;            // samples along x and y
  double x0 = 0.0, y0 = 0.0;     // position of sample (0, 0), m
  double dx = 1.0, dy = 1.0;     // sample spacing, m
  std::vector<double> values;    // row-major, values[j*nx + i], j upward (VTK's order)
  std::string name;              // array name in the file, e.g. "EP_G"
  std::optional<double> time;    // from a FIELD array TIME, s
  Location location = Location::cells;  // where the samples sat in the file
  bool resampled = false;        // true: interpolated onto this grid from another (vtk_foreign.hpp)

  double at(int i, int j) const { return values[static_cast<std::size_t>(j) * nx + i]; }
  double& at(int i, int j) { return values[static_cast<std::size_t>(j) * nx + i]; }
};

ScalarField read_vtk_scalar(const std::string& path, const std::string& field = "");

// Writes STRUCTURED_POINTS with CELL_DATA or POINT_DATA per f.location, SCALARS f.name
// double, and a FIELD TIME if f.time is set. Goes through path + ".tmp" and a rename so a
// reader polling the directory never sees half a file. Throws std::invalid_argument for an
// inconsistent field (size, name with whitespace) and std::runtime_error on I/O failure.
void write_vtk_scalar(const std::string& path, const ScalarField& f, bool binary);

}  // namespace spa::analysis
