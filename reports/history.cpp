#include "history.hpp"

#include <algorithm>
#include <filesystem>

#include "analysis/run_record.hpp"
#include "solver/params.hpp"

namespace spa::reports {

namespace fs = std::filesystem;

namespace {

bool is_set(const fs::path& dir) { return fs::exists(dir / "report" / "verdicts.json"); }

HistorySet read_set(const fs::path& dir) {
  const auto record = analysis::read_study_record(dir.string());
  if (!record) throw ParameterError(dir.string() + ": no study.json, so no date to place its verdicts at");
  return {dir.string(), record->finished.empty() ? record->started : record->finished, record->revision,
          read_verdicts_json((dir / "report" / "verdicts.json").string())};
}

}  // namespace

std::string set_label(const HistorySet& set) {
  std::string l = set.when.size() >= 16 ? set.when.substr(5, 11) : set.when;
  std::replace(l.begin(), l.end(), 'T', ' ');
  return l;
}

std::vector<HistorySet> load_history(const std::vector<std::string>& dirs) {
  std::vector<HistorySet> sets;
  for (const std::string& d : dirs) {
    if (is_set(d)) {
      sets.push_back(read_set(d));
      continue;
    }
    std::vector<fs::path> inner;
    if (fs::is_directory(d))
      for (const fs::directory_entry& e : fs::directory_iterator(d))
        if (e.is_directory() && is_set(e.path())) inner.push_back(e.path());
    if (inner.empty()) throw ParameterError(d + ": neither a results folder with report/verdicts.json nor a folder of them");
    for (const fs::path& p : inner) sets.push_back(read_set(p));
  }
  // ISO 8601 in UTC sorts as text; ties keep the order given.
  std::stable_sort(sets.begin(), sets.end(), [](const HistorySet& a, const HistorySet& b) { return a.when < b.when; });
  return sets;
}

std::vector<Series> history_series(const std::vector<HistorySet>& sets) {
  std::vector<Series> out;
  for (std::size_t k = 0; k < sets.size(); ++k)
    for (const RecordedVerdict& v : sets[k].verdicts) {
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const Series& s) { return s.band == v.band && s.arm == v.arm && s.m == v.m; });
      if (it == out.end()) {
        out.push_back({v.band, v.arm, v.units, v.band_text, v.m, v.low, v.high, std::vector<const RecordedVerdict*>(sets.size())});
        it = out.end() - 1;
      }
      it->points[k] = &v;
      it->low = v.low, it->high = v.high, it->band_text = v.band_text;  // the newest set's band
    }
  return out;
}

}  // namespace spa::reports
