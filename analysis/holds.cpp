#include "holds.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace spa::analysis {
namespace {

// Times are sums of steps: a hold of T that ends on T's last sample is at T.
constexpr double kTimeSlack = 1e-9;

[[noreturn]] void fail(const std::string& what) { throw ParameterError("hold summary: " + what); }

void check_samples(std::span<const UmfSample> s) {
  if (s.empty()) fail("no samples");
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (s[k].u0 != s.front().u0) {
      std::ostringstream m;
      m << "sample " << k << " is at u0 = " << s[k].u0 << " m/s, the hold at " << s.front().u0 << " m/s";
      fail(m.str());
    }
    if (s[k].t < s[k - 1].t) {
      std::ostringstream m;
      m << "samples are not in time order at sample " << k;
      fail(m.str());
    }
  }
}

}  // namespace

void HoldRule::validate() const { require_params(*this, kHoldParams); }

Hold summarize_hold(std::span<const UmfSample> samples, double t_start, double dP_weight, const HoldRule& rule) {
  check_samples(samples);
  Hold h{.u0 = samples.front().u0, .t_start = t_start, .t_end = samples.back().t};
  h.t_steady = t_start + 0.5 * (h.t_end - t_start);
  const auto first = std::find_if(samples.begin(), samples.end(),
                                  [&](const UmfSample& p) { return p.t >= h.t_steady - kTimeSlack; });
  const std::span<const UmfSample> part(first, samples.end());
  h.n = part.size();
  double mt = 0.0, mp = 0.0;
  for (const UmfSample& p : part) mt += p.t, mp += p.dP;
  mt /= static_cast<double>(h.n);
  mp /= static_cast<double>(h.n);
  double stt = 0.0, stp = 0.0;
  for (const UmfSample& p : part) {
    stt += (p.t - mt) * (p.t - mt);
    stp += (p.t - mt) * (p.dP - mp);
  }
  const double slope = stt > 0.0 ? stp / stt : 0.0;
  double ssr = 0.0;
  for (const UmfSample& p : part) {
    const double r = p.dP - (mp + slope * (p.t - mt));
    ssr += r * r;
  }
  h.dP = mp;
  h.dP_rms = std::sqrt(ssr / static_cast<double>(h.n));
  h.drift = std::abs(slope) * (h.t_end - h.t_steady);
  // Three samples at least: two always lie on their own line.
  h.steady = h.n >= 3 && h.drift <= std::max(h.dP_rms, rule.max_drift * dP_weight);
  return h;
}

bool hold_ends(const Hold& h, const HoldRule& rule) {
  const double length = h.t_end - h.t_start;
  return (h.steady && length >= rule.hold - kTimeSlack) || length >= rule.hold_limit * rule.hold - kTimeSlack;
}

std::vector<UmfSample> hold_points(std::span<const Hold> holds) {
  std::vector<UmfSample> pts;
  for (const Hold& h : holds) pts.push_back({h.t_end, h.u0, h.dP});
  std::stable_sort(pts.begin(), pts.end(), [](const UmfSample& a, const UmfSample& b) { return a.u0 < b.u0; });
  return pts;
}

}  // namespace spa::analysis
