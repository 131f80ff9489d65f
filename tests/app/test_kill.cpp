// Resume after a hard kill: the run dies by SIGKILL halfway through writing a checkpoint
// (deterministically, after a given number of checkpoints: no sleeps, no timing window);
// the same command then removes the half-written temporary file, resumes from the last
// complete checkpoint, and its outputs equal an uninterrupted run's.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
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
using spa::testing::read;

// A small run that checkpoints after every gas step (about 1,100 of them to t_end = 0.1 s),
// or every `checkpoint_every` s of wall time (the outputs are the same either way).
std::vector<std::string> command(const fs::path& out, const char* t_end = "0.1", const char* checkpoint_every = "0") {
  return {SPA_CLI_PATH, "run", "group_d_dry", "--m", "6", "--set", "bed.n_particles=2700", "--set",
          std::string("run.t_end=") + t_end, "--out", out.string(), "--checkpoint-every", checkpoint_every};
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

// A disk that fills up while a run goes on: a file-size limit on the process (prlimit, so no
// privileges are needed) fails the next checkpoint's write the way a full disk does. The
// run stops with an error naming the file and the reason, status 2, and leaves its last
// good checkpoint, from which the same command, given room, resumes to the same outputs.
TEST(KillResume, AFullDiskStopsTheRunAndKeepsTheLastCheckpoint) {
  constexpr const char* kTEnd = "0.02";  // about 220 gas steps
  const fs::path base = fs::temp_directory_path() / ("spa_full_" + std::to_string(::getpid()));
  fs::remove_all(base);
  ASSERT_EQ(wait_for(spawn(command(base / "straight", kTEnd, "60"))), 0);
  const std::string expected = read(base / "straight/group_d_dry/spa_m6_seed1/timeseries.csv");
  ASSERT_FALSE(expected.empty());
  const fs::path run_dir = base / "full/group_d_dry/spa_m6_seed1";
  std::vector<std::string> killed = command(base / "full", kTEnd);
  killed.insert(killed.end(), {"--kill-after-checkpoints", "10"});
  ASSERT_EQ(wait_for(spawn(killed)), -SIGKILL);
  const std::string checkpoint = read(run_dir / "state.ckpt");
  ASSERT_GT(checkpoint.size(), 1000u);

  // Room for anything but a checkpoint.
  std::vector<std::string> limited = {"/usr/bin/prlimit", "--fsize=" + std::to_string(checkpoint.size() / 2)};
  for (const std::string& a : command(base / "full", kTEnd)) limited.push_back(a);
  const fs::path log = base / "full.log";
  EXPECT_EQ(wait_for(spawn(limited, log.string())), 2) << read(log);
  EXPECT_NE(read(log).find("cannot write '" + (run_dir / "state.ckpt").string() + "': File too large"), std::string::npos)
      << read(log);
  EXPECT_EQ(read(run_dir / "state.ckpt"), checkpoint) << "the last good checkpoint, untouched";
  EXPECT_EQ(temporaries(run_dir), 0) << "the failed write's temporary file is removed";
  ASSERT_EQ(wait_for(spawn(command(base / "full", kTEnd, "60"))), 0);
  EXPECT_TRUE(read(run_dir / "timeseries.csv") == expected);

  // An --out that cannot be a folder: the error names it, status 2.
  std::ofstream(base / "a_file") << "x";
  std::vector<std::string> bad_out = command(base / "a_file" / "out", kTEnd);
  EXPECT_EQ(wait_for(spawn(bad_out, log.string())), 2);
  EXPECT_NE(read(log).find((base / "a_file").string()), std::string::npos) << read(log);
  EXPECT_NE(read(log).find("Not a directory"), std::string::npos) << read(log);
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

// SIGTERM while the paper's 270,000-particle bed is being poured: the pour asks before every
// DEM step (tens of ms here), so the run stops at once with status 130, caches no bed and
// leaves no temporary file. (It used to ask every 0.01 s of settling, about 1,000 steps:
// half a minute or more on this bed.) The bound is loose, 10 s, so a busy CI machine cannot
// fail it; the stop is measured, not the speed.
TEST(Stop, SigtermEndsAPourAtOnce) {
  const fs::path base = fs::temp_directory_path() / ("spa_stop_pour_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const fs::path log = base / "pour.log";
  fs::create_directories(base);
  const pid_t pid = spawn({SPA_CLI_PATH, "run", "group_d_dry", "--out", (base / "out").string()}, log.string());
  // In the pour once the bed's lock is taken; then let it take some steps.
  const auto lock_taken = [&] {
    if (!fs::exists(base / "out/beds")) return false;
    for (const auto& e : fs::directory_iterator(base / "out/beds"))
      if (e.path().extension() == ".lock") return true;
    return false;
  };
  for (int k = 0; k < 1200 && !lock_taken(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(lock_taken()) << read(log);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_EQ(wait_for(pid), 130) << read(log);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_NE(read(log).find("interrupted"), std::string::npos) << read(log);
  for (const auto& e : fs::directory_iterator(base / "out/beds"))
    EXPECT_EQ(e.path().extension(), ".lock") << "no bed cached, nothing half-written: " << e.path();
  fs::remove_all(base);
}

}  // namespace
