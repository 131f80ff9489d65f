// Scenario files: every shipped scenario loads and validates, the settings survive a
// write/parse round trip, and each kind of bad input is named with its file and line.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "studies/scenario.hpp"
#include "studies/settings.hpp"

namespace spa::studies {
namespace {

namespace fs = std::filesystem;

const fs::path kScenarios = SPA_SOURCE_DIR "/studies/scenarios";

std::string temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("spa_settings_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected ParameterError";
  return {};
}

TEST(Scenarios, EveryShippedScenarioLoadsAndValidates) {
  int found = 0;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".ini") continue;
    ++found;
    Settings s(scenario_schema());
    EXPECT_NO_THROW({
      s.load_file(entry.path().string());
      s.validate();
    }) << entry.path();
    EXPECT_EQ(s.text("scenario.name"), entry.path().stem().string()) << "the file is named after its scenario";
  }
  EXPECT_EQ(found, 4) << "group_a_homogeneous, group_a_bubbling, group_d_dry, group_d_wet";
}

TEST(Scenarios, TableOneValuesAreThere) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_wet.ini").string());
  EXPECT_DOUBLE_EQ(s.real("bed.d"), 1e-3);
  EXPECT_DOUBLE_EQ(s.real("contact.k_n"), 800.0);
  EXPECT_DOUBLE_EQ(s.real("cohesion.V_hat"), 0.01);
  EXPECT_EQ(s.text("cohesion.model"), "liquid_bridge_mikami");
  // Each value remembers its line: the file's line that starts with "d =".
  std::ifstream in(kScenarios / "group_d_wet.ini");
  std::string line;
  int n = 0, d_line = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.rfind("d = ", 0) == 0) d_line = n;
  }
  EXPECT_EQ(s.origin("bed.d"), (kScenarios / "group_d_wet.ini").string() + ":" + std::to_string(d_line));
  EXPECT_EQ(s.origin("contact.e"), "default");
}

TEST(Settings, WriteThenParseGivesTheSameValues) {
  Settings a(scenario_schema());
  a.load_file((kScenarios / "group_d_dry.ini").string());
  const std::string path = temp_file("roundtrip.ini", a.write());
  Settings b(scenario_schema());
  b.load_file(path);
  fs::remove(path);
  for (const KeyDecl& d : scenario_schema()) EXPECT_EQ(a.text(d.key), b.text(d.key)) << d.key;
}

TEST(Settings, UnknownKeyNamesFileLineAndTheKnownKeys) {
  const std::string path = temp_file("unknown.ini", "[bed]\nwidth = 0.5\nwidht = 0.5\n");
  const std::string msg = error_of([&] { Settings(scenario_schema()).load_file(path); });
  fs::remove(path);
  EXPECT_NE(msg.find(path + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bed.widht"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bed.width"), std::string::npos) << msg;
}

TEST(Settings, OutOfRangeNamesKeyValueUnitAndRange) {
  const std::string path = temp_file("range.ini", "# a comment\n[contact]\ne = 1.5\n");
  const std::string msg = error_of([&] { Settings(scenario_schema()).load_file(path); });
  fs::remove(path);
  EXPECT_NE(msg.find(path + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("contact.e = 1.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, 1]"), std::string::npos) << msg;
}

TEST(Settings, NotANumberAndMissingRequiredAreNamed) {
  const std::string path = temp_file("nan.ini", "[bed]\nd = one_mm\n");
  EXPECT_NE(error_of([&] { Settings(scenario_schema()).load_file(path); }).find("bed.d = 'one_mm' is not a number"),
            std::string::npos);
  fs::remove(path);
  EXPECT_NE(error_of([&] { Settings(scenario_schema()).validate(); }).find("required key scenario.name"),
            std::string::npos);
}

TEST(Settings, CommandLineSetOverridesAndIsChecked) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_a_bubbling.ini").string());
  s.set("bed.n_particles=7500");
  EXPECT_EQ(s.integer("bed.n_particles"), 7500);
  EXPECT_EQ(s.origin("bed.n_particles"), "--set");
  EXPECT_NE(error_of([&] { s.set("bed.n_particles=-3"); }).find("outside the allowed range"), std::string::npos);
  EXPECT_NE(error_of([&] { s.set("bed.n_particles"); }).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(error_of([&] { s.set("run.t_ned=3"); }).find("unknown key 'run.t_ned'"), std::string::npos);
}

}  // namespace
}  // namespace spa::studies


namespace spa::studies {
namespace {

TEST(RunSetup, EveryScenarioAtEveryMagnificationBecomesASolverSetUp) {
  for (const char* name : {"group_a_homogeneous", "group_a_bubbling", "group_d_dry", "group_d_wet"}) {
    Settings s(scenario_schema());
    s.load_file((kScenarios / (std::string(name) + ".ini")).string());
    for (int m : {1, 3, 6}) {
      const RunSetup r = make_run_setup(s, SpaScaling{.m = m}, 1);
      EXPECT_EQ(r.bed.n, 270000 / (m * m)) << name << " m = " << m;  // 270,000 → 30,000 → 7,500
      EXPECT_DOUBLE_EQ(r.bed.d, m * s.real("bed.d"));
      EXPECT_DOUBLE_EQ(r.dem.material.k_n, m * m * m * 800.0) << "k' = m^3 k";
      EXPECT_DOUBLE_EQ(r.gas.depth, m * s.real("bed.d")) << "pseudo-2D depth = d'";
      EXPECT_GT(r.gas.nx, 0);
      EXPECT_LE(r.dem.dt, 0.1 * HookeContact(r.dem.material).contact_time(0.5 * sphere_mass(s.real("bed.rho_p"), r.bed.d)));
    }
  }
}

// The grids: the shipped scenarios give one physical mesh for every m (7 mm for the 1 mm
// Group D particles: 71 cells across the paper's 0.5 m at m = 1, 3 and 6); other physical
// sizes are refused when a cell cannot hold the footprint of the ladder's largest d' (6 mm
// at m = 6 for 1 mm: 5.32 mm); cell_size = 0 falls back to cell_over_d d' (4 d' gas, 2 d'
// analysis: coarser with m), the option a mesh study varies.
TEST(RunSetup, OnePhysicalMeshForEveryMagnification) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_dry.ini").string());
  for (int m : {1, 3, 6}) {
    const RunSetup r = make_run_setup(s, SpaScaling{.m = m}, 1);
    EXPECT_EQ(r.gas.nx, 71) << "0.5 m in cells of 7 mm, m = " << m;
    EXPECT_EQ(r.gas.ny, 214) << m;
    EXPECT_EQ(r.analysis_nx, 71) << "the bubbles are drawn on the fluid cells, m = " << m;
  }
  s.set("gas.cell_size=0.0125");
  s.set("analysis.cell_size=0.00625");
  for (int m : {1, 3, 6}) {
    const RunSetup r = make_run_setup(s, SpaScaling{.m = m}, 1);
    EXPECT_EQ(r.gas.nx, 40) << m;
    EXPECT_EQ(r.gas.ny, 120) << m;
    EXPECT_EQ(r.analysis_nx, 80) << m;
    EXPECT_EQ(r.analysis_ny, 240) << m;
  }
  s.set("gas.cell_size=0.005", "test.ini:3");
  EXPECT_NE(error_of([&] { make_run_setup(s, SpaScaling{.m = 1}, 1); })
                .find("test.ini:3: gas.cell_size = 0.005 m is smaller than the footprint 0.0053"),
            std::string::npos)
      << "refused at m = 1 too: the mesh must serve m = 6. " << error_of([&] { make_run_setup(s, SpaScaling{.m = 1}, 1); });
  s.set("gas.cell_size=0.006");
  s.set("analysis.cell_size=0.004");
  EXPECT_NE(error_of([&] { make_run_setup(s, SpaScaling{.m = 3}, 1); }).find("analysis.cell_size = 0.004 m"), std::string::npos);
  s.set("gas.cell_size=0");
  s.set("analysis.cell_size=0");
  const RunSetup m1 = make_run_setup(s, SpaScaling{.m = 1}, 1), m6 = make_run_setup(s, SpaScaling{.m = 6}, 1);
  EXPECT_EQ(m1.gas.nx, 125) << "0.5 m in cells of 4 mm";
  EXPECT_EQ(m6.gas.nx, 20) << "0.5 m in cells of 24 mm";
  EXPECT_EQ(m1.analysis_nx, 250);
  EXPECT_EQ(m6.analysis_nx, 41);
}

// The coupling's averaging length: one for every m, set by the ladder's largest d' (6 mm
// for the 1 mm Group D particles: at least 13.3 mm), and refused at m = 1 too.
TEST(RunSetup, OneBandwidthForEveryMagnificationWideEnoughForTheLargest) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_dry.ini").string());
  for (int m : {1, 3, 6}) {
    const RunSetup r = make_run_setup(s, SpaScaling{.m = m}, 1);
    EXPECT_EQ(r.coupling.bandwidth, 0.015) << "the scenario's, m = " << m;
    EXPECT_NO_THROW(check_coupling_bandwidth(s, r));
  }
  s.set("coupling.bandwidth=0.012", "test.ini:4");
  const RunSetup m1 = make_run_setup(s, SpaScaling{.m = 1}, 1);
  EXPECT_NE(error_of([&] { check_coupling_bandwidth(s, m1); })
                .find("test.ini:4: coupling.bandwidth = 0.012 m is too narrow for d' = 0.006 m at m = 6"),
            std::string::npos)
      << error_of([&] { check_coupling_bandwidth(s, m1); });
  EXPECT_NE(error_of([&] { check_coupling_bandwidth(s, m1); }).find("set it to at least 0.0133 m"), std::string::npos);
  EXPECT_NO_THROW(check_coupling_bandwidth(s, m1, 1)) << "a ladder of m = 1 alone needs 2.2 mm";
  s.set("coupling.bandwidth=0");
  EXPECT_NE(error_of([&] { check_coupling_bandwidth(s, make_run_setup(s, SpaScaling{.m = 6}, 1)); })
                .find("would see 0.382 of its own solid"),
            std::string::npos)
      << "the footprint alone: 38% of a 7 mm cell (0.5 x 1.5 m in 71 x 214 cells)";
  // A mesh that scales with d' (4 d' cells) keeps the footprint alone within the rule.
  s.set("gas.cell_size=0");
  EXPECT_NO_THROW(check_coupling_bandwidth(s, make_run_setup(s, SpaScaling{.m = 6}, 1)));
}

// The time step is not something the comparison varies: every m and arm of a scenario
// steps with the original pair's dt (a naive m = 6 pair's own t_c is 6^1.5 = 15 times longer).
TEST(RunSetup, TheMobilityExperimentIsOffUnlessItsRateIsSet) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_a_bubbling.ini").string());
  EXPECT_FALSE(make_run_setup(s, SpaScaling{.m = 1}, 1).coupling.mobility.active());
  s.set("mobility.rate=4000");
  s.set("mobility.from=0.5");
  const RunSetup r = make_run_setup(s, SpaScaling{.m = 1}, 1);
  EXPECT_EQ(r.coupling.mobility.rate, 4000.0);
  EXPECT_EQ(r.coupling.mobility.from, 0.5);
  EXPECT_EQ(r.coupling.mobility.noise, 0.0);
  s.set("mobility.noise=0.002");
  EXPECT_EQ(make_run_setup(s, SpaScaling{.m = 3}, 1).coupling.mobility.noise, 0.002);
  EXPECT_THROW(s.set("mobility.from=-1"), ParameterError);
  EXPECT_THROW(s.set("mobility.noise=-1"), ParameterError);
}

TEST(RunSetup, EveryBedOfAScenarioStepsWithTheOriginalTimeStep) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_dry.ini").string());
  const double dt = make_run_setup(s, SpaScaling{.m = 1}, 1).dem.dt;
  for (SpaMode mode : {SpaMode::spa, SpaMode::naive})
    for (int m : {3, 6}) {
      const RunSetup r = make_run_setup(s, SpaScaling{.m = m, .mode = mode}, 1);
      EXPECT_EQ(r.dem.dt, dt) << mode_name(mode) << " m = " << m;
      EXPECT_EQ(r.coupling.dem_substeps, 20) << "so the gas step is the same too";
    }
}

// cohesion.gap reaches the DEM as the ratio of the gap the law sees to the pair's gap, and
// cohesion.walls as wet or dry walls.
TEST(RunSetup, TheBridgeGapAndWetWallsAreScenarioKeys) {
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_wet.ini").string());
  EXPECT_EQ(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.gap_ratio, 1.0) << "default: representative";
  s.set("cohesion.gap=scaled");
  EXPECT_DOUBLE_EQ(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.gap_ratio, 1.0 / 3.0);
  EXPECT_EQ(make_run_setup(s, SpaScaling{.m = 1}, 1).dem.cohesion.gap_ratio, 1.0);
  EXPECT_FALSE(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.walls) << "default: dry walls";
  s.set("cohesion.walls=wet");
  EXPECT_TRUE(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.walls);
  s.set("cohesion.walls=damp", "wet.ini:10");
  EXPECT_NE(error_of([&] { make_run_setup(s, SpaScaling{.m = 3}, 1); }).find("wet.ini:10: cohesion.walls = 'damp'; allowed: dry, wet"),
            std::string::npos);
  s.set("cohesion.walls=dry");
  s.set("cohesion.gap=similar", "wet.ini:9");
  EXPECT_NE(error_of([&] { make_run_setup(s, SpaScaling{.m = 3}, 1); })
                .find("wet.ini:9: cohesion.gap: unknown bridge gap 'similar'; known: representative, scaled"),
            std::string::npos);
  s.set("cohesion.gap=representative");
  EXPECT_EQ(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.force_factor, 27.0) << "default: m3 pairs";
  s.set("cohesion.pair_bridges=m2");
  EXPECT_EQ(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.force_factor, 9.0);
  EXPECT_EQ(make_run_setup(s, SpaScaling{.m = 3}, 1).dem.cohesion.wall_force_factor, 27.0) << "the walls' rule is their own";
  s.set("cohesion.pair_bridges=m1", "wet.ini:11");
  EXPECT_NE(error_of([&] { make_run_setup(s, SpaScaling{.m = 3}, 1); })
                .find("wet.ini:11: cohesion.pair_bridges: unknown bridge stress rule 'm1'; known: m3, m2"),
            std::string::npos)
      << error_of([&] { make_run_setup(s, SpaScaling{.m = 3}, 1); });
}

TEST(RunSetup, InletTableAndBadValuesAreNamed) {
  const InletTable t = parse_inlet("0:0, 0.26:1.2, 3.23:1.2, 5.23:0", "test");
  EXPECT_NEAR(t.at(0.13), 0.6, 1e-12);
  EXPECT_NE(error_of([] { parse_inlet("0:0, 1.2", "f.ini:7"); }).find("f.ini:7: inlet.u0 point ' 1.2'"), std::string::npos);
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_dry.ini").string());
  s.set("coupling.drag=ergun_wenyu");
  EXPECT_NE(error_of([&] { make_run_setup(s, SpaScaling{.m = 3}, 1); }).find("unknown drag 'ergun_wenyu'"), std::string::npos);
}

// A preset's own options: the nightly is strict, the smoke is not; a wrong key is named.
TEST(StudyOptions, NightlyIsStrictAndBadKeysAreNamed) {
  EXPECT_TRUE(read_study_options(SPA_SOURCE_DIR "/studies/presets/nightly.ini").strict);
  EXPECT_FALSE(read_study_options(SPA_SOURCE_DIR "/studies/presets/smoke.ini").strict);
  EXPECT_FALSE(read_study_options("").strict) << "the paper's values: no preset file";
  const fs::path bad = fs::temp_directory_path() / ("spa_study_options_" + std::to_string(::getpid()) + ".ini");
  std::ofstream(bad) << "[study]\nstrict = yes\n";
  EXPECT_NE(error_of([&] { read_study_options(bad.string()); }).find(":2: study.strict = 'yes'; allowed: true, false"),
            std::string::npos);
  std::ofstream(bad) << "[study]\nstrickt = true\n";
  EXPECT_NE(error_of([&] { read_study_options(bad.string()); }).find("unknown key 'study.strickt'"), std::string::npos);
  std::ofstream(bad) << "[study]\ncontrols = naive, lazy\n";
  EXPECT_NE(error_of([&] { read_study_options(bad.string()); }).find(":2: study.controls: unknown control 'lazy'; known: naive, none"), std::string::npos)
      << error_of([&] { read_study_options(bad.string()); });
  fs::remove(bad);
}

// A study preset extends another: the base's keys and options first, then its own; a loop,
// a missing base and a magnification off the ladder are errors naming file and line.
TEST(StudyOptions, APresetExtendsItsBase) {
  const fs::path dir = fs::temp_directory_path() / ("spa_preset_base_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "base.ini") << "[study]\nstrict = true\ncontrols = naive\n[all.bed]\nn_particles = 100\n"
                                     "[group_d_dry.bed]\nwidth = 0.2\nheight = 0.6\n";
  std::ofstream(dir / "study.ini") << "[study]\nbase = base\nmagnifications = 6, 1\nscenarios = group_d_dry\n"
                                      "controls = none\n[group_d_dry.bed]\nwidth = 0.3\n";
  const StudyOptions o = read_study_options((dir / "study.ini").string());
  EXPECT_TRUE(o.strict) << "from the base";
  EXPECT_TRUE(o.controls.empty()) << "its own";
  EXPECT_EQ(o.magnifications, (std::vector<int>{1, 6})) << "in the ladder's order";
  EXPECT_EQ(o.scenarios, std::vector<std::string>{"group_d_dry"});
  EXPECT_EQ(preset_base((dir / "study.ini").string()), (dir / "base.ini").string());
  Settings s(scenario_schema());
  s.load_file((kScenarios / "group_d_dry.ini").string());
  s.load_preset((dir / "study.ini").string(), "group_d_dry", {"group_d_dry", "group_d_wet"});
  EXPECT_EQ(s.integer("bed.n_particles"), 100) << "the base's";
  EXPECT_EQ(s.real("bed.height"), 0.6) << "the base's";
  EXPECT_EQ(s.real("bed.width"), 0.3) << "its own over the base's";
  EXPECT_EQ(s.origin("bed.width"), (dir / "study.ini").string() + ":7");

  std::ofstream(dir / "a.ini") << "[study]\nbase = b\n";
  std::ofstream(dir / "b.ini") << "[study]\nbase = a.ini\n";
  EXPECT_NE(error_of([&] { read_study_options((dir / "a.ini").string()); }).find("study.base: presets extend each other in a loop"),
            std::string::npos);
  std::ofstream(dir / "c.ini") << "[study]\nbase = nightlly\n";
  EXPECT_NE(error_of([&] { read_study_options((dir / "c.ini").string()); }).find("c.ini:2: study.base = nightlly: "),
            std::string::npos);
  std::ofstream(dir / "d.ini") << "[study]\nmagnifications = 1, 2\n";
  EXPECT_NE(error_of([&] { read_study_options((dir / "d.ini").string()); })
                .find("d.ini:2: study.magnifications: '2' is not a magnification of the ladder 1, 3, 6"),
            std::string::npos);
  fs::remove_all(dir);
}

// Every shipped preset sets up every run it names (its scenarios x its magnifications), on
// grids the largest of its m can share; the mesh study's m = 1 beds get their finer cells.
TEST(StudyOptions, EveryShippedPresetSetsUpEveryRunItNames) {
  const fs::path presets = SPA_SOURCE_DIR "/studies/presets";
  std::vector<std::string> all;
  for (const auto& e : fs::directory_iterator(kScenarios))
    if (e.path().extension() == ".ini") all.push_back(e.path().stem().string());
  for (const char* shipped : {"paper", "nightly", "smoke"}) EXPECT_TRUE(fs::exists(presets / (std::string(shipped) + ".ini")));
  int checked = 0;
  for (const auto& e : fs::directory_iterator(presets)) {
    const StudyOptions o = read_study_options(e.path().string());
    const int largest = *std::max_element(o.magnifications.begin(), o.magnifications.end());
    for (const std::string& name : o.scenarios.empty() ? all : o.scenarios)
      for (int m : o.magnifications) {
        Settings s(scenario_schema());
        s.load_file((kScenarios / (name + ".ini")).string());
        s.load_preset(e.path().string(), name, all);
        const RunSetup r = make_run_setup(s, SpaScaling{.m = m}, 1, largest);
        EXPECT_NO_THROW(check_coupling_bandwidth(s, r, largest)) << e.path() << " " << name << " m = " << m;
        if (e.path().stem() == "bandwidth-wide") {
          EXPECT_EQ(r.coupling.bandwidth, name == "group_d_dry" ? 0.030 : 0.003) << name << ": twice the scenario's";
        }
        if (e.path().stem() == "stepped") {
          ASSERT_TRUE(r.stepped) << name;
          EXPECT_EQ(r.stepped->start, name == "group_d_dry" ? 0.6 : 0.5) << "after 0.4 s of bubbling";
        } else {
          EXPECT_FALSE(r.stepped) << e.path() << " " << name << ": the nightly and its studies ramp";
        }
        if (e.path().stem() == "mesh-fine" && name == "group_d_dry") {
          EXPECT_EQ(r.gas.nx, 40) << "0.14 m in 3.5 mm cells";
          EXPECT_EQ(r.analysis_nx, 20) << "the analysis grid stays the common one";
        }
        ++checked;
      }
  }
  // paper, nightly, smoke: 4 scenarios x 3 m; mesh-fine 2 x 1; wide 2 x 3; paper-width 1 x 2;
  // spring-2 and spring-20 1 x 3 each; bandwidth-wide and stepped 2 x 2 each.
  EXPECT_EQ(checked, 3 * 4 * 3 + 2 + 6 + 2 + 2 * 3 + 4 + 4);
}

// The control arms: the nightly runs the naive one, the smoke none; spa is what is tested,
// never its own control; "none" switches a preset's controls off.
TEST(StudyOptions, ControlArmsByName) {
  EXPECT_EQ(read_study_options(SPA_SOURCE_DIR "/studies/presets/nightly.ini").controls, std::vector<SpaMode>{SpaMode::naive});
  EXPECT_TRUE(read_study_options(SPA_SOURCE_DIR "/studies/presets/smoke.ini").controls.empty());
  EXPECT_EQ(parse_controls("naive", "--controls"), std::vector<SpaMode>{SpaMode::naive});
  EXPECT_EQ(parse_controls(" naive , naive ", "--controls"), std::vector<SpaMode>{SpaMode::naive}) << "once each";
  EXPECT_TRUE(parse_controls("none", "--controls").empty());
  EXPECT_TRUE(parse_controls("", "--controls").empty());
  EXPECT_NE(error_of([] { parse_controls("spa", "--controls"); }).find("spa is the model under test, not a control"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_controls("navie", "--controls"); }).find("--controls: unknown control 'navie'; known: naive, none"),
            std::string::npos) << error_of([] { parse_controls("navie", "--controls"); });
}

// Seeds as a count (what --seeds always took), a range or a list; the nightly runs three
// at every m and its naive control one.
TEST(StudyOptions, SeedsAsACountARangeOrAList) {
  EXPECT_EQ(parse_seeds("3", "--seeds"), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(parse_seeds("4-6", "--seeds"), (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(parse_seeds(" 4 - 6 ", "--seeds"), (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(parse_seeds("1, 5,9", "--seeds"), (std::vector<int>{1, 5, 9}));
  EXPECT_EQ(parse_seeds("7,", "--seeds"), std::vector<int>{7}) << "a list of one";
  EXPECT_NE(error_of([] { parse_seeds("6-4", "--seeds"); }).find("--seeds: the range 6-4 runs backwards"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seeds("1,1", "--seeds"); }).find("seed 1 is given twice"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seeds("0", "--seeds"); }).find("'0' is not a seed"), std::string::npos);
  EXPECT_NE(error_of([] { parse_seeds("two", "--seeds"); }).find("give a count N (seeds 1..N), a range A-B or a list A, B, C"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_seeds("", "--seeds"); }).find("no seed given"), std::string::npos);
  const StudyOptions nightly = read_study_options(SPA_SOURCE_DIR "/studies/presets/nightly.ini");
  EXPECT_EQ(nightly.seeds, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(nightly.control_seeds, std::vector<int>{1});
  EXPECT_EQ(read_study_options(SPA_SOURCE_DIR "/studies/presets/smoke.ini").seeds, std::vector<int>{1});
}

// The laws' parameters reach the schema from their declarations: defaults are the laws'
// own, and every cohesion law's parameters can be set (van_der_waals included).
TEST(RunSetup, LawParametersComeFromTheLawsDeclarations) {
  Settings s(scenario_schema());
  const ContactMaterial contact;
  EXPECT_EQ(s.real("contact.k_n"), contact.k_n);
  EXPECT_EQ(s.real("contact.e"), contact.e);
  EXPECT_EQ(s.real("contact.mu"), contact.mu);
  EXPECT_NEAR(s.real("contact.kt_over_kn"), contact.kt_over_kn, 1e-10) << "written to 10 digits";
  EXPECT_EQ(s.real("gas.mu_f"), GasConfig{}.mu_f);
  EXPECT_EQ(s.text("gas.mu_f"), "1.75e-5") << "as a scenario file spells it";
  EXPECT_EQ(s.real("cohesion.hamaker"), cohesion::CohesionParams{}.hamaker);

  s.load_file((kScenarios / "group_d_wet.ini").string());
  s.set("cohesion.model=van_der_waals");
  s.set("cohesion.hamaker=2e-19");
  s.set("contact.e=0.5");
  const RunSetup r = make_run_setup(s, SpaScaling{.m = 1}, 1);
  EXPECT_EQ(r.dem.cohesion.model, "van_der_waals");
  EXPECT_EQ(r.dem.cohesion.params.hamaker, 2e-19);
  EXPECT_EQ(r.dem.material.e, 0.5);
  EXPECT_NE(error_of([&] { s.set("cohesion.h_max_over_r=2"); }).find("cohesion.h_max_over_r = 2 is outside the allowed range (0, 1]"),
            std::string::npos);
}

}  // namespace
}  // namespace spa::studies
