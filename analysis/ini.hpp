#pragma once
// INI text (scenario, preset and band files, the inputs a run records in meta.json), read
// with Boost.Program_options' config-file parser: every assignment "section.key = value"
// with the file and line it stands on, so an error can point at the line to fix. What the
// keys mean is the reader's business (studies/settings.hpp checks them against a schema).

#include <string>
#include <vector>

namespace spa::analysis {

// One assignment of an INI file, with where it stands.
struct IniValue {
  std::string key;     // "section.key" (preset files: "scenario.section.key")
  std::string value;   // trimmed
  std::string origin;  // "file:line"
};

// Every assignment, in file order. `name` is the file name in the origins. Throws
// ParameterError for a file that cannot be opened or parsed.
std::vector<IniValue> read_ini_text(const std::string& text, const std::string& name);
std::vector<IniValue> read_ini_file(const std::string& path);

// " \t\r" stripped from both ends.
std::string trim(const std::string& s);

}  // namespace spa::analysis
