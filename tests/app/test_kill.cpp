// Resume after a hard kill: the command is killed with SIGKILL while it checkpoints after
// every gas step (so the kill can land in the middle of writing one); the same command then
// resumes from the last complete checkpoint, and its outputs equal an uninterrupted run's.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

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

TEST(KillResume, OutputsAfterAHardKillEqualAnUninterruptedRun) {
  const fs::path base = fs::temp_directory_path() / ("spa_kill_" + std::to_string(::getpid()));
  fs::remove_all(base);
  ASSERT_EQ(wait_for(spawn(command(base / "straight"))), 0);
  const std::string expected = read(base / "straight/group_d_dry/spa_m6_seed1/timeseries.csv");
  ASSERT_FALSE(expected.empty());

  const fs::path run_dir = base / "killed/group_d_dry/spa_m6_seed1";
  const pid_t victim = spawn(command(base / "killed"));
  // Kill once the run is stepping (its checkpoint exists), well before it ends. The pour
  // before it takes about a second, far longer on a loaded machine: wait up to a minute.
  for (int k = 0; k < 6000 && !fs::exists(run_dir / "state.ckpt"); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  kill(victim, SIGKILL);
  EXPECT_EQ(wait_for(victim), -SIGKILL);
  ASSERT_TRUE(fs::exists(run_dir / "state.ckpt")) << "the killed run left a checkpoint";
  ASSERT_FALSE(fs::exists(run_dir / "timeseries.csv")) << "killed before the end (make the run longer if this fails)";

  ASSERT_EQ(wait_for(spawn(command(base / "killed"))), 0);
  EXPECT_TRUE(read(run_dir / "timeseries.csv") == expected);
  EXPECT_NE(read(run_dir / "meta.json").find("\"resumed\": true"), std::string::npos);
  fs::remove_all(base);
}

}  // namespace
