// The results folder contract: a RunId maps to a folder name and back for every field; the
// run record (meta.json, study.json) reads back what was written, and a record of another
// schema, or a damaged one, is not taken for a finished run.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/run_record.hpp"
#include "solver/params.hpp"
#include "tests/scratch.hpp"

namespace spa::analysis {
namespace {

namespace fs = std::filesystem;

TEST(RunId, EveryFieldSurvivesTheFolderName) {
  for (int m : {1, 3, 6, 12})
    for (SpaMode mode : {SpaMode::spa, SpaMode::naive})
      for (RotationFrom rotation : {RotationFrom::original, RotationFrom::representative})
        for (std::uint64_t seed : {1ull, 7ull, 123456789012ull}) {
          const RunId id{"group_d_wet", m, mode, rotation, seed};
          const std::optional<RunId> back = RunId::parse("group_d_wet", id.folder_name());
          ASSERT_TRUE(back) << id.folder_name();
          EXPECT_EQ(*back, id) << id.folder_name();
          EXPECT_EQ(id.path(), "group_d_wet/" + id.folder_name());
        }
}

TEST(RunId, TheDefaultRunKeepsItsFolderAndOtherArmsGetTheirOwn) {
  EXPECT_EQ((RunId{"s", 3, SpaMode::spa, RotationFrom::original, 1}).folder_name(), "spa_m3_seed1");
  EXPECT_EQ((RunId{"s", 6, SpaMode::naive, RotationFrom::original, 2}).folder_name(), "naive_m6_seed2");
  EXPECT_EQ((RunId{"s", 3, SpaMode::spa, RotationFrom::representative, 1}).folder_name(),
            "spa_m3_rotation-representative_seed1");
  for (const char* junk : {"beds", "report", "spa_m3", "spa_m_seed1", "lazy_m3_seed1", "spa_m3_seed1.old"})
    EXPECT_FALSE(RunId::parse("s", junk)) << junk;
}

TEST(RunMeta, ReadsBackWhatWasWritten) {
  const spa::testing::ScratchDir dir("spa_run_record");
  RunMeta m;
  m.id = {"group_a_bubbling", 6, SpaMode::naive, RotationFrom::representative, 3};
  m.spa = "naive m=6 rotation=representative";
  m.build = "abc123+def456";
  m.input_hash = "0123456789abcdef";
  m.inputs = "[bed]\nd = 1e-4\n# a \"quoted\" comment\\\n";
  m.revision = "abc123-dirty";
  m.host = "node 7";
  m.started = "2026-12-16T10:00:00Z";
  m.finished = "2026-12-16T11:00:00Z";
  m.threads = 16;
  m.resumed = true;
  m.wall_s = 3601.25;
  m.dem_steps = 123456789012;
  m.particles = 270000;
  m.dP_weight = 2013.5;
  m.packing = {.area_fraction = 0.83, .voidage = 0.4467, .coordination = 3.6, .height = 0.125};
  const fs::path path = dir.path() / "meta.json";
  std::ofstream(path) << meta_json(m);
  const RunMeta r = read_meta(path.string());
  EXPECT_EQ(r.id, m.id);
  EXPECT_EQ(r.spa, m.spa);
  EXPECT_EQ(r.build, m.build);
  EXPECT_EQ(r.input_hash, m.input_hash);
  EXPECT_EQ(r.inputs, m.inputs);
  EXPECT_EQ(r.revision, m.revision);
  EXPECT_EQ(r.host, m.host);
  EXPECT_EQ(r.started, m.started);
  EXPECT_EQ(r.finished, m.finished);
  EXPECT_EQ(r.threads, m.threads);
  EXPECT_EQ(r.resumed, m.resumed);
  EXPECT_EQ(r.wall_s, m.wall_s);
  EXPECT_EQ(r.dem_steps, m.dem_steps);
  EXPECT_EQ(r.particles, m.particles);
  EXPECT_EQ(r.dP_weight, m.dP_weight);
  EXPECT_EQ(r.packing.area_fraction, m.packing.area_fraction);
  EXPECT_EQ(r.packing.voidage, m.packing.voidage);
  EXPECT_EQ(r.packing.coordination, m.packing.coordination);
  EXPECT_EQ(r.packing.height, m.packing.height);
  EXPECT_TRUE(meta_has_input_hash(path.string(), "0123456789abcdef"));
  EXPECT_FALSE(meta_has_input_hash(path.string(), "0123456789abcde")) << "a prefix is not the hash";
  EXPECT_FALSE(meta_has_input_hash((dir.path() / "absent.json").string(), "0123456789abcdef"));
}

TEST(RunMeta, ARecordOfAnotherSchemaOrADamagedOneIsNotAFinishedRun) {
  const spa::testing::ScratchDir dir("spa_run_record_old");
  // What the first runner wrote (no schema): its hash must not make today's run skip.
  const fs::path old = dir.path() / "old.json";
  std::ofstream(old) << "{\n  \"scenario\": \"s\",\n  \"input_hash\": \"0123456789abcdef\"\n}\n";
  EXPECT_FALSE(meta_has_input_hash(old.string(), "0123456789abcdef"));
  try {
    read_meta(old.string());
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("schema 0"), std::string::npos) << e.what();
  }
  const fs::path cut = dir.path() / "cut.json";
  std::ofstream(cut) << meta_json(RunMeta{}).substr(0, 40);
  EXPECT_FALSE(meta_has_input_hash(cut.string(), ""));
  EXPECT_THROW(read_meta(cut.string()), ParameterError);
  // Valid JSON that is no record: stale, and an error that names the file, not a crash.
  for (const char* text : {"[1, 2]", "{\"schema\": \"two\", \"input_hash\": \"x\"}", "{\"schema\": 2, \"m\": \"three\"}"}) {
    const fs::path odd = dir.path() / "odd.json";
    std::ofstream(odd) << text;
    EXPECT_FALSE(meta_has_input_hash(odd.string(), "x")) << text;
    EXPECT_THROW(read_meta(odd.string()), ParameterError) << text;
  }
}

TEST(StudyRecord, ReadsBackWhatWasWritten) {
  const spa::testing::ScratchDir dir("spa_study_record");
  EXPECT_FALSE(read_study_record(dir.path().string())) << "no study.json";
  const StudyRecord q{.preset = "nightly", .drag = "di_felice", .cohesion = "", .host = "h", .revision = "r",
                      .build = "b", .started = "s", .finished = "f", .sets = {"a.b=1", "c.d=\"2\""},
                      .jobs = 2, .seeds = {4, 5, 6}, .control_seeds = {4}, .threads = 16, .strict = true, .controls = {SpaMode::naive},
                      .scenarios = {"group_d_dry", "group_a_bubbling"}, .magnifications = {1, 6}};
  std::ofstream(dir.path() / "study.json") << study_json(q);
  const std::optional<StudyRecord> r = read_study_record(dir.path().string());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->preset, q.preset);
  EXPECT_EQ(r->drag, q.drag);
  EXPECT_EQ(r->build, q.build);
  EXPECT_EQ(r->sets, q.sets);
  EXPECT_EQ(r->jobs, 2);
  EXPECT_EQ(r->seeds, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(r->control_seeds, std::vector<int>{4});
  EXPECT_EQ(seeds_text(r->seeds), "4-6");
  EXPECT_EQ(seeds_text({1, 5, 9}), "1, 5, 9");
  EXPECT_EQ(r->threads, 16);
  EXPECT_TRUE(r->strict);
  EXPECT_EQ(r->controls, std::vector<SpaMode>{SpaMode::naive});
  EXPECT_EQ(r->scenarios, q.scenarios);
  EXPECT_EQ(r->magnifications, q.magnifications);
  // A record of when seeds were a count: seeds 1..N.
  std::string old = study_json(q);
  old.replace(old.find("\"seeds\": ["), old.find(']', old.find("\"seeds\": [")) - old.find("\"seeds\": [") + 1, "\"seeds\": 2");
  std::ofstream(dir.path() / "study.json") << old;
  EXPECT_EQ(read_study_record(dir.path().string())->seeds, (std::vector<int>{1, 2})) << old;
  std::ofstream(dir.path() / "study.json") << "{\"schema\": 2, \"controls\": [\"lazy\"]}";
  EXPECT_THROW(read_study_record(dir.path().string()), ParameterError) << "an unknown control";
}

TEST(RunFailure, ReadsBackWhatWasWrittenAndRefusesOtherRecords) {
  const spa::testing::ScratchDir dir("spa_run_failure");
  const RunFailure f{.build = "b", .input_hash = "0123", .error = "DEM blow-up at t = 0.03 s: an \"overlap\"",
                     .failed = "2026-12-17T03:00:00Z"};
  const fs::path path = dir.path() / "failed.json";
  std::ofstream(path) << failure_json(f);
  const RunFailure r = read_failure(path.string());
  EXPECT_EQ(r.build, f.build);
  EXPECT_EQ(r.input_hash, f.input_hash);
  EXPECT_EQ(r.error, f.error);
  EXPECT_EQ(r.failed, f.failed);
  std::ofstream(path) << meta_json(RunMeta{});
  EXPECT_THROW(read_failure(path.string()), ParameterError) << "a meta.json is not a failure";
}

}  // namespace
}  // namespace spa::analysis
