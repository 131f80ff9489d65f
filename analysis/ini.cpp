#include "ini.hpp"

#include <boost/program_options.hpp>
#include <fstream>
#include <map>
#include <sstream>

#include "solver/params.hpp"

namespace po = boost::program_options;

namespace spa::analysis {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

namespace {

// Line of each "section.key" in INI text, for error messages (Boost's parser keeps none).
std::map<std::string, int> key_lines(const std::string& text) {
  std::map<std::string, int> lines;
  std::istringstream in(text);
  std::string line, section;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line.substr(0, line.find('#')));
    if (t.empty()) continue;
    if (t.front() == '[' && t.back() == ']') {
      section = trim(t.substr(1, t.size() - 2));
      continue;
    }
    const auto eq = t.find('=');
    if (eq != std::string::npos) lines[section.empty() ? trim(t.substr(0, eq)) : section + "." + trim(t.substr(0, eq))] = n;
  }
  return lines;
}

}  // namespace

std::vector<IniValue> read_ini_text(const std::string& text, const std::string& name) {
  const auto lines = key_lines(text);
  std::istringstream in(text);
  po::options_description none;
  po::parsed_options parsed(&none);
  try {
    parsed = po::parse_config_file(in, none, /*allow_unregistered=*/true);
  } catch (const po::error& e) {
    throw ParameterError(name + ": " + e.what());
  }
  std::vector<IniValue> out;
  for (const po::option& o : parsed.options) {
    const auto it = lines.find(o.string_key);
    out.push_back({o.string_key, o.value.empty() ? std::string() : trim(o.value.front()),
                   name + ":" + (it == lines.end() ? std::string("?") : std::to_string(it->second))});
  }
  return out;
}

std::vector<IniValue> read_ini_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError("cannot open '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return read_ini_text(text.str(), path);
}

}  // namespace spa::analysis
