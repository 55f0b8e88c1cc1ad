#pragma once
// The mixed-bus droop / CED network dynamics (SPEC §2) as a right-hand side with an analytic
// Jacobian. State: the angle (rad) of every non-infinite bus, in bus order; infinite buses are
// fixed at angle 0 and frequency offset 0 and are not states.
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/model/bounded_gain.hpp"

namespace cedplan {

// A line's flows seen from each end, p.u.: P(from, to) and P(to, from) (equal and opposite
// when lossless).
struct LineFlow {
  double from_end = 0.0;
  double to_end = 0.0;
};

// Fixed CSR pattern of the Jacobian: row s holds columns column[row_start[s] .. row_start[s+1]).
struct JacobianPattern {
  std::vector<std::size_t> row_start;
  std::vector<std::size_t> column;
};

class DroopDynamics {
 public:
  static constexpr std::size_t kNoState = std::numeric_limits<std::size_t>::max();

  // Preconditions: checkNetwork(network) and controlProblems(network, control) are empty.
  // Keeps a reference to `network`, which must outlive the dynamics.
  DroopDynamics(const Network& network, const ControlConfiguration& control);

  // P_Ref and P0_L per bus (values at infinite buses are ignored).
  void setInputs(const Injections& inputs);

  [[nodiscard]] const Injections& inputs() const { return inputs_; }
  [[nodiscard]] const Network& network() const { return network_; }
  [[nodiscard]] std::size_t numStates() const { return bus_of_state_.size(); }
  [[nodiscard]] std::size_t stateOf(BusIndex bus) const { return state_of_bus_[bus.value()]; }
  [[nodiscard]] BusIndex busOf(std::size_t state) const { return bus_of_state_[state]; }
  [[nodiscard]] double dampingOf(std::size_t state) const { return damping_[state]; }

  // Angle of `bus` in `state` (0 at an infinite bus).
  [[nodiscard]] double angle(BusIndex bus, std::span<const double> state) const;
  // delta_from - delta_to of `line`.
  [[nodiscard]] double lineAngle(LineIndex line, std::span<const double> state) const;
  // eq. (2), or its lossy form when the line has a conductance.
  [[nodiscard]] LineFlow flow(LineIndex line, std::span<const double> state) const;
  // The same at line angle theta = delta_from - delta_to.
  [[nodiscard]] LineFlow flowAt(LineIndex line, double theta) const;
  // d/d theta of both ends' flows, theta = delta_from - delta_to.
  [[nodiscard]] LineFlow flowSlope(LineIndex line, std::span<const double> state) const;
  // The gain gamma of CED entry `ced` (index into the configuration) in `state`: on its line
  // (single_line), or the largest over its incident lines (all_incident).
  [[nodiscard]] double gain(std::size_t ced, std::span<const double> state) const;
  // The limit on |P| at its own end that entry `ced` enforces on `line` (cedFlowLimit).
  [[nodiscard]] double enforcedLimit(std::size_t ced, LineIndex line) const;

  // Frequency offsets Delta omega_k = d delta_k / dt of every state. A state at or beyond the
  // barrier of an all-incident-line CED inverter (|P| >= its limit, outside eq. (51)'s domain)
  // has rate +inf at that inverter's bus, never NaN: the integrator's right-hand side reports it
  // as a recoverable error (CVODE retries with a smaller step) and, if it persists, as a
  // non-finite state.
  void derivative(std::span<const double> state, std::span<double> rate) const;
  // True when some all-incident-line CED inverter's line is at or beyond its barrier in `state`.
  [[nodiscard]] bool beyondBarrier(std::span<const double> state) const;

  // Values of d rate / d state in the order of jacobianPattern().column.
  [[nodiscard]] const JacobianPattern& jacobianPattern() const { return pattern_; }
  // diag(D) x the Jacobian is symmetric (a weighted Laplacian, weights C cos(theta)): every line
  // lossless and no CED entry, i.e. plain droop on the model of eq. (7).
  [[nodiscard]] bool symmetricWhenScaled() const { return control_.ced.empty() && network_.isLossless(); }
  void jacobianValues(std::span<const double> state, std::span<double> values) const;

  // Power the bus's source delivers, from the power balance at the bus (p.u.):
  // P0_L + D' Delta omega + sum of physical line flows out of it. For a plain droop inverter it
  // equals P_Ref - Delta omega / R (eq. 4); at an infinite bus it is the grid's injection.
  [[nodiscard]] double generation(BusIndex bus, std::span<const double> state,
                                  double delta_omega) const;

 private:
  struct LineTerm {
    std::size_t from_state = kNoState;
    std::size_t to_state = kNoState;
    double capacity = 0.0;         // B V_from V_to
    double loss_coupling = 0.0;    // G V_from V_to
    double from_shunt = 0.0;       // G V_from^2
    double to_shunt = 0.0;         // G V_to^2
    std::size_t ced_from = kNoCed;  // CED entry at the from end on this line, if any
    std::size_t ced_to = kNoCed;
    double limit_from = 0.0;         // the |P| limit that entry enforces at its end (cedFlowLimit)
    double limit_to = 0.0;
    // Positions in the CSR values of (from,from), (from,to), (to,to), (to,from).
    std::size_t pos_ff = kNoState, pos_ft = kNoState, pos_tt = kNoState, pos_tf = kNoState;
  };
  static constexpr std::size_t kNoCed = std::numeric_limits<std::size_t>::max();

  [[nodiscard]] double stateAngle(std::size_t s, std::span<const double> state) const {
    return s == kNoState ? 0.0 : state[s];
  }
  // gamma(|P|) P at a CED end enforcing `limit`, else P; and its derivative d/dP
  // (gamma + dgamma/d|P| |P|).
  [[nodiscard]] double enforcedFlow(std::size_t ced, double limit, double p) const;
  [[nodiscard]] double enforcedSlope(std::size_t ced, double limit, double p) const;
  void buildPattern();

  const Network& network_;
  ControlConfiguration control_;
  std::vector<std::size_t> state_of_bus_;
  std::vector<BusIndex> bus_of_state_;
  std::vector<double> damping_;          // D_k per state
  std::vector<double> inverse_damping_;  // 1 / D_k per state
  std::vector<double> net_injection_;    // P_Ref - P0_L per state
  std::vector<LineTerm> terms_;
  bool any_barrier_ = false;             // some entry has the all-incident law
  JacobianPattern pattern_;
  Injections inputs_;
};

}  // namespace cedplan
