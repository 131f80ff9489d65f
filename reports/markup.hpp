#pragma once
// Text as the content of an HTML or XML element or attribute.

#include <string>

namespace spa::reports {

inline std::string escape_markup(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

}  // namespace spa::reports
