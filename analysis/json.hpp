#pragma once
// The little JSON the project writes and reads back (meta.json, study.json, verdicts.json):
// escaping for writing, and reading one top-level field of a flat object we wrote ourselves.
// Not a general parser: nested objects are not looked into, and a key is found by its first
// occurrence as "key":.

#include <optional>
#include <string>
#include <vector>

namespace spa::analysis {

// The text as the body of a JSON string (quotes, backslashes, control characters escaped).
std::string json_escape(const std::string& s);
// A JSON number; NaN and infinities (not JSON) as null.
std::string json_number(double v);

// The string value of "key" (unescaped), or nullopt when the key is absent or not a string.
std::optional<std::string> json_string_field(const std::string& json, const std::string& key);
// The number value of "key", or nullopt when absent, null or not a number.
std::optional<double> json_number_field(const std::string& json, const std::string& key);
// The strings of an array "key": ["a", "b"]; empty when absent.
std::vector<std::string> json_string_array_field(const std::string& json, const std::string& key);

}  // namespace spa::analysis
