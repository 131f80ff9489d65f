#pragma once
// The stepped defluidization's controller (analysis/holds.hpp says what a hold is and when
// it is steady). The scenario's inlet table runs until `start`. From then on the controller
// sets u0 to each of the steps in turn, the change taking one gas step, as a valve does.
// It checks every gas step whether the hold is over (analysis::hold_ends) and then moves
// to the next step. When the last hold ends, the run is over.
//
// It reads dP from the coupling's probe history, one sample per gas step, not from the time
// series. The hold is then averaged over every step it ran, and the decision does not
// depend on the output interval. The controller builds the inlet table as it goes (the
// scenario's points before `start`, then one step per hold) and owns that table. A
// checkpoint holds the table and the holds so far, so a resumed run goes on bit for bit.

#include <optional>
#include <vector>

#include "analysis/holds.hpp"
#include "settings.hpp"
#include "solver/coupling/cfd_dem.hpp"

namespace spa::io {
class BlockWriter;
class BlockReader;
}  // namespace spa::io

namespace spa::studies {

struct SteppedProtocol {
  double start = 0.0;            // s: the scenario's inlet table until then
  std::vector<double> u0_steps;  // m/s, strictly decreasing, non-negative
  analysis::HoldRule rule;
};

// defluidization.* of a scenario: nullopt for protocol = ramp. Throws ParameterError naming
// the key for an unknown protocol, steps that do not decrease or are too few for a fit
// (three on each branch), or a run (t_end, s) too short for every step's shortest hold.
std::optional<SteppedProtocol> stepped_protocol(const Settings& s, double t_end);

class SteppedDefluidization {
 public:
  // `inlet`: the scenario's table; dP_weight: the bed's weight per area (Pa), for the rule;
  // dt_gas: the gas step (s), the time the change of u0 takes.
  SteppedDefluidization(SteppedProtocol protocol, const InletTable& inlet, double dP_weight, double dt_gas);

  // After each gas step of sim: ends the hold when it is over, and gives sim the next step.
  void after_step(CfdDem& sim);
  bool done() const { return step_ >= protocol_.u0_steps.size(); }
  const std::vector<analysis::Hold>& holds() const { return holds_; }
  const InletTable& inlet() const { return inlet_; }

  // The table, the step being held and the holds so far, as blocks "defluidization.*".
  void write_blocks(io::BlockWriter& w) const;
  void read_blocks(const io::BlockReader& r);

 private:
  SteppedProtocol protocol_;
  double dP_weight_, dt_gas_;
  InletTable inlet_;
  std::size_t step_ = 0;    // the step being held
  double hold_start_ = 0.0;  // when it reached its u0, s
  std::vector<analysis::Hold> holds_;
};

}  // namespace spa::studies
