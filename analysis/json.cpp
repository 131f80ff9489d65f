#include "json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace spa::analysis {

std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

namespace {

// Position just after `"key":` and any blanks, or npos.
std::size_t value_start(const std::string& json, const std::string& key) {
  const std::string pattern = "\"" + key + "\"";
  for (std::size_t at = json.find(pattern); at != std::string::npos; at = json.find(pattern, at + 1)) {
    std::size_t p = json.find_first_not_of(" \t\r\n", at + pattern.size());
    if (p == std::string::npos || json[p] != ':') continue;
    return json.find_first_not_of(" \t\r\n", p + 1);
  }
  return std::string::npos;
}

// The string starting at json[p] == '"'; p ends after the closing quote.
std::optional<std::string> read_string(const std::string& json, std::size_t& p) {
  if (p >= json.size() || json[p] != '"') return std::nullopt;
  std::string out;
  for (++p; p < json.size(); ++p) {
    const char c = json[p];
    if (c == '"') {
      ++p;
      return out;
    }
    if (c != '\\' || p + 1 >= json.size()) {
      out += c;
      continue;
    }
    const char e = json[++p];
    if (e == 'n') out += '\n';
    else if (e == 't') out += '\t';
    else if (e == 'r') out += '\r';
    else if (e == 'u' && p + 4 < json.size()) {
      out += static_cast<char>(std::strtol(json.substr(p + 1, 4).c_str(), nullptr, 16));
      p += 4;
    } else out += e;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> json_string_field(const std::string& json, const std::string& key) {
  std::size_t p = value_start(json, key);
  if (p == std::string::npos) return std::nullopt;
  return read_string(json, p);
}

std::optional<double> json_number_field(const std::string& json, const std::string& key) {
  const std::size_t p = value_start(json, key);
  if (p == std::string::npos) return std::nullopt;
  const char* begin = json.c_str() + p;
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;
  return v;
}

std::vector<std::string> json_string_array_field(const std::string& json, const std::string& key) {
  std::vector<std::string> out;
  std::size_t p = value_start(json, key);
  if (p == std::string::npos || json[p] != '[') return out;
  for (p = json.find_first_not_of(" \t\r\n,", p + 1); p != std::string::npos && json[p] == '"';
       p = json.find_first_not_of(" \t\r\n,", p)) {
    const auto s = read_string(json, p);
    if (!s) break;
    out.push_back(*s);
  }
  return out;
}

}  // namespace spa::analysis
