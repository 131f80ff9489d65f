// The layers point one way: solver <- analysis <- studies <- reports <- app. Every source
// file's #include "..." lines are resolved as the compiler resolves them (the including
// file's folder first, then the repository root, so "../x.hpp" and a neighbour "x.hpp" count
// too), and an include of a file in a higher layer fails the test with the file and line.
// The tests of a layer (tests/<layer>/) obey the same order; the regression tier
// (tests/regression/) links the studies layer (tests/CMakeLists.txt), so it obeys studies';
// the helpers in tests/ itself serve the tests of every layer, so they obey the lowest's.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, 5> kLayers = {"solver", "analysis", "studies", "reports", "app"};

int rank_of(const std::string& layer) {
  for (std::size_t k = 0; k < kLayers.size(); ++k)
    if (layer == kLayers[k]) return static_cast<int>(k);
  return -1;
}

// A folder whose files obey one layer's rank: with its subfolders, or its own files only.
struct Folder {
  fs::path dir;
  int rank;
  bool recursive;
};

std::vector<Folder> folders_of(const fs::path& root) {
  std::vector<Folder> f;
  for (const char* layer : kLayers) f.push_back({root / layer, rank_of(layer), true});
  for (const char* layer : kLayers) f.push_back({root / "tests" / layer, rank_of(layer), true});
  f.push_back({root / "tests" / "regression", rank_of("studies"), true});
  f.push_back({root / "tests", 0, false});
  return f;
}

bool holds(const Folder& f, const fs::path& file) {
  if (!f.recursive) return file.parent_path() == f.dir;
  const auto [d, p] = std::mismatch(f.dir.begin(), f.dir.end(), file.begin(), file.end());
  return d == f.dir.end();
}

// -1 for a file outside every folder: a generated header (build/generated) or a system one.
int rank_of_file(const std::vector<Folder>& folders, const fs::path& file) {
  for (const Folder& f : folders)
    if (holds(f, file)) return f.rank;
  return -1;
}

bool is_source(const fs::path& p) { return p.extension() == ".cpp" || p.extension() == ".hpp"; }

struct Scan {
  int files = 0;           // .cpp and .hpp files read
  int layer_includes = 0;  // their includes that resolve to a file of some layer
  std::vector<std::string> upward;  // "file:line includes X (resolved)" for each of a higher layer
};

Scan scan(const fs::path& root, const std::vector<Folder>& folders, const Folder& folder) {
  static const std::regex include(R"re(^\s*#\s*include\s+"([^"]+)")re");
  Scan s;
  std::vector<fs::path> files;
  if (folder.recursive) {
    for (const auto& e : fs::recursive_directory_iterator(folder.dir))
      if (e.is_regular_file() && is_source(e.path())) files.push_back(e.path());
  } else {
    for (const auto& e : fs::directory_iterator(folder.dir))
      if (e.is_regular_file() && is_source(e.path())) files.push_back(e.path());
  }
  for (const fs::path& file : files) {
    ++s.files;
    std::ifstream in(file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      fs::path target = (file.parent_path() / m[1].str()).lexically_normal();
      if (!fs::exists(target)) target = (root / m[1].str()).lexically_normal();
      if (!fs::exists(target)) continue;  // generated at build time, outside the tree
      const int rank = rank_of_file(folders, target);
      if (rank < 0) continue;
      ++s.layer_includes;
      if (rank > folder.rank)
        s.upward.push_back(file.string() + ":" + std::to_string(n) + " includes " + m[1].str() + " (" +
                           target.lexically_relative(root).string() + ")");
    }
  }
  return s;
}

fs::path source_root() { return fs::canonical(SPA_SOURCE_DIR); }

// Each folder is read, holds sources, and includes some layer: a scan that reads nothing
// cannot pass.
void expect_no_upward_include(const std::vector<Folder>& folders, const Folder& f) {
  ASSERT_TRUE(fs::is_directory(f.dir)) << f.dir;
  const Scan s = scan(source_root(), folders, f);
  for (const std::string& u : s.upward) ADD_FAILURE() << u;
  EXPECT_GT(s.files, 0) << f.dir;
  if (f.recursive) EXPECT_GT(s.layer_includes, 0) << f.dir;
}

bool in_tests(const Folder& f) { return holds({source_root() / "tests", 0, true}, f.dir); }

TEST(Layers, NoSourceIncludesALayerAboveItsOwn) {
  const std::vector<Folder> folders = folders_of(source_root());
  for (const Folder& f : folders) {
    if (in_tests(f)) continue;
    SCOPED_TRACE(f.dir.string());
    expect_no_upward_include(folders, f);
  }
}

TEST(Layers, TestsOfALayerIncludeNothingAboveIt) {
  const std::vector<Folder> folders = folders_of(source_root());
  for (const Folder& f : folders) {
    if (!in_tests(f)) continue;
    SCOPED_TRACE(f.dir.string());
    expect_no_upward_include(folders, f);
  }
}

// A new folder of sources outside the layers would go unchecked: every .cpp and .hpp of the
// repository (build trees and hidden folders aside) lies in a folder the test reads.
TEST(Layers, EverySourceOfTheRepositoryIsRead) {
  const fs::path root = source_root();
  const std::vector<Folder> folders = folders_of(root);
  int in_tree = 0, read = 0;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() &&
        (it->path().filename().string().starts_with(".") || fs::exists(it->path() / "CMakeCache.txt"))) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || !is_source(it->path())) continue;
    ++in_tree;
    EXPECT_GE(rank_of_file(folders, it->path()), 0) << it->path() << " is in no layer's folder";
  }
  for (const Folder& f : folders) read += scan(root, folders, f).files;
  EXPECT_EQ(read, in_tree);
  EXPECT_GT(in_tree, 100) << "the repository's sources were not found under " << root;
}

// The checker itself, on a tree of its own: an upward include is caught, by its path from
// the root and relative to the file, and a neighbour or a same-layer include is not.
TEST(Layers, AnUpwardIncludeIsFound) {
  const fs::path root = fs::temp_directory_path() / ("spa_layers_" + std::to_string(::getpid()));
  for (const char* d : {"solver", "analysis", "reports", "tests/app", "tests/solver/fluid"}) fs::create_directories(root / d);
  std::ofstream(root / "solver/params.hpp") << "#pragma once\n";
  std::ofstream(root / "reports/bands.hpp") << "#pragma once\n";
  std::ofstream(root / "analysis/near.hpp") << "#pragma once\n";
  std::ofstream(root / "tests/app/spawn.hpp") << "#pragma once\n";
  std::ofstream(root / "analysis/law.hpp") << "#pragma once\n#include \"solver/params.hpp\"\n  #  include \"reports/bands.hpp\"\n"
                                              "#include \"../reports/bands.hpp\"\n#include \"near.hpp\"\n#include \"generated.hpp\"\n";
  std::ofstream(root / "tests/solver/fluid/test_gas.cpp") << "#include \"../../app/spawn.hpp\"\n";
  const std::vector<Folder> folders = folders_of(root);
  const Scan analysis = scan(root, folders, {root / "analysis", rank_of("analysis"), true});
  const Scan tests = scan(root, folders, {root / "tests/solver", rank_of("solver"), true});
  fs::remove_all(root);
  EXPECT_EQ(analysis.files, 2);
  EXPECT_EQ(analysis.layer_includes, 4) << "solver/params.hpp, reports/bands.hpp twice, near.hpp";
  ASSERT_EQ(analysis.upward.size(), 2u);
  EXPECT_NE(analysis.upward[0].find("law.hpp:3 includes reports/bands.hpp (reports/bands.hpp)"), std::string::npos)
      << analysis.upward[0];
  EXPECT_NE(analysis.upward[1].find("law.hpp:4 includes ../reports/bands.hpp (reports/bands.hpp)"), std::string::npos)
      << analysis.upward[1];
  ASSERT_EQ(tests.upward.size(), 1u);
  EXPECT_NE(tests.upward[0].find("test_gas.cpp:1 includes ../../app/spawn.hpp (tests/app/spawn.hpp)"), std::string::npos)
      << tests.upward[0];
}

}  // namespace
