#include "defluidization.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>

#include "solver/io/binary_blocks.hpp"

namespace spa::studies {
namespace {

// Hold times are sums of gas steps: a sample at the hold's start is at it.
constexpr double kTimeSlack = 1e-9;

std::vector<double> parse_steps(const Settings& s) {
  const std::string& text = s.text("defluidization.u0_steps");
  const std::string where = s.origin("defluidization.u0_steps") + ": defluidization.u0_steps";
  if (text == "none") throw ParameterError(where + " is not set; the stepped protocol needs its u0 steps");
  std::vector<double> steps;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    const std::string word = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    double u = 0.0;
    const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), u);
    if (word.empty() || ec != std::errc{} || end != word.data() + word.size())
      throw ParameterError(where + ": '" + item + "' is not a velocity in m/s");
    if (u < 0.0 || (!steps.empty() && !(u < steps.back())))
      throw ParameterError(where + ": the steps must be non-negative and decrease (" + word + " after " +
                           (steps.empty() ? std::string("nothing") : std::to_string(steps.back())) + ")");
    steps.push_back(u);
  }
  // The u_mf fit needs three points on each branch (analysis/umf.hpp).
  const std::size_t needed = 2 * analysis::UmfOptions{}.min_branch_points;
  if (steps.size() < needed)
    throw ParameterError(where + " has " + std::to_string(steps.size()) + " steps; the u_mf fit needs at least " +
                         std::to_string(needed) + ", three on the plateau and three on the fixed bed");
  return steps;
}

}  // namespace

std::optional<SteppedProtocol> stepped_protocol(const Settings& s, double t_end) {
  const std::string& protocol = s.text("defluidization.protocol");
  if (protocol == "ramp") return std::nullopt;
  if (protocol != "stepped")
    throw ParameterError(s.origin("defluidization.protocol") + ": defluidization.protocol = '" + protocol +
                         "'; allowed: ramp (inlet.u0 throughout), stepped");
  SteppedProtocol p{.start = s.real("defluidization.start"), .u0_steps = parse_steps(s), .rule = {}};
  for (const auto& d : analysis::kHoldParams) p.rule.*d.field = s.real("defluidization." + std::string(d.name));
  p.rule.validate();
  const double shortest = p.start + static_cast<double>(p.u0_steps.size()) * p.rule.hold;
  if (t_end < shortest) {
    std::ostringstream m;
    m << s.origin("run.t_end") << ": run.t_end = " << t_end << " s ends before the stepped defluidization can: "
      << p.u0_steps.size() << " holds of at least " << p.rule.hold << " s from " << p.start << " s need " << shortest
      << " s (the run ends when the last hold does; t_end is its limit)";
    throw ParameterError(m.str());
  }
  return p;
}

SteppedDefluidization::SteppedDefluidization(SteppedProtocol protocol, const InletTable& inlet, double dP_weight,
                                             double dt_gas)
    : protocol_(std::move(protocol)), dP_weight_(dP_weight), dt_gas_(dt_gas) {
  const double t0 = protocol_.start;
  for (const auto& pt : inlet.points)
    if (pt.first < t0) inlet_.points.push_back(pt);
  inlet_.points.emplace_back(t0, inlet.at(t0));
  inlet_.points.emplace_back(t0 + dt_gas_, protocol_.u0_steps.front());
  hold_start_ = t0 + dt_gas_;
  inlet_.validate();
}

void SteppedDefluidization::after_step(CfdDem& sim) {
  if (done() || sim.time() < hold_start_ + protocol_.rule.hold - kTimeSlack) return;
  const std::vector<PressureSample>& history = sim.pressure_history();
  const auto first = std::lower_bound(history.begin(), history.end(), hold_start_ - kTimeSlack,
                                      [](const PressureSample& p, double t) { return p.t < t; });
  const double u0 = protocol_.u0_steps[step_];
  std::vector<analysis::UmfSample> samples;
  for (auto it = first; it != history.end(); ++it) samples.push_back({it->t, u0, it->dp});
  const analysis::Hold h = analysis::summarize_hold(samples, hold_start_, dP_weight_, protocol_.rule);
  if (!analysis::hold_ends(h, protocol_.rule)) return;
  holds_.push_back(h);
  if (++step_ == protocol_.u0_steps.size()) return;
  inlet_.points.emplace_back(sim.time() + dt_gas_, protocol_.u0_steps[step_]);
  hold_start_ = sim.time() + dt_gas_;
  sim.replace_inlet(inlet_);
}

void SteppedDefluidization::write_blocks(io::BlockWriter& w) const {
  std::vector<double> table;
  for (const auto& [t, u] : inlet_.points) table.insert(table.end(), {t, u});
  w.add("defluidization.inlet", table);
  w.add_scalar("defluidization.step", static_cast<std::uint64_t>(step_));
  w.add_scalar("defluidization.hold_start", hold_start_);
  // Plain doubles, not the struct: its padding would make the file's bytes vary.
  std::vector<double> holds;
  for (const analysis::Hold& h : holds_)
    holds.insert(holds.end(), {h.u0, h.t_start, h.t_end, h.t_steady, static_cast<double>(h.n), h.dP, h.dP_rms, h.drift,
                               h.steady ? 1.0 : 0.0});
  w.add("defluidization.holds", holds);
}

void SteppedDefluidization::read_blocks(const io::BlockReader& r) {
  const std::vector<double> table = r.get<double>("defluidization.inlet");
  const std::vector<double> holds = r.get<double>("defluidization.holds");
  if (table.size() % 2 != 0 || holds.size() % 9 != 0)
    throw std::runtime_error("defluidization blocks of a broken size (inlet " + std::to_string(table.size()) +
                             ", holds " + std::to_string(holds.size()) + " values)");
  inlet_.points.clear();
  for (std::size_t k = 0; k < table.size(); k += 2) inlet_.points.emplace_back(table[k], table[k + 1]);
  step_ = static_cast<std::size_t>(r.get_scalar<std::uint64_t>("defluidization.step"));
  hold_start_ = r.get_scalar<double>("defluidization.hold_start");
  holds_.clear();
  for (std::size_t k = 0; k < holds.size(); k += 9)
    holds_.push_back({.u0 = holds[k], .t_start = holds[k + 1], .t_end = holds[k + 2], .t_steady = holds[k + 3],
                      .n = static_cast<std::size_t>(holds[k + 4]), .dP = holds[k + 5], .dP_rms = holds[k + 6],
                      .drift = holds[k + 7], .steady = holds[k + 8] != 0.0});
}

}  // namespace spa::studies
