// Reproducibility: a checkpointed and reloaded run continues bitwise like an uninterrupted
// one; the same seed gives the same bed; 1 and 2 threads give the same bits (the force
// gather has a fixed order, so this is exact, stronger than agreeing to round-off).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "fixtures.hpp"
#include "solver/io/atomic_file.hpp"

namespace spa::test {
namespace {

// A box of 600 particles thrown about under gravity: collisions, sliding, wall contacts,
// list rebuilds and spatial re-sorting all happen within a few thousand steps.
// Wet: liquid bridges with the scaled gap of m = 2 and wet walls, so that every cohesion
// setting and bridge state must survive the checkpoint.
DemSystem agitated_box(std::uint64_t seed, bool wet = false) {
  DemConfig c = config_for(0.9, 0.3, 0.05, 0.1, 0.1, -9.81);
  if (wet) c.cohesion = {.model = "liquid_bridge_mikami", .gap_ratio = 0.5, .walls = true};
  DemSystem s(c);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> v(-0.5, 0.5), w(-100.0, 100.0);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 20; ++j)
      s.add_particle({.x = 0.003 + i * 0.0032, .y = 0.003 + j * 0.0035, .d = kD, .mass = kMass(), .vx = v(rng),
                      .vy = v(rng), .omega = w(rng)});
  return s;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("spa_test_" + name + "_" + std::to_string(::getpid()))).string();
}

TEST(Checkpoint, RestartContinuesBitwiseIdentically) {
  DemSystem straight = agitated_box(1);
  straight.run(3000);

  DemSystem first = agitated_box(1);
  first.run(1500);
  const std::string path = temp_path("restart");
  first.save_checkpoint(path);
  DemSystem resumed = DemSystem::load_checkpoint(path);
  std::filesystem::remove(path);
  resumed.run(1500);

  ASSERT_GT(straight.neighbor_list().builds(), 2) << "the run must rebuild (and re-sort) the list to test resumption";
  EXPECT_EQ(resumed.steps(), straight.steps());
  EXPECT_EQ(resumed.time(), straight.time());
  EXPECT_TRUE(same_state_bitwise(resumed.particles(), straight.particles()));
}

TEST(Checkpoint, AWetBedWithWetWallsRestartsBitwiseToo) {
  DemSystem straight = agitated_box(1, true);
  straight.run(3000);
  DemSystem first = agitated_box(1, true);
  first.run(1500);
  const std::string path = temp_path("restart_wet");
  first.save_checkpoint(path);
  DemSystem resumed = DemSystem::load_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_EQ(resumed.config().cohesion.gap_ratio, 0.5);
  EXPECT_TRUE(resumed.config().cohesion.walls);
  resumed.run(1500);
  EXPECT_TRUE(same_state_bitwise(resumed.particles(), straight.particles()));
  DemSystem dry = agitated_box(1);
  dry.run(3000);
  EXPECT_FALSE(same_state_bitwise(dry.particles(), straight.particles())) << "the bridges must have acted";
}

TEST(Checkpoint, SavedBeforeTheFirstStepAlsoResumes) {
  DemSystem straight = agitated_box(4);
  straight.run(500);
  const std::string path = temp_path("fresh");
  agitated_box(4).save_checkpoint(path);
  DemSystem resumed = DemSystem::load_checkpoint(path);
  std::filesystem::remove(path);
  resumed.run(500);
  EXPECT_TRUE(same_state_bitwise(resumed.particles(), straight.particles()));
}

TEST(Checkpoint, BadFilesAreNamedInTheError) {
  const std::string path = temp_path("bad");
  auto expect_error_naming_file = [&](const std::string& what) {
    try {
      DemSystem::load_checkpoint(path);
      ADD_FAILURE() << "expected an error for " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_error_naming_file("a missing file");

  { std::ofstream(path) << "not a checkpoint\n"; }
  expect_error_naming_file("a foreign file");

  DemSystem s = agitated_box(2);
  s.run(10);
  s.save_checkpoint(path);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  expect_error_naming_file("a truncated file");
  std::filesystem::remove(path);
}

// Slurm tasks on several hosts share one file system: a temporary name carries the host
// as well as the pid, and the write leaves nothing but the file.
TEST(Checkpoint, TemporaryNamesCarryHostAndPid) {
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  const std::string path = temp_path("atomic");
  EXPECT_EQ(io::temporary_path(path), path + ".tmp." + host + "." + std::to_string(::getpid()));
  io::write_file_atomically(path, "x");
  EXPECT_FALSE(std::filesystem::exists(io::temporary_path(path)));
  std::filesystem::remove(path);
  // A folder that is not there: the error names the file asked for, not its temporary twin
  // (issue 32: `report --junit` into a missing folder).
  try {
    io::write_file_atomically("/nonexistent/dir/j.xml", "x");
    FAIL() << "written";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '/nonexistent/dir/j.xml': No such file or directory");
  }
}

TEST(Determinism, SameSeedSameBedOtherSeedOtherBed) {
  DemConfig cfg;
  cfg.width = 0.06;
  cfg.height = 0.1;
  cfg.dt = 0.05 * HookeContact(cfg.material).contact_time(0.5 * kMass());
  const BedSpec bed{.n = 300, .d = kD, .rho_p = kRho, .seed = 11};
  const DemSystem a = pour_bed(cfg, bed);
  const DemSystem b = pour_bed(cfg, bed);
  BedSpec other = bed;
  other.seed = 12;
  const DemSystem c = pour_bed(cfg, other);
  EXPECT_TRUE(same_state_bitwise(a.particles(), b.particles()));
  EXPECT_FALSE(same_state_bitwise(a.particles(), c.particles()));
}

TEST(Determinism, OneAndTwoThreadsGiveTheSameBits) {
  auto run_with = [](int threads) {
    return with_threads(threads, [] {
      DemSystem s = agitated_box(3);
      s.run(2000);
      return s;
    });
  };
  const DemSystem one = run_with(1);
  const DemSystem two = run_with(2);
  EXPECT_TRUE(same_state_bitwise(one.particles(), two.particles()));
}

}  // namespace
}  // namespace spa::test
