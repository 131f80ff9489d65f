// Resume after a hard kill: the run dies by SIGKILL halfway through writing a checkpoint
// (deterministically, after a given number of checkpoints: no sleeps, no timing window);
// the same command then removes the half-written temporary file, resumes from the last
// complete checkpoint, and its outputs equal an uninterrupted run's.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "solver/io/file_lock.hpp"
#include "spawn.hpp"

namespace {

namespace fs = std::filesystem;

using spa::testing::spawn;
using spa::testing::wait_for;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> command(const fs::path& out) {
  return {SPA_CLI_PATH, "run", "group_d_dry", "--m", "6", "--set", "bed.n_particles=2700", "--set", "run.t_end=0.1",
          "--out", out.string(), "--checkpoint-every", "0"};
}

int temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

TEST(KillResume, OutputsAfterAHardKillEqualAnUninterruptedRun) {
  const fs::path base = fs::temp_directory_path() / ("spa_kill_" + std::to_string(::getpid()));
  fs::remove_all(base);
  ASSERT_EQ(wait_for(spawn(command(base / "straight"))), 0);
  const std::string expected = read(base / "straight/group_d_dry/spa_m6_seed1/timeseries.csv");
  ASSERT_FALSE(expected.empty());

  const fs::path run_dir = base / "killed/group_d_dry/spa_m6_seed1";
  std::vector<std::string> killed = command(base / "killed");
  killed.insert(killed.end(), {"--kill-after-checkpoints", "40"});  // of about 1,100 gas steps
  EXPECT_EQ(wait_for(spawn(killed)), -SIGKILL);
  ASSERT_TRUE(fs::exists(run_dir / "state.ckpt")) << "the killed run left its last complete checkpoint";
  EXPECT_EQ(temporaries(run_dir), 1) << "and the half-written next one";
  ASSERT_FALSE(fs::exists(run_dir / "timeseries.csv"));

  const fs::path log = base / "resume.log";
  ASSERT_EQ(wait_for(spawn(command(base / "killed"), log.string())), 0) << read(log);
  EXPECT_NE(read(log).find("removed, the temporary file of an interrupted write"), std::string::npos) << read(log);
  EXPECT_EQ(temporaries(run_dir), 0);
  EXPECT_TRUE(read(run_dir / "timeseries.csv") == expected);
  EXPECT_NE(read(run_dir / "meta.json").find("\"resumed\": true"), std::string::npos);
  fs::remove_all(base);
}

// A second process on a run folder another one is working in: `run` names the holder and
// exits 2 without touching the folder.
TEST(RunLock, ASecondProcessOnARunFolderSaysWhoHoldsIt) {
  const fs::path base = fs::temp_directory_path() / ("spa_run_lock_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const fs::path dir = base / "group_d_dry/spa_m6_seed1";
  fs::create_directories(dir);
  const std::optional<spa::io::FileLock> held = spa::io::FileLock::try_lock((dir / "run.lock").string());
  ASSERT_TRUE(held);
  const fs::path log = base / "second.log";
  EXPECT_EQ(wait_for(spawn(command(base), log.string())), 2) << read(log);
  EXPECT_NE(read(log).find("is being run by pid " + std::to_string(::getpid())), std::string::npos) << read(log);
  EXPECT_FALSE(fs::exists(dir / "state.ckpt"));
  fs::remove_all(base);
}

}  // namespace
