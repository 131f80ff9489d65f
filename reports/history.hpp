#pragma once
// The history of the nightly: several result sets' verdicts side by side in time, so that a
// regression shows as a step in a line. A set is a results folder with report/verdicts.json
// (what its report judged then, not judged again by this build) and study.json (when it
// ran); a folder without report/ is read as a folder of such sets.

#include <string>
#include <vector>

#include "verdicts.hpp"

namespace spa::reports {

struct HistorySet {
  std::string dir;
  std::string when;      // study.json's finished time (else started), UTC, ISO 8601
  std::string revision;  // study.json's
  std::vector<RecordedVerdict> verdicts;
};

// "12-17 20:29": a set's column and axis label (its `when`, month to minute).
std::string set_label(const HistorySet& set);

// The sets of `dirs` (each a set or a folder of sets), oldest first. Throws ParameterError
// for a folder that holds no set, and for a set without study.json.
std::vector<HistorySet> load_history(const std::vector<std::string>& dirs);

// One line of the trend: a band at one arm and m.
struct Series {
  std::string band, arm, units, band_text;
  int m = 1;
  double low = 0.0, high = 0.0;       // the newest set's band
  std::vector<const RecordedVerdict*> points;  // one per set, nullptr where the set lacks it
};
std::vector<Series> history_series(const std::vector<HistorySet>& sets);

}  // namespace spa::reports
