#include "run_record.hpp"

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "csv.hpp"
#include "json.hpp"
#include "solver/params.hpp"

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

std::string meta_json(const RunMeta& m) {
  std::ostringstream js;
  js << "{\n  \"scenario\": \"" << json_escape(m.scenario) << "\",\n  \"spa\": \"" << m.spa
     << "\",\n  \"seed\": " << m.seed << ",\n  \"input_hash\": \"" << m.input_hash << "\",\n  \"inputs\": \""
     << json_escape(m.inputs) << "\",\n  \"revision\": \"" << m.revision << "\",\n  \"host\": \"" << json_escape(m.host)
     << "\",\n  \"threads\": " << m.threads << ",\n  \"resumed\": " << (m.resumed ? "true" : "false")
     << ",\n  \"started\": \"" << m.started << "\",\n  \"finished\": \"" << m.finished << "\",\n  \"wall_s\": "
     << m.wall_s << ",\n  \"dem_steps\": " << m.dem_steps << ",\n  \"particles\": " << m.particles << "\n}\n";
  return js.str();
}

RunMeta read_meta(const std::string& path) {
  const std::string js = read_text(path);
  RunMeta m;
  m.scenario = json_string_field(js, "scenario").value_or("");
  m.spa = json_string_field(js, "spa").value_or("");
  m.input_hash = json_string_field(js, "input_hash").value_or("");
  m.inputs = json_string_field(js, "inputs").value_or("");
  m.revision = json_string_field(js, "revision").value_or("unknown");
  m.host = json_string_field(js, "host").value_or("unknown");
  m.started = json_string_field(js, "started").value_or("");
  m.finished = json_string_field(js, "finished").value_or("");
  m.seed = static_cast<std::uint64_t>(json_number_field(js, "seed").value_or(1));
  m.threads = static_cast<int>(json_number_field(js, "threads").value_or(0));
  m.wall_s = json_number_field(js, "wall_s").value_or(0.0);
  m.dem_steps = static_cast<std::int64_t>(json_number_field(js, "dem_steps").value_or(0));
  m.particles = static_cast<long>(json_number_field(js, "particles").value_or(0));
  return m;
}

bool meta_has_input_hash(const std::string& path, const std::string& input_hash) {
  if (!fs::exists(path)) return false;
  return read_text(path).find("\"input_hash\": \"" + input_hash + "\"") != std::string::npos;
}

std::string study_json(const StudyRecord& q) {
  std::ostringstream js;
  js << "{\n  \"preset\": \"" << json_escape(q.preset) << "\",\n  \"drag\": \"" << json_escape(q.drag)
     << "\",\n  \"cohesion\": \"" << json_escape(q.cohesion) << "\",\n  \"sets\": [";
  for (std::size_t k = 0; k < q.sets.size(); ++k) js << (k ? ", " : "") << '"' << json_escape(q.sets[k]) << '"';
  js << "],\n  \"jobs\": " << q.jobs << ",\n  \"seeds\": " << q.seeds << ",\n  \"threads\": " << q.threads
     << ",\n  \"host\": \"" << json_escape(q.host) << "\",\n  \"revision\": \"" << q.revision << "\",\n  \"started\": \""
     << q.started << "\",\n  \"finished\": \"" << q.finished << "\"\n}\n";
  return js.str();
}

std::optional<StudyRecord> read_study_record(const std::string& dir) {
  const fs::path path = fs::path(dir) / "study.json";
  if (!fs::exists(path)) return std::nullopt;
  const std::string js = read_text(path.string());
  StudyRecord q;
  q.preset = json_string_field(js, "preset").value_or("");
  q.drag = json_string_field(js, "drag").value_or("");
  q.cohesion = json_string_field(js, "cohesion").value_or("");
  q.revision = json_string_field(js, "revision").value_or("unknown");
  q.host = json_string_field(js, "host").value_or("unknown");
  q.started = json_string_field(js, "started").value_or("");
  q.finished = json_string_field(js, "finished").value_or("");
  q.threads = static_cast<int>(json_number_field(js, "threads").value_or(0));
  q.jobs = static_cast<int>(json_number_field(js, "jobs").value_or(0));
  q.seeds = static_cast<int>(json_number_field(js, "seeds").value_or(0));
  q.sets = json_string_array_field(js, "sets");
  return q;
}

std::string run_folder_name(bool naive, int m, std::uint64_t seed) {
  return (naive ? "naive_m" : "spa_m") + std::to_string(m) + "_seed" + std::to_string(seed);
}

std::optional<RunFolderName> parse_spa_run_folder(const std::string& name) {
  static const std::regex pattern("spa_m([0-9]+)_seed([0-9]+)");
  std::smatch m;
  if (!std::regex_match(name, m, pattern)) return std::nullopt;
  return RunFolderName{std::stoi(m[1]), std::stoi(m[2])};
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
