// The layers point one way: solver <- analysis <- studies <- reports <- app. Every source
// file's #include "layer/..." lines are read, and an include of a higher layer fails the
// test with the file and line. The tests of a layer (tests/<layer>/) obey the same order.

#include <gtest/gtest.h>
#include <unistd.h>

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

// "file:line includes X" for every include in `dir` of a layer ranked above `rank`.
std::vector<std::string> upward_includes(const fs::path& dir, int rank) {
  static const std::regex include(R"(^\s*#\s*include\s+"([a-z_]+)/[^"]+")");
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".cpp" && ext != ".hpp") continue;
    std::ifstream in(e.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch m;
      if (std::regex_search(line, m, include) && rank_of(m[1]) > rank)
        found.push_back(e.path().string() + ":" + std::to_string(n) + " includes " + m[1].str() + "/");
    }
  }
  return found;
}

TEST(Layers, NoSourceIncludesALayerAboveItsOwn) {
  int files = 0;
  for (const char* layer : kLayers) {
    const fs::path dir = fs::path(SPA_SOURCE_DIR) / layer;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const std::string& f : upward_includes(dir, rank_of(layer))) ADD_FAILURE() << f;
    ++files;
  }
  EXPECT_EQ(files, 5);
}

TEST(Layers, TestsOfALayerIncludeNothingAboveIt) {
  for (const char* layer : kLayers) {
    const fs::path dir = fs::path(SPA_SOURCE_DIR) / "tests" / layer;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const std::string& f : upward_includes(dir, rank_of(layer))) ADD_FAILURE() << f;
  }
}

// The checker itself: a file that includes upward is caught.
TEST(Layers, AnUpwardIncludeIsFound) {
  const fs::path dir = fs::temp_directory_path() / ("spa_layers_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "law.hpp") << "#pragma once\n#include \"solver/params.hpp\"\n  #  include \"reports/bands.hpp\"\n";
  const std::vector<std::string> found = upward_includes(dir, rank_of("analysis"));
  fs::remove_all(dir);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found[0].find("law.hpp:3 includes reports/"), std::string::npos) << found[0];
}

}  // namespace
