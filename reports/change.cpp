#include "change.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "analysis/seed_statistics.hpp"

namespace spa::reports {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZ80 = 0.8416;  // the standard normal's 80% quantile: power 0.8

double mean(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}


void decide(QuantityChange& c) {
  c.change = c.low > 0.0 || c.high < 0.0 ? Change::changed : Change::not_detected;
}

// Values of one quantity by seed (finite ones only).
using BySeed = std::map<int, double>;

std::vector<double> values(const BySeed& x) {
  std::vector<double> out;
  for (const auto& [seed, v] : x) out.push_back(v);
  return out;
}

// The same seeds on both sides: the same pour, so each seed's B − A is one draw with the
// packing's scatter taken out; Student's t over the pairs.
bool paired(QuantityChange& c, const BySeed& a, const BySeed& b) {
  if (a.size() < 2 || a.size() != b.size()) return false;
  std::vector<double> d;
  for (const auto& [seed, v] : a) {
    const auto it = b.find(seed);
    if (it == b.end()) return false;
    d.push_back(it->second - v);
  }
  const double n = static_cast<double>(d.size()), m = mean(d);
  double ss = 0.0;
  for (double x : d) ss += (x - m) * (x - m);
  const double se = std::sqrt(ss / (n - 1.0) / n), t = analysis::t_quantile_975(static_cast<int>(d.size()) - 1);
  c.diff = m, c.low = m - t * se, c.high = m + t * se, c.detectable = (t + kZ80) * se;
  c.paired = true;
  decide(c);
  return true;
}

// B − A over the seeds: paired where both sides hold the same seeds, else Welch's; or why it
// cannot be told.
void seed_difference(QuantityChange& c, const BySeed& a_seeds, const BySeed& b_seeds) {
  const std::vector<double> a = values(a_seeds), b = values(b_seeds);
  c.seeds_a = static_cast<int>(a.size()), c.seeds_b = static_cast<int>(b.size());
  c.a = mean(a), c.b = mean(b);
  c.diff = c.low = c.high = c.detectable = kNaN;
  if (paired(c, a_seeds, b_seeds)) return;
  const std::optional<analysis::SeedEstimate> e = analysis::unpaired_difference(b, a);
  if (!e) {
    c.change = Change::cannot_tell;
    c.why = "fewer than 2 seeds with a value on a side (A " + std::to_string(a.size()) + ", B " + std::to_string(b.size()) + ")";
    return;
  }
  c.diff = e->value, c.low = e->low, c.high = e->high;
  const double t = analysis::t_quantile_975(std::max(1, static_cast<int>(std::floor(e->dof))));
  c.detectable = (t + kZ80) * (e->high - e->value) / t;
  decide(c);
}

// Two values measured on every seed at once, each with its 95% interval.
void from_intervals(QuantityChange& c, const Verdict& a, const Verdict& b) {
  c.seeds_a = static_cast<int>(a.seeds.size()), c.seeds_b = static_cast<int>(b.seeds.size());
  c.a = a.value, c.b = b.value;
  c.diff = b.value - a.value;
  const double ha = 0.5 * (a.ci_high - a.ci_low), hb = 0.5 * (b.ci_high - b.ci_low);
  const double half = std::sqrt(ha * ha + hb * hb);
  c.low = c.diff - half, c.high = c.diff + half;
  c.detectable = (1.96 + kZ80) * half / 1.96;
  decide(c);
}

std::string number(double v, const char* format) {
  char b[40];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

BySeed samples_by_seed(const Verdict& v) {
  BySeed out;
  for (std::size_t k = 0; k < v.samples.size() && k < v.seeds.size(); ++k)
    if (std::isfinite(v.samples[k])) out[v.seeds[k]] = v.samples[k];
  return out;
}

}  // namespace

const char* change_name(Change c) {
  switch (c) {
    case Change::changed: return "changed";
    case Change::not_detected: return "no change detected";
    case Change::cannot_tell: return "cannot tell";
  }
  return "?";
}

std::vector<QuantityChange> metric_changes(const std::vector<analysis::MetricRow>& a,
                                           const std::vector<analysis::MetricRow>& b) {
  using Key = std::tuple<std::string, int, std::string>;
  std::vector<Key> order;
  std::map<Key, std::pair<BySeed, BySeed>> by_seed;
  std::map<Key, std::string> units;
  for (const auto* rows : {&a, &b})
    for (const analysis::MetricRow& r : *rows) {
      const Key k{r.scenario, r.m, r.name};
      if (!by_seed.count(k)) order.push_back(k), units[k] = r.units;
      if (std::isfinite(r.value)) (rows == &a ? by_seed[k].first : by_seed[k].second)[r.seed] = r.value;
    }
  std::vector<QuantityChange> out;
  for (const Key& k : order) {
    QuantityChange c;
    std::tie(c.scenario, c.m, c.name) = k;
    c.units = units[k];
    seed_difference(c, by_seed[k].first, by_seed[k].second);
    out.push_back(c);
  }
  return out;
}

std::vector<BandChange> band_changes(const std::vector<Verdict>& a, const std::vector<Verdict>& b) {
  std::vector<BandChange> out;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
    BandChange c;
    c.a = &a[k], c.b = &b[k];
    c.value.scenario = a[k].band.scenario, c.value.name = a[k].band.id, c.value.units = a[k].band.units, c.value.m = a[k].m;
    c.lost_pass = !a[k].control() && a[k].status == Status::pass && b[k].status == Status::fail;
    const bool intervals = std::isfinite(a[k].ci_low) && std::isfinite(a[k].ci_high) && std::isfinite(b[k].ci_low) &&
                           std::isfinite(b[k].ci_high);
    if (!a[k].across_seeds && !b[k].across_seeds) {
      seed_difference(c.value, samples_by_seed(a[k]), samples_by_seed(b[k]));
    } else if (intervals) {
      from_intervals(c.value, a[k], b[k]);
    } else {
      c.value.a = a[k].value, c.value.b = b[k].value;
      c.value.diff = c.value.low = c.value.high = c.value.detectable = kNaN;
      c.value.seeds_a = static_cast<int>(a[k].seeds.size()), c.value.seeds_b = static_cast<int>(b[k].seeds.size());
      c.value.why = "its value has no interval on a side (a p-value, or not measured): compare the verdicts";
    }
    out.push_back(c);
  }
  return out;
}

std::string change_text(const QuantityChange& c) {
  const std::string units = c.units == "-" || c.units.empty() ? "" : " " + c.units;
  if (c.change == Change::cannot_tell) return "cannot tell: " + c.why;
  return number(c.diff, "%+.4g") + " [" + number(c.low, "%+.3g") + ", " + number(c.high, "%+.3g") + "]" + units +
         (c.paired ? " (paired by seed)" : "") + ": " +
         change_name(c.change) +
         (c.change == Change::not_detected ? " (smallest change these seeds would detect: ±" + number(c.detectable, "%.3g") + units + ")"
                                           : "");
}

int compare_exit_status(const std::vector<BandChange>& changes) {
  for (const BandChange& c : changes)
    if (c.lost_pass) return 1;
  return 0;
}

}  // namespace spa::reports
