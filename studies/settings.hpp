#pragma once
// Scenario and preset files: INI sections, read with Boost.Program_options' config-file
// parser, against a schema that declares every key (type, SI unit, default or required,
// allowed range). Unknown keys, values that are not numbers, values out of range and
// missing required keys are errors that name the file, the line, the key, the value and
// what is allowed. Later files and `--set section.key=value` override earlier values; each
// value remembers where it was set, so an error points at the line to fix.

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/ini.hpp"
#include "solver/params.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::studies {

enum class ValueType { real, integer, text };

struct KeyDecl {
  std::string_view key;            // "section.name"
  ValueType type;
  std::string_view unit;           // SI unit, "" when dimensionless or text
  std::string_view default_value;  // "" = required
  Interval range;                  // numbers only
  std::string_view description;
};

class Settings {
 public:
  explicit Settings(std::span<const KeyDecl> schema);

  // Reads an INI file; its values override those already set. Throws ParameterError.
  void load_file(const std::string& path);
  // The same from INI text (e.g. the inputs a run recorded in its meta.json).
  void load_text(const std::string& text, const std::string& name);
  // A preset file: keys <scenario>.<section>.<key> apply to that scenario, all.<section>.<key>
  // to every one (a scenario's own keys win over all.*); study.<key> are the matrix's own
  // options (read_study_options), not scenario keys. A preset with study.base = P extends
  // preset P (its keys first, then this file's). `scenarios` are the known names; a key
  // for any other is an error. Throws ParameterError naming file and line.
  void load_preset(const std::string& path, const std::string& scenario, const std::vector<std::string>& scenarios);
  // "section.key=value", e.g. from --set. Throws ParameterError.
  void set(const std::string& assignment, const std::string& origin = "--set");
  // Every required key present and every value of its type and in its range.
  void validate() const;

  double real(std::string_view key) const;
  long integer(std::string_view key) const;
  const std::string& text(std::string_view key) const;
  // Where a key's value came from: "file:line", "--set" or "default".
  const std::string& origin(std::string_view key) const;

  // All keys with their current values as an INI file, each with its unit, range and
  // description as a comment; load_file of it reproduces these settings.
  std::string write() const;

 private:
  struct Entry {
    std::string value;
    std::string origin;
  };
  void load(const std::vector<analysis::IniValue>& values);
  const KeyDecl& decl(std::string_view key, const std::string& origin) const;
  void check(const KeyDecl& d, const Entry& e) const;
  const Entry& entry(std::string_view key) const;

  std::span<const KeyDecl> schema_;
  std::map<std::string, Entry, std::less<>> values_;
};

// A preset's options for the matrix as a whole ([study] section), each overridden by the
// `all` option of the same name: strict = true makes an INCONCLUSIVE verdict fail the run;
// controls = naive adds the control arms at every m > 1 (both the nightly's settings);
// scenarios and magnifications (comma-separated) narrow the matrix, as the studies of one
// confounder do (a mesh study runs m = 1 only). base = P: start from preset P's options
// (a name in the same folder, or a file relative to it). Unknown keys are errors.
struct StudyOptions {
  bool strict = false;
  std::vector<SpaMode> controls;
  std::vector<std::string> scenarios;  // empty: every scenario of the folder
  std::vector<int> magnifications{kPaperMagnifications.begin(), kPaperMagnifications.end()};
  std::string banner;  // what the report says first of a study on this preset ("" = nothing)
  std::vector<int> seeds{1};      // seeds = 3 (1..3), 4-6 or 1, 5, 9
  std::vector<int> control_seeds;  // control_seeds = ...: the control arms' (empty: `seeds`)
};
StudyOptions read_study_options(const std::string& preset_path);

// The file of a preset given by name (a shipped one, studies/presets/NAME.ini) or as a path
// to an .ini file; "" for "" and "paper" (the scenario files' own values). Throws
// ParameterError for a preset that does not exist.
std::string preset_file(const std::string& preset);

// The preset a preset extends (its study.base, resolved), or "" when it extends none.
std::string preset_base(const std::string& preset_path);

// Seeds: "N" is seeds 1..N (a count, as --seeds always took it), "A-B" the range, "A, B, C"
// the list; each seed >= 1 and at most 1000, each once, in the order given. ParameterError
// naming `origin` otherwise.
std::vector<int> parse_seeds(const std::string& text, const std::string& origin);

// "1, 3, 6": magnifications of the ladder (solver/spa/scaling.hpp), in its order, each once;
// ParameterError naming `origin` for any other.
std::vector<int> parse_magnifications(const std::string& list, const std::string& origin);
// "group_d_dry, group_a_bubbling": the names, trimmed (the matrix checks them).
std::vector<std::string> parse_scenario_list(const std::string& list);

// "naive" (a comma-separated list of the modes of solver/spa/scaling.hpp other than spa),
// or "none" / "" for no control arm. Throws ParameterError naming `origin`.
std::vector<SpaMode> parse_controls(const std::string& list, const std::string& origin);

}  // namespace spa::studies
