#include "vtk_foreign.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDataSetReader.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkResampleToImage.h>
#include <vtkSmartPointer.h>
#include <vtkXMLGenericDataObjectReader.h>

namespace spa::analysis {

namespace {

const char* const kDefaultNames[] = {"voidage", "EP_G", "voidfraction"};

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw std::runtime_error(path + ": " + what); }

bool is_structured_points(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int k = 0; k < 5 && std::getline(in, line); ++k)
    if (line.rfind("DATASET", 0) == 0) return line.find("STRUCTURED_POINTS") != std::string::npos;
  return false;
}

vtkSmartPointer<vtkDataSet> read_dataset(const std::string& path) {
  // A file VTK cannot read makes its readers log several lines of internals to stderr
  // before the one this code throws; that line says it for the user.
  vtkObject::GlobalWarningDisplayOff();
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".vtk") {
    vtkNew<vtkDataSetReader> r;
    r->SetFileName(path.c_str());
    r->ReadAllScalarsOn();
    r->ReadAllFieldsOn();
    r->Update();
    if (!r->GetOutput()) fail(path, "VTK could not read it as a legacy dataset");
    return r->GetOutput();
  }
  // The generic reader picks the XML reader by the file's own type attribute.
  vtkNew<vtkXMLGenericDataObjectReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkDataSet* d = vtkDataSet::SafeDownCast(r->GetOutputDataObject(0));
  if (!d || d->GetNumberOfPoints() == 0)
    fail(path, "VTK read no dataset from it (a VTK XML .vti, .vtr, .vts, .vtu or .vtp file; a multiblock file is not "
               "read: give one block's file)");
  return d;
}

// The array asked for (or the first default name) on the points or the cells.
vtkDataArray* find_array(vtkDataSet* d, const std::string& path, const std::string& field, Location& where) {
  auto lookup = [&](const char* name) -> vtkDataArray* {
    if (vtkDataArray* a = d->GetCellData()->GetArray(name)) return where = Location::cells, a;
    if (vtkDataArray* a = d->GetPointData()->GetArray(name)) return where = Location::points, a;
    return nullptr;
  };
  if (!field.empty()) {
    if (vtkDataArray* a = lookup(field.c_str())) return a;
    fail(path, "no array '" + field + "' on its points or cells");
  }
  for (const char* name : kDefaultNames)
    if (vtkDataArray* a = lookup(name)) return a;
  fail(path, "no voidage array (voidage, EP_G or voidfraction); name one with --field");
}

std::optional<double> time_of(vtkDataSet* d) {
  vtkDataArray* t = d->GetFieldData() ? d->GetFieldData()->GetArray("TIME") : nullptr;
  if (!t || t->GetNumberOfTuples() != 1) return std::nullopt;
  return t->GetTuple1(0);
}

// A 2D image's samples as they are: point or cell values with their positions.
ScalarField from_image(vtkImageData* img, vtkDataArray* a, Location where, const std::string& path) {
  int dims[3];
  double origin[3], spacing[3];
  img->GetDimensions(dims);
  img->GetOrigin(origin);
  img->GetSpacing(spacing);
  if (dims[2] != 1) fail(path, "is 3D (" + std::to_string(dims[2]) + " points along z): only 2D fields are read");
  ScalarField f;
  const bool cells = where == Location::cells;
  f.nx = cells ? dims[0] - 1 : dims[0];
  f.ny = cells ? dims[1] - 1 : dims[1];
  f.dx = spacing[0];
  f.dy = spacing[1];
  f.x0 = origin[0] + (cells ? 0.5 * spacing[0] : 0.0);
  f.y0 = origin[1] + (cells ? 0.5 * spacing[1] : 0.0);
  f.location = where;
  if (a->GetNumberOfComponents() != 1) fail(path, std::string("array '") + a->GetName() + "' has several components");
  f.values.resize(static_cast<std::size_t>(f.nx) * f.ny);
  for (std::size_t k = 0; k < f.values.size(); ++k) f.values[k] = a->GetTuple1(static_cast<vtkIdType>(k));
  return f;
}

// The cell size a resampling keeps: the finest rectilinear spacing, else sqrt(area / cells).
double natural_cell_size(vtkDataSet* d) {
  if (auto* g = vtkRectilinearGrid::SafeDownCast(d)) {
    double h = INFINITY;
    for (vtkDataArray* c : {g->GetXCoordinates(), g->GetYCoordinates()})
      for (vtkIdType k = 1; k < c->GetNumberOfTuples(); ++k) h = std::min(h, std::abs(c->GetTuple1(k) - c->GetTuple1(k - 1)));
    return h;
  }
  double b[6];
  d->GetBounds(b);
  return std::sqrt((b[1] - b[0]) * (b[3] - b[2]) / static_cast<double>(std::max<vtkIdType>(1, d->GetNumberOfCells())));
}

}  // namespace

bool foreign_vtk_available() { return true; }

ScalarField read_any_vtk(const std::string& path, const std::string& field, double cell_size) {
  if (std::filesystem::path(path).extension() == ".vtk" && is_structured_points(path)) return read_vtk_scalar(path, field);
  if (!std::filesystem::exists(path)) fail(path, "cannot be opened");
  vtkSmartPointer<vtkDataSet> d = read_dataset(path);
  Location where = Location::cells;
  vtkDataArray* a = find_array(d, path, field, where);
  ScalarField f;
  if (auto* img = vtkImageData::SafeDownCast(d)) {
    f = from_image(img, a, where, path);
  } else {
    double b[6];
    d->GetBounds(b);
    if (b[5] - b[4] > 1e-12 * std::max(b[1] - b[0], b[3] - b[2])) fail(path, "is 3D: only 2D fields are read");
    const double h = cell_size > 0.0 ? cell_size : natural_cell_size(d);
    if (!(h > 0.0) || !std::isfinite(h)) fail(path, "has no extent to resample onto a grid");
    // Grid points at cell centres of an h-grid over the bounds: the field sampled where
    // the analysis puts its cells.
    const int nx = std::max(1, static_cast<int>(std::lround((b[1] - b[0]) / h)));
    const int ny = std::max(1, static_cast<int>(std::lround((b[3] - b[2]) / h)));
    const double dx = (b[1] - b[0]) / nx, dy = (b[3] - b[2]) / ny;
    vtkNew<vtkResampleToImage> resample;
    resample->SetInputDataObject(d);
    resample->UseInputBoundsOff();
    resample->SetSamplingBounds(b[0] + 0.5 * dx, b[1] - 0.5 * dx, b[2] + 0.5 * dy, b[3] - 0.5 * dy, b[4], b[4]);
    resample->SetSamplingDimensions(nx, ny, 1);
    resample->Update();
    vtkImageData* grid = resample->GetOutput();
    vtkDataArray* r = grid->GetPointData()->GetArray(a->GetName());
    if (!r) fail(path, std::string("resampling lost the array '") + a->GetName() + "'");
    f = from_image(grid, r, Location::points, path);
    f.location = Location::cells;  // the samples are the centres of the grid's cells
    f.resampled = true;
  }
  f.name = a->GetName();
  f.time = time_of(d);
  for (double v : f.values)
    if (std::isnan(v)) fail(path, "has NaN in '" + f.name + "'");
  return f;
}

}  // namespace spa::analysis
