// The VTK legacy reader/writer: round trips in every format and location, small files
// written by hand the way MFiX and CFDEM name their voidage, and the error messages, which
// must name the file.

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "analysis/vtk.hpp"
#include "tests/scratch.hpp"

namespace spa::analysis {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  static const spa::testing::ScratchDir dir("spa_test_vtk");
  return (dir.path() / name).string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Message of the runtime_error that reading `path` throws; fails the test if none.
std::string read_error(const std::string& path, const std::string& field = "") {
  try {
    read_vtk_scalar(path, field);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "reading " << path << " did not throw";
  return "";
}

ScalarField sample_field(Location loc) {
  ScalarField f;
  f.nx = 5;
  f.ny = 3;
  f.x0 = 0.0025;
  f.y0 = -0.01;
  f.dx = 0.005;
  f.dy = 0.004;
  f.name = "voidage";
  f.location = loc;
  f.time = 1.2345678901234567;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) f.values.push_back(0.4 + 0.01 * i + 0.1 * j + 1e-13 * (i * j));
  return f;
}

void expect_same(const ScalarField& a, const ScalarField& b) {
  EXPECT_EQ(a.nx, b.nx);
  EXPECT_EQ(a.ny, b.ny);
  EXPECT_NEAR(a.x0, b.x0, 1e-15);
  EXPECT_NEAR(a.y0, b.y0, 1e-15);
  EXPECT_DOUBLE_EQ(a.dx, b.dx);
  EXPECT_DOUBLE_EQ(a.dy, b.dy);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.location, b.location);
  ASSERT_TRUE(b.time.has_value());
  EXPECT_EQ(*a.time, *b.time);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) EXPECT_EQ(a.values[k], b.values[k]) << "value " << k;
}

struct RoundTripCase {
  bool binary;
  Location loc;
};

class RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTrip, ValuesGeometryAndTimeSurviveExactly) {
  const auto [binary, loc] = GetParam();
  const ScalarField f = sample_field(loc);
  const std::string path = temp_path(std::string("rt_") + (binary ? "bin" : "asc") +
                                     (loc == Location::cells ? "_cells" : "_points") + ".vtk");
  write_vtk_scalar(path, f, binary);
  // Written atomically: nothing but the file itself is left beside it (a temporary of any name).
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(fs::path(path).filename().string() + "."), std::string::npos)
        << "leftover " << e.path();
  expect_same(f, read_vtk_scalar(path));
  expect_same(f, read_vtk_scalar(path, "voidage"));
}

INSTANTIATE_TEST_SUITE_P(Vtk, RoundTrip,
                         ::testing::Values(RoundTripCase{false, Location::cells}, RoundTripCase{true, Location::cells},
                                           RoundTripCase{false, Location::points},
                                           RoundTripCase{true, Location::points}));

TEST(VtkRead, HandWrittenPointData3x2) {
  const std::string path = temp_path("hand_points.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nhand\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 3 2 1\nORIGIN 0.1 0.2 0\nSPACING 0.01 0.02 1\n"
             "POINT_DATA 6\nSCALARS voidage float\nLOOKUP_TABLE default\n"
             "0.40 0.41 0.42\n0.50 0.51 1.0\n");
  const ScalarField f = read_vtk_scalar(path);
  EXPECT_EQ(f.location, Location::points);
  EXPECT_EQ(f.nx, 3);
  EXPECT_EQ(f.ny, 2);
  EXPECT_DOUBLE_EQ(f.x0, 0.1);
  EXPECT_DOUBLE_EQ(f.y0, 0.2);
  EXPECT_DOUBLE_EQ(f.dx, 0.01);
  EXPECT_DOUBLE_EQ(f.dy, 0.02);
  EXPECT_DOUBLE_EQ(f.at(0, 0), 0.40);
  EXPECT_DOUBLE_EQ(f.at(2, 0), 0.42);
  EXPECT_DOUBLE_EQ(f.at(0, 1), 0.50);  // j = 1 is the upper row
  EXPECT_DOUBLE_EQ(f.at(2, 1), 1.0);
  EXPECT_FALSE(f.time.has_value());
}

TEST(VtkRead, MfixEpGOnCellsWithTimeAndOtherArrays) {
  // 4 x 3 points -> 3 x 2 cells; cell centres at origin + spacing/2. The reader must skip
  // VECTORS and pick EP_G by default though another scalar comes first.
  const std::string path = temp_path("mfix.vtk");
  write_text(path,
             "# vtk DataFile Version 3.0\nMFiX-like\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 4 3 1\nORIGIN 0 0 0\nSPACING 0.002 0.004 0.002\n"
             "FIELD FieldData 1\nTIME 1 1 double\n3.75\n"
             "CELL_DATA 6\n"
             "SCALARS P_G double 1\nLOOKUP_TABLE default\n1 2 3 4 5 6\n"
             "VECTORS U_G float\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
             "SCALARS EP_G double 1\nLOOKUP_TABLE default\n0.4 0.45 0.9 1 1 1\n");
  const ScalarField f = read_vtk_scalar(path);
  EXPECT_EQ(f.name, "EP_G");
  EXPECT_EQ(f.location, Location::cells);
  EXPECT_EQ(f.nx, 3);
  EXPECT_EQ(f.ny, 2);
  EXPECT_DOUBLE_EQ(f.x0, 0.001);
  EXPECT_DOUBLE_EQ(f.y0, 0.002);
  EXPECT_DOUBLE_EQ(f.at(1, 0), 0.45);
  EXPECT_DOUBLE_EQ(f.at(2, 0), 0.9);
  ASSERT_TRUE(f.time.has_value());
  EXPECT_DOUBLE_EQ(*f.time, 3.75);
  EXPECT_DOUBLE_EQ(read_vtk_scalar(path, "P_G").at(2, 1), 6.0);
}

TEST(VtkRead, CfdemVoidfractionAsFieldDataArray) {
  const std::string path = temp_path("cfdem.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nCFDEM-like\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 3 3 1\nORIGIN 0 0 0\nSPACING 1 1 1\n"
             "CELL_DATA 4\nFIELD attributes 2\n"
             "p 1 4 float\n9 9 9 9\n"
             "voidfraction 1 4 float\n0.41 0.42 0.43 0.99\n");
  const ScalarField f = read_vtk_scalar(path);
  EXPECT_EQ(f.name, "voidfraction");
  EXPECT_EQ(f.nx, 2);
  EXPECT_EQ(f.ny, 2);
  EXPECT_NEAR(f.at(1, 1), 0.99, 1e-7);  // float precision
}

TEST(VtkRead, DefaultNamePreferenceIsVoidageThenEpGThenVoidfraction) {
  const std::string path = temp_path("both.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 2 1 1\nPOINT_DATA 2\n"
             "SCALARS voidfraction double\nLOOKUP_TABLE default\n3 3\n"
             "SCALARS EP_G double\nLOOKUP_TABLE default\n2 2\n");
  EXPECT_EQ(read_vtk_scalar(path).name, "EP_G");
}

TEST(VtkRead, TruncatedAsciiNamesFileAndCounts) {
  const std::string path = temp_path("trunc.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 3 2 1\nPOINT_DATA 6\nSCALARS voidage double\nLOOKUP_TABLE default\n0.4 0.4 0.4 0.4\n");
  const std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  // The counts in their phrase: a bare "6" is also found in the path whenever the pid holds one.
  EXPECT_NE(msg.find("truncated data: "), std::string::npos) << msg;
  EXPECT_NE(msg.find(" needs 6 values, the file ends after 4"), std::string::npos) << msg;
}

TEST(VtkRead, TruncatedBinaryNamesFile) {
  ScalarField f = sample_field(Location::cells);
  const std::string path = temp_path("trunc_bin.vtk");
  write_vtk_scalar(path, f, true);
  fs::resize_file(path, fs::file_size(path) - 20);
  const std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(VtkRead, CountNotMatchingDimensionsNamesFile) {
  const std::string path = temp_path("wrongdims.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 4 3 1\nCELL_DATA 12\nSCALARS voidage double\nLOOKUP_TABLE default\n"
             "1 1 1 1 1 1 1 1 1 1 1 1\n");
  const std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("CELL_DATA 12 does not match DIMENSIONS 4 3 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("6 cells"), std::string::npos) << msg;
}

TEST(VtkRead, MissingFieldListsPresentFields) {
  const std::string path = temp_path("missing.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 2 2 1\nPOINT_DATA 4\nSCALARS alpha double\nLOOKUP_TABLE default\n1 1 1 1\n"
             "CELL_DATA 1\nSCALARS rho double\nLOOKUP_TABLE default\n2\n");
  std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("voidage"), std::string::npos) << msg;
  EXPECT_NE(msg.find("alpha (points)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rho (cells)"), std::string::npos) << msg;
  msg = read_error(path, "EP_G");
  EXPECT_NE(msg.find("no field EP_G"), std::string::npos) << msg;
}

TEST(VtkRead, NotStructuredPointsNamesFileAndType) {
  const std::string path = temp_path("ugrid.vtk");
  write_text(path, "# vtk DataFile Version 2.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 0 float\n");
  const std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("UNSTRUCTURED_GRID"), std::string::npos) << msg;
}

TEST(VtkRead, ThreeDimensionalAndMissingFileAreErrors) {
  const std::string path = temp_path("3d.vtk");
  write_text(path, "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n");
  EXPECT_NE(read_error(path).find(path), std::string::npos);
  const std::string none = temp_path("does_not_exist.vtk");
  EXPECT_NE(read_error(none).find(none), std::string::npos);
}

TEST(VtkRead, MultiComponentFieldIsRefused) {
  const std::string path = temp_path("ncomp.vtk");
  write_text(path,
             "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
             "DIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS voidage double 2\nLOOKUP_TABLE default\n1 1 1 1\n");
  const std::string msg = read_error(path);
  EXPECT_NE(msg.find("2 components"), std::string::npos) << msg;
}

TEST(VtkRead, BinaryFloatBigEndian) {
  // SCALARS of type float in BINARY: 4-byte big-endian IEEE values.
  const std::string path = temp_path("float_bin.vtk");
  std::string text =
      "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 1 1\n"
      "POINT_DATA 3\nSCALARS voidage float\nLOOKUP_TABLE default\n";
  for (float v : {0.5f, -2.0f, 0.375f}) {
    const auto u = std::bit_cast<std::uint32_t>(v);
    for (int s = 24; s >= 0; s -= 8) text.push_back(static_cast<char>((u >> s) & 0xff));
  }
  text += "\n";
  write_text(path, text);
  const ScalarField f = read_vtk_scalar(path);
  ASSERT_EQ(f.values.size(), 3u);
  EXPECT_EQ(f.values[0], 0.5);
  EXPECT_EQ(f.values[1], -2.0);
  EXPECT_EQ(f.values[2], 0.375);
}

TEST(VtkWrite, RefusesInconsistentField) {
  ScalarField f = sample_field(Location::cells);
  f.values.pop_back();
  EXPECT_THROW(write_vtk_scalar(temp_path("bad.vtk"), f, false), std::invalid_argument);
  f = sample_field(Location::cells);
  f.name = "void age";
  EXPECT_THROW(write_vtk_scalar(temp_path("bad.vtk"), f, false), std::invalid_argument);
}

}  // namespace
}  // namespace spa::analysis
