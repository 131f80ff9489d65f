// The stepped defluidization (studies/defluidization.hpp) in a real run: the scenario's
// keys are checked, each hold lasts at least T and at most its limit, the next step follows
// its hold by one gas step, the run ends with the last hold and records it in holds.csv, and
// a run stopped in the middle of a hold resumes to the same bytes.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "analysis/run_record.hpp"
#include "solver/params.hpp"
#include "studies/runner.hpp"
#include "studies/scenario.hpp"

namespace spa::studies {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunSetup setup_with(const std::vector<std::string>& sets) {
  Settings s(scenario_schema());
  s.load_file(SPA_SOURCE_DIR "/studies/scenarios/group_a_bubbling.ini");
  for (const std::string& a : sets) s.set(a);
  return make_run_setup(s, SpaScaling{.m = 1}, 1);
}

std::string refusal(const std::vector<std::string>& sets) {
  try {
    setup_with(sets);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SteppedDefluidization, TheScenarioKeysAreReadAndBadOnesRefused) {
  EXPECT_FALSE(setup_with({}).stepped) << "the ramp by default";
  const RunSetup r = setup_with({"defluidization.protocol=stepped", "defluidization.start=0.9", "defluidization.hold=0.1"});
  ASSERT_TRUE(r.stepped);
  EXPECT_EQ(r.stepped->start, 0.9);
  EXPECT_EQ(r.stepped->rule.hold, 0.1);
  EXPECT_EQ(r.stepped->rule.hold_limit, analysis::HoldRule{}.hold_limit);
  ASSERT_EQ(r.stepped->u0_steps.size(), 13u) << "the scenario's own steps";
  EXPECT_EQ(r.stepped->u0_steps.front(), 0.008);

  const std::string stepped = "defluidization.protocol=stepped";
  EXPECT_NE(refusal({"defluidization.protocol=steps"}).find("allowed: ramp"), std::string::npos);
  EXPECT_NE(refusal({stepped, "defluidization.u0_steps=none"}).find("is not set"), std::string::npos);
  EXPECT_NE(refusal({stepped, "defluidization.u0_steps=0.005,0.006,0.004,0.003,0.002,0.001"}).find("decrease"),
            std::string::npos);
  EXPECT_NE(refusal({stepped, "defluidization.u0_steps=0.005,0.004,0.003,0.002,0.001"}).find("at least 6"),
            std::string::npos);
  EXPECT_NE(refusal({stepped, "defluidization.u0_steps=0.006,0.005,fast,0.003,0.002,0.001"}).find("not a velocity"),
            std::string::npos);
  EXPECT_NE(refusal({stepped, "defluidization.hold=0.3"}).find("ends before the stepped defluidization"),
            std::string::npos)
      << "13 holds of 0.3 s do not fit in 3.5 s";
  EXPECT_NE(refusal({stepped, "defluidization.hold_limit=0.5"}).find("hold_limit"), std::string::npos);
}

// group_d_dry at m = 6 shrunk to 75 particles, stepped from 10 ms in holds of 5 ms.
RunRequest tiny_stepped(const fs::path& out) {
  RunRequest q;
  q.scenario_file = SPA_SOURCE_DIR "/studies/scenarios/group_d_dry.ini";
  q.sets = {"bed.n_particles=2700",
            "run.t_end=0.5",
            "analysis.snapshot_start=0.005",
            "analysis.snapshot_span=0.01",
            "analysis.snapshot_count=2",
            "defluidization.protocol=stepped",
            "defluidization.start=0.01",
            "defluidization.u0_steps=1.0,0.9,0.8,0.7,0.6,0.5",
            "defluidization.hold=0.005",
            "defluidization.hold_limit=3"};
  q.spa = SpaScaling{.m = 6};
  q.out_dir = out.string();
  q.output_interval = 0.001;
  return q;
}

TEST(SteppedDefluidization, HoldsFollowTheRuleAndTheRunEndsWithTheLastOne) {
  const fs::path base = fs::temp_directory_path() / ("spa_stepped_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const RunReport straight = run_scenario(tiny_stepped(base / "straight"));
  ASSERT_EQ(straight.status, RunStatus::completed);
  const fs::path dir = straight.dir;
  const std::vector<analysis::Hold> holds = analysis::read_holds((dir / "holds.csv").string());
  ASSERT_EQ(holds.size(), 6u);
  const std::vector<double> steps{1.0, 0.9, 0.8, 0.7, 0.6, 0.5};
  const double dt_gas = holds[1].t_start - holds[0].t_end;
  EXPECT_GT(dt_gas, 0.0);
  EXPECT_LT(dt_gas, 1e-3) << "the change of u0 takes one gas step";
  EXPECT_NEAR(holds[0].t_start, 0.01 + dt_gas, 1e-10);
  for (std::size_t k = 0; k < holds.size(); ++k) {
    const analysis::Hold& h = holds[k];
    EXPECT_EQ(h.u0, steps[k]);
    EXPECT_GE(h.t_end - h.t_start, 0.005 - 1e-9) << "hold " << k << " at least T";
    EXPECT_LE(h.t_end - h.t_start, 0.015 + dt_gas) << "hold " << k << " at most 3 T";
    if (h.t_end - h.t_start < 0.015 - 1e-9) {
      EXPECT_TRUE(h.steady) << "hold " << k << " ended before its limit";
    }
    EXPECT_NEAR(h.t_steady, 0.5 * (h.t_start + h.t_end), 1e-10) << "holds.csv keeps 10 digits";
    EXPECT_GT(h.n, 10u);
    if (k > 0) {
      EXPECT_NEAR(h.t_start, holds[k - 1].t_end + dt_gas, 1e-10) << "the next step follows at once";
    }
  }
  // The time series: the inlet's ramp until 10 ms, then only the steps; it ends with the last hold.
  const std::vector<analysis::TimeseriesRow> rows = analysis::read_timeseries((dir / "timeseries.csv").string());
  EXPECT_LE(rows.back().t, holds.back().t_end + 1e-10);
  EXPECT_LT(holds.back().t_end, 0.1) << "not run on to t_end";
  const std::set<double> allowed(steps.begin(), steps.end());
  for (const analysis::TimeseriesRow& row : rows)
    if (row.t > 0.01 + 2 * dt_gas) {
      EXPECT_TRUE(allowed.count(row.u0)) << "u0 = " << row.u0 << " at t = " << row.t;
    }

  // Stopped in the middle of the third hold, resumed: the same holds and rows, to the byte.
  RunRequest interrupted = tiny_stepped(base / "resumed");
  interrupted.stop_after_gas_steps = static_cast<std::int64_t>((holds[2].t_start + 0.002) / dt_gas);
  const RunReport first = run_scenario(interrupted);
  ASSERT_EQ(first.status, RunStatus::interrupted);
  const RunReport second = run_scenario(tiny_stepped(base / "resumed"));
  ASSERT_EQ(second.status, RunStatus::completed);
  EXPECT_TRUE(second.resumed);
  EXPECT_EQ(read(fs::path(second.dir) / "holds.csv"), read(dir / "holds.csv"));
  EXPECT_EQ(read(fs::path(second.dir) / "timeseries.csv"), read(dir / "timeseries.csv"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace spa::studies
