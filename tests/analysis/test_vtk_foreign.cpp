// Fields from other solvers' formats, written here by VTK's own writers: one known moving
// bubble as a legacy STRUCTURED_POINTS file (the reference), a VTK XML image (.vti), a
// rectilinear grid with finer rows through the bubble's path (.vtr) and an unstructured
// grid of quads (.vtu, as MFiX writes). `bubbles` must give the same D_b and u_b from each.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkRectilinearGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLRectilinearGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "analysis/bubbles.hpp"
#include "analysis/vtk.hpp"
#include "analysis/vtk_foreign.hpp"
#include "tests/scratch.hpp"

namespace spa::analysis {
namespace {

namespace fs = std::filesystem;

constexpr double kW = 0.1, kH = 0.2, kD = 0.012, kDt = 0.02;  // m, m, m, s
constexpr double kSpeed = 0.075;                                // m/s: 1.5 mm a snapshot

double bubble_y(int s) { return 0.09 + kSpeed * kDt * s; }

// ε of the cell [x0, x1] x [y0, y1]: the bed's 0.4 plus 0.6 times the part the bubble covers.
double cell_eps(double x0, double x1, double y0, double y1, int s) {
  int in = 0;
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      const double x = x0 + (a + 0.5) / 8 * (x1 - x0), y = y0 + (b + 0.5) / 8 * (y1 - y0);
      in += std::hypot(x - 0.05, y - bubble_y(s)) < 0.5 * kD;
    }
  return 0.4 + 0.6 * in / 64.0;
}

vtkNew<vtkDoubleArray> voidage_array(vtkIdType n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName("voidage");
  a->SetNumberOfTuples(n);
  return a;
}

void add_time(vtkDataObject* d, int s) {
  vtkNew<vtkDoubleArray> t;
  t->SetName("TIME");
  t->InsertNextValue(s * kDt);
  d->GetFieldData()->AddArray(t);
}

// Writes `d` with VTK's XML writer W to path; returns path.
template <class W>
std::string write_with(vtkDataObject* d, const std::string& path) {
  vtkNew<W> w;
  w->SetFileName(path.c_str());
  w->SetInputData(d);
  EXPECT_EQ(w->Write(), 1) << path;
  return path;
}

std::vector<double> coords(double length, const std::function<double(double)>& step) {
  std::vector<double> c{0.0};
  while (c.back() < length - 1e-12) c.push_back(std::min(length, c.back() + step(c.back())));
  return c;
}

std::string write_legacy(const fs::path& dir, int s) {
  ScalarField f;
  f.nx = 100, f.ny = 200, f.dx = f.dy = 0.001, f.x0 = f.y0 = 0.0005, f.name = "voidage", f.time = s * kDt;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) f.values.push_back(cell_eps(i * 1e-3, (i + 1) * 1e-3, j * 1e-3, (j + 1) * 1e-3, s));
  const std::string path = (dir / ("legacy_" + std::to_string(s) + ".vtk")).string();
  write_vtk_scalar(path, f, true);
  return path;
}

std::string write_vti(const fs::path& dir, int s) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(101, 201, 1);
  img->SetSpacing(0.001, 0.001, 1.0);
  img->SetOrigin(0.0, 0.0, 0.0);
  auto a = voidage_array(100 * 200);
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 100; ++i) a->SetValue(j * 100 + i, cell_eps(i * 1e-3, (i + 1) * 1e-3, j * 1e-3, (j + 1) * 1e-3, s));
  img->GetCellData()->AddArray(a);
  add_time(img, s);
  return write_with<vtkXMLImageDataWriter>(img, (dir / ("image_" + std::to_string(s) + ".vti")).string());
}

// Rows of 0.5 mm through the bubble's path, 1 mm elsewhere; columns of 1 mm.
std::string write_vtr(const fs::path& dir, int s) {
  const std::vector<double> xs = coords(kW, [](double) { return 0.001; });
  const std::vector<double> ys = coords(kH, [](double y) { return y >= 0.07 && y < 0.13 ? 0.0005 : 0.001; });
  vtkNew<vtkRectilinearGrid> g;
  g->SetDimensions(static_cast<int>(xs.size()), static_cast<int>(ys.size()), 1);
  vtkNew<vtkDoubleArray> cx, cy, cz;
  for (double x : xs) cx->InsertNextValue(x);
  for (double y : ys) cy->InsertNextValue(y);
  cz->InsertNextValue(0.0);
  g->SetXCoordinates(cx);
  g->SetYCoordinates(cy);
  g->SetZCoordinates(cz);
  const auto nx = static_cast<vtkIdType>(xs.size() - 1), ny = static_cast<vtkIdType>(ys.size() - 1);
  auto a = voidage_array(nx * ny);
  for (vtkIdType j = 0; j < ny; ++j)
    for (vtkIdType i = 0; i < nx; ++i)
      a->SetValue(j * nx + i, cell_eps(xs[static_cast<std::size_t>(i)], xs[static_cast<std::size_t>(i) + 1],
                                       ys[static_cast<std::size_t>(j)], ys[static_cast<std::size_t>(j) + 1], s));
  g->GetCellData()->AddArray(a);
  add_time(g, s);
  return write_with<vtkXMLRectilinearGridWriter>(g, (dir / ("rectilinear_" + std::to_string(s) + ".vtr")).string());
}

std::string write_vtu(const fs::path& dir, int s) {
  vtkNew<vtkPoints> pts;
  for (int j = 0; j <= 200; ++j)
    for (int i = 0; i <= 100; ++i) pts->InsertNextPoint(i * 1e-3, j * 1e-3, 0.0);
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  auto a = voidage_array(100 * 200);
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 100; ++i) {
      const vtkIdType p = j * 101 + i, quad[4] = {p, p + 1, p + 102, p + 101};
      g->InsertNextCell(VTK_QUAD, 4, quad);
      a->SetValue(j * 100 + i, cell_eps(i * 1e-3, (i + 1) * 1e-3, j * 1e-3, (j + 1) * 1e-3, s));
    }
  g->GetCellData()->AddArray(a);
  add_time(g, s);
  return write_with<vtkXMLUnstructuredGridWriter>(g, (dir / ("unstructured_" + std::to_string(s) + ".vtu")).string());
}

struct Measured {
  double D_b, u_b;
  bool resampled;
  double dx;
};

Measured measure(const std::function<std::string(int)>& write) {
  std::vector<ScalarField> fields;
  std::vector<double> times;
  for (int s = 0; s < 5; ++s) {
    fields.push_back(read_any_vtk(write(s)));
    times.push_back(*fields.back().time);
  }
  const auto levels = analyse_snapshots(fields, times, {0.7}, 0.005, 0.05);
  EXPECT_EQ(levels[0].tracks.size(), 1u);
  return {levels[0].tracks.at(0).D_b, levels[0].tracks.at(0).u_b, fields[0].resampled, fields[0].dx};
}

TEST(ForeignVtk, EveryFormatGivesTheSameBubble) {
  ASSERT_TRUE(foreign_vtk_available());
  const testing::ScratchDir tmp("foreign_vtk");
  const fs::path& dir = tmp.path();
  const Measured ref = measure([&](int s) { return write_legacy(dir, s); });
  EXPECT_NEAR(ref.D_b, kD, 0.05 * kD);
  EXPECT_NEAR(ref.u_b, kSpeed, 0.03 * kSpeed);
  EXPECT_FALSE(ref.resampled);
  const Measured vti = measure([&](int s) { return write_vti(dir, s); });
  EXPECT_FALSE(vti.resampled) << "a uniform image is taken as it is";
  EXPECT_DOUBLE_EQ(vti.D_b, ref.D_b);
  EXPECT_DOUBLE_EQ(vti.u_b, ref.u_b);
  const Measured vtr = measure([&](int s) { return write_vtr(dir, s); });
  EXPECT_TRUE(vtr.resampled);
  EXPECT_NEAR(vtr.dx, 0.0005, 1e-12) << "the finest spacing";
  EXPECT_NEAR(vtr.D_b, ref.D_b, 0.03 * ref.D_b);
  EXPECT_NEAR(vtr.u_b, ref.u_b, 0.03 * ref.u_b);
  const Measured vtu = measure([&](int s) { return write_vtu(dir, s); });
  EXPECT_TRUE(vtu.resampled);
  EXPECT_NEAR(vtu.dx, 0.001, 1e-9) << "sqrt(area / cells)";
  EXPECT_NEAR(vtu.D_b, ref.D_b, 0.03 * ref.D_b);
  EXPECT_NEAR(vtu.u_b, ref.u_b, 0.03 * ref.u_b);
}

TEST(ForeignVtk, ErrorsNameTheFile) {
  const testing::ScratchDir tmp("foreign_vtk_bad");
  const std::string vti = write_vti(tmp.path(), 0);
  try {
    read_any_vtk(vti, "EP_G");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(vti + ": no array 'EP_G'"), std::string::npos) << e.what();
  }
  const std::string missing = (tmp.path() / "none.vtu").string();
  EXPECT_THROW(read_any_vtk(missing), std::runtime_error);
}

}  // namespace
}  // namespace spa::analysis
