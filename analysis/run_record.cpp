#include "run_record.hpp"

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "csv.hpp"
#include "solver/params.hpp"
#include "solver/registry.hpp"

namespace spa::analysis {

namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError("cannot read '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string timeseries_csv(const std::vector<TimeseriesRow>& rows) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "t,u0,dP,H_L,bed_height\n";
  for (const TimeseriesRow& r : rows) csv << r.t << ',' << r.u0 << ',' << r.dP << ',' << r.H_L << ',' << r.bed_height << '\n';
  return csv.str();
}

std::vector<TimeseriesRow> read_timeseries(const std::string& path) {
  const CsvColumns c = read_csv_columns(path, {"t", "u0", "dP", "H_L", "bed_height"});
  if (c.rows == 0) throw ParameterError(path + ": no data rows");
  std::vector<TimeseriesRow> rows(c.rows);
  for (std::size_t k = 0; k < c.rows; ++k)
    rows[k] = {c.values.at("t")[k], c.values.at("u0")[k], c.values.at("dP")[k], c.values.at("H_L")[k],
               c.values.at("bed_height")[k]};
  return rows;
}

std::string holds_csv(const std::vector<Hold>& holds) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "u0,t_start,t_end,t_steady,n,dP,dP_rms,drift,steady\n";
  for (const Hold& h : holds)
    csv << h.u0 << ',' << h.t_start << ',' << h.t_end << ',' << h.t_steady << ',' << h.n << ',' << h.dP << ','
        << h.dP_rms << ',' << h.drift << ',' << (h.steady ? 1 : 0) << '\n';
  return csv.str();
}

std::vector<Hold> read_holds(const std::string& path) {
  const CsvColumns c =
      read_csv_columns(path, {"u0", "t_start", "t_end", "t_steady", "n", "dP", "dP_rms", "drift", "steady"});
  if (c.rows == 0) throw ParameterError(path + ": no data rows");
  std::vector<Hold> holds(c.rows);
  const auto& v = c.values;
  for (std::size_t k = 0; k < c.rows; ++k)
    holds[k] = {.u0 = v.at("u0")[k], .t_start = v.at("t_start")[k], .t_end = v.at("t_end")[k],
                .t_steady = v.at("t_steady")[k], .n = static_cast<std::size_t>(v.at("n")[k]), .dP = v.at("dP")[k],
                .dP_rms = v.at("dP_rms")[k], .drift = v.at("drift")[k], .steady = v.at("steady")[k] != 0.0};
  return holds;
}

std::string RunId::folder_name() const {
  return std::string(mode_name(mode)) + "_m" + std::to_string(m) +
         (rotation == RotationFrom::representative ? "_rotation-representative" : "") + "_seed" + std::to_string(seed);
}

std::string RunId::path() const { return scenario + "/" + folder_name(); }

std::optional<RunId> RunId::parse(const std::string& scenario, const std::string& name) {
  static const std::regex pattern("([a-z]+)_m([0-9]+)(_rotation-representative)?_seed([0-9]+)");
  std::smatch m;
  if (!std::regex_match(name, m, pattern)) return std::nullopt;
  const auto mode = std::find_if(kSpaModes.begin(), kSpaModes.end(), [&](const SpaModeRow& r) { return r.name == m.str(1); });
  if (mode == kSpaModes.end()) return std::nullopt;
  return RunId{scenario, std::stoi(m[2]), mode->mode,
               m[3].matched ? RotationFrom::representative : RotationFrom::original, std::stoull(m[4])};
}

namespace {

using nlohmann::json;

json parse_json(const std::string& path) {
  json j;
  try {
    j = json::parse(read_text(path));
  } catch (const json::exception& e) {
    throw ParameterError(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw ParameterError(path + ": not a JSON object");
  return j;
}

// An optional field: its value, or `fallback` when it is absent or of another type (a
// record is never a reason to crash; a wrong schema reads as another schema).
template <class T>
T optional_field(const json& j, const char* key, T fallback) {
  try {
    return j.contains(key) ? j.at(key).get<T>() : fallback;
  } catch (const json::exception&) {
    return fallback;
  }
}

// A field of a record, or a clear error naming the file and the field.
template <class T>
T field(const json& j, const char* key, const std::string& path) {
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw ParameterError(path + ": no valid \"" + std::string(key) + "\" (a run record of schema " +
                         std::to_string(kRunRecordSchema) + " has one)");
  }
}

// The record's schema, which must be this build's: another version is not this code's.
int record_schema(const json& j, const std::string& path, const char* what) {
  const int schema = optional_field(j, "schema", 0);
  if (schema != kRunRecordSchema)
    throw ParameterError(path + ": " + what + " schema " + std::to_string(schema) + ", this build reads " +
                         std::to_string(kRunRecordSchema) + " (rerun the run to rewrite it)");
  return schema;
}

}  // namespace

std::string meta_json(const RunMeta& m) {
  const json j = {{"schema", m.schema},
                  {"scenario", m.id.scenario},
                  {"m", m.id.m},
                  {"mode", std::string(mode_name(m.id.mode))},
                  {"rotation", m.id.rotation == RotationFrom::representative ? "representative" : "original"},
                  {"seed", m.id.seed},
                  {"spa", m.spa},
                  {"build", m.build},
                  {"input_hash", m.input_hash},
                  {"inputs", m.inputs},
                  {"revision", m.revision},
                  {"host", m.host},
                  {"threads", m.threads},
                  {"resumed", m.resumed},
                  {"started", m.started},
                  {"finished", m.finished},
                  {"wall_s", m.wall_s},
                  {"dem_steps", m.dem_steps},
                  {"particles", m.particles},
                  {"dP_weight", m.dP_weight},
                  {"packing", {{"area_fraction", m.packing.area_fraction}, {"voidage", m.packing.voidage},
                               {"coordination", m.packing.coordination}, {"height", m.packing.height},
                               {"pour_time", m.packing.pour_time}}}};
  return j.dump(2) + "\n";
}

RunMeta read_meta(const std::string& path) {
  const json j = parse_json(path);
  RunMeta m;
  m.schema = record_schema(j, path, "run record");
  m.id.scenario = field<std::string>(j, "scenario", path);
  m.id.m = field<int>(j, "m", path);
  m.id.mode = find_by_name(kSpaModes, field<std::string>(j, "mode", path), "mode").mode;
  m.id.rotation = field<std::string>(j, "rotation", path) == "representative" ? RotationFrom::representative
                                                                               : RotationFrom::original;
  m.id.seed = field<std::uint64_t>(j, "seed", path);
  m.spa = field<std::string>(j, "spa", path);
  m.build = field<std::string>(j, "build", path);
  m.input_hash = field<std::string>(j, "input_hash", path);
  m.inputs = field<std::string>(j, "inputs", path);
  m.revision = field<std::string>(j, "revision", path);
  m.host = field<std::string>(j, "host", path);
  m.threads = field<int>(j, "threads", path);
  m.resumed = field<bool>(j, "resumed", path);
  m.started = field<std::string>(j, "started", path);
  m.finished = field<std::string>(j, "finished", path);
  m.wall_s = field<double>(j, "wall_s", path);
  m.dem_steps = field<std::int64_t>(j, "dem_steps", path);
  m.particles = field<long>(j, "particles", path);
  m.dP_weight = optional_field(j, "dP_weight", 0.0);  // runs recorded before it was: unknown
  if (j.contains("packing") && j["packing"].is_object()) {
    const json& k = j["packing"];
    m.packing = {optional_field(k, "area_fraction", 0.0), optional_field(k, "voidage", 0.0),
                 optional_field(k, "coordination", 0.0), optional_field(k, "height", 0.0),
                 optional_field(k, "pour_time", 0.0)};
  }
  return m;
}

bool meta_has_input_hash(const std::string& path, const std::string& input_hash) {
  if (!fs::exists(path)) return false;
  try {
    return read_meta(path).input_hash == input_hash;
  } catch (const ParameterError&) {
    return false;  // another schema, or a damaged record: not a finished run of these inputs
  }
}

std::string failure_json(const RunFailure& f) {
  const json j = {{"schema", f.schema}, {"build", f.build}, {"input_hash", f.input_hash}, {"error", f.error}, {"failed", f.failed}};
  return j.dump(2) + "\n";
}

RunFailure read_failure(const std::string& path) {
  const json j = parse_json(path);
  RunFailure f;
  f.schema = record_schema(j, path, "failure record");
  f.build = field<std::string>(j, "build", path);
  f.input_hash = field<std::string>(j, "input_hash", path);
  f.error = field<std::string>(j, "error", path);
  f.failed = field<std::string>(j, "failed", path);
  return f;
}

std::string study_json(const StudyRecord& q) {
  json j = {{"schema", q.schema}, {"preset", q.preset},     {"drag", q.drag},   {"cohesion", q.cohesion},
                  {"sets", q.sets},     {"jobs", q.jobs},         {"seeds", q.seeds}, {"control_seeds", q.control_seeds}, {"threads", q.threads},
                  {"host", q.host},     {"revision", q.revision}, {"build", q.build}, {"started", q.started},
                  {"finished", q.finished}, {"strict", q.strict}};
  j["controls"] = json::array();
  for (SpaMode c : q.controls) j["controls"].push_back(std::string(mode_name(c)));
  j["scenarios"] = q.scenarios;
  j["magnifications"] = q.magnifications;
  return j.dump(2) + "\n";
}

std::string seeds_text(const std::vector<int>& seeds) {
  if (seeds.empty()) return "-";
  bool consecutive = true;
  for (std::size_t k = 1; k < seeds.size(); ++k) consecutive = consecutive && seeds[k] == seeds[k - 1] + 1;
  if (consecutive && seeds.size() > 2) return std::to_string(seeds.front()) + "-" + std::to_string(seeds.back());
  std::string s;
  for (int seed : seeds) s += (s.empty() ? "" : ", ") + std::to_string(seed);
  return s;
}

std::optional<StudyRecord> read_study_record(const std::string& dir) {
  const std::string path = (fs::path(dir) / "study.json").string();
  if (!fs::exists(path)) return std::nullopt;
  const json j = parse_json(path);
  StudyRecord q;
  q.schema = optional_field(j, "schema", 0);
  q.preset = field<std::string>(j, "preset", path);
  q.drag = field<std::string>(j, "drag", path);
  q.cohesion = field<std::string>(j, "cohesion", path);
  q.sets = field<std::vector<std::string>>(j, "sets", path);
  q.jobs = field<int>(j, "jobs", path);
  if (j.contains("seeds") && j.at("seeds").is_number_integer())
    for (int s = 1; s <= j.at("seeds").get<int>(); ++s) q.seeds.push_back(s);
  else q.seeds = field<std::vector<int>>(j, "seeds", path);
  q.control_seeds = optional_field(j, "control_seeds", std::vector<int>{});
  q.threads = field<int>(j, "threads", path);
  q.host = field<std::string>(j, "host", path);
  q.revision = field<std::string>(j, "revision", path);
  q.build = optional_field(j, "build", std::string("unknown"));
  q.started = field<std::string>(j, "started", path);
  q.finished = field<std::string>(j, "finished", path);
  q.strict = optional_field(j, "strict", false);
  for (const std::string& c : optional_field(j, "controls", std::vector<std::string>{}))
    q.controls.push_back(find_by_name(kSpaModes, c, path + ": control").mode);
  q.scenarios = optional_field(j, "scenarios", std::vector<std::string>{});
  q.magnifications = optional_field(j, "magnifications", std::vector<int>{});
  return q;
}

std::string snapshot_file_name(const std::string& prefix, std::int64_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%04lld.vtk", prefix.c_str(), static_cast<long long>(index));
  return name;
}

std::vector<std::string> snapshot_files(const std::string& dir, const std::string& prefix) {
  const std::regex pattern(prefix + "_([0-9]+)\\.vtk");
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, pattern)) files.emplace_back(std::stol(m[1]), e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> out;
  for (const auto& [k, path] : files) out.push_back(path.string());
  return out;
}

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string host_name() {
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  return host;
}

}  // namespace spa::analysis
