#pragma once
// JSON text written by hand where a table is printed line by line (verdicts.json, the
// commands' --json output): escaping and numbers. The run record (meta.json, study.json)
// is written and read with nlohmann-json (run_record.cpp).

#include <string>

namespace spa::analysis {

// The text as the body of a JSON string (quotes, backslashes, control characters escaped).
std::string json_escape(const std::string& s);
// A JSON number; NaN and infinities (not JSON) as null.
std::string json_number(double v);

}  // namespace spa::analysis
