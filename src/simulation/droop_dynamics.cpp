#include "cedplan/simulation/droop_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cedplan {

DroopDynamics::DroopDynamics(const Network& network, const ControlConfiguration& control)
    : network_(network), control_(control), state_of_bus_(network.numBuses(), kNoState) {
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    state_of_bus_[b] = bus_of_state_.size();
    bus_of_state_.push_back(BusIndex{b});
    damping_.push_back(damping(bus));
    inverse_damping_.push_back(1.0 / damping(bus));
  }
  net_injection_.assign(bus_of_state_.size(), 0.0);
  inputs_ = {std::vector<double>(network.numBuses(), 0.0), std::vector<double>(network.numBuses(), 0.0)};

  terms_.resize(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    const double v_from = network.bus(line.from).voltage;
    const double v_to = network.bus(line.to).voltage;
    LineTerm& term = terms_[l];
    term.from_state = state_of_bus_[line.from.value()];
    term.to_state = state_of_bus_[line.to.value()];
    term.capacity = line.susceptance * v_from * v_to;
    term.loss_coupling = line.conductance * v_from * v_to;
    term.from_shunt = line.conductance * v_from * v_from;
    term.to_shunt = line.conductance * v_to * v_to;
  }
  for (std::size_t i = 0; i < control_.ced.size(); ++i) {
    const CedControl& ced = control_.ced[i];
    any_barrier_ = any_barrier_ || ced.law == CedLaw::AllIncident;
    for (const LineIndex l : enforcedLines(network, ced)) {
      LineTerm& term = terms_[l.value()];
      const bool at_from = network.line(l).from == ced.bus;
      (at_from ? term.ced_from : term.ced_to) = i;
      (at_from ? term.limit_from : term.limit_to) = cedFlowLimit(network, l, ced.bus);
    }
  }
  buildPattern();
}

void DroopDynamics::buildPattern() {
  const std::size_t n = numStates();
  std::vector<std::vector<std::size_t>> columns(n);
  for (std::size_t s = 0; s < n; ++s) columns[s].push_back(s);
  for (const LineTerm& term : terms_) {
    if (term.from_state != kNoState && term.to_state != kNoState) {
      columns[term.from_state].push_back(term.to_state);
      columns[term.to_state].push_back(term.from_state);
    }
  }
  pattern_.row_start.assign(n + 1, 0);
  pattern_.column.clear();
  for (std::size_t s = 0; s < n; ++s) {
    std::sort(columns[s].begin(), columns[s].end());
    columns[s].erase(std::unique(columns[s].begin(), columns[s].end()), columns[s].end());
    pattern_.column.insert(pattern_.column.end(), columns[s].begin(), columns[s].end());
    pattern_.row_start[s + 1] = pattern_.column.size();
  }
  const auto position = [&](std::size_t row, std::size_t col) {
    if (row == kNoState || col == kNoState) return kNoState;
    const auto first = pattern_.column.begin() + static_cast<std::ptrdiff_t>(pattern_.row_start[row]);
    const auto last = pattern_.column.begin() + static_cast<std::ptrdiff_t>(pattern_.row_start[row + 1]);
    return static_cast<std::size_t>(std::lower_bound(first, last, col) - pattern_.column.begin());
  };
  for (LineTerm& term : terms_) {
    term.pos_ff = position(term.from_state, term.from_state);
    term.pos_ft = position(term.from_state, term.to_state);
    term.pos_tt = position(term.to_state, term.to_state);
    term.pos_tf = position(term.to_state, term.from_state);
  }
}

void DroopDynamics::setInputs(const Injections& inputs) {
  inputs_ = inputs;
  for (std::size_t s = 0; s < numStates(); ++s) {
    const std::size_t b = bus_of_state_[s].value();
    net_injection_[s] = inputs.pref[b] - inputs.pload[b];
  }
}

double DroopDynamics::angle(BusIndex bus, std::span<const double> state) const {
  return stateAngle(state_of_bus_[bus.value()], state);
}

double DroopDynamics::lineAngle(LineIndex line, std::span<const double> state) const {
  const LineTerm& term = terms_[line.value()];
  return stateAngle(term.from_state, state) - stateAngle(term.to_state, state);
}

// eq. (2); lossy form of SPEC §2 when G > 0.
LineFlow DroopDynamics::flow(LineIndex line, std::span<const double> state) const {
  return flowAt(line, lineAngle(line, state));
}

LineFlow DroopDynamics::flowAt(LineIndex line, double theta) const {
  const LineTerm& term = terms_[line.value()];
  const double transfer = term.capacity * std::sin(theta);
  if (term.loss_coupling == 0.0) return {transfer, -transfer};
  const double loss = term.loss_coupling * std::cos(theta);
  return {term.from_shunt - loss + transfer, term.to_shunt - loss - transfer};
}

LineFlow DroopDynamics::flowSlope(LineIndex line, std::span<const double> state) const {
  const LineTerm& term = terms_[line.value()];
  const double theta = lineAngle(line, state);
  const double c = term.capacity * std::cos(theta);
  const double s = term.loss_coupling * std::sin(theta);
  return {c + s, -c + s};
}

double DroopDynamics::enforcedFlow(std::size_t ced, double limit, double p) const {
  if (ced == kNoCed) return p;
  return cedGain(control_.ced[ced], std::abs(p), limit) * p;
}

double DroopDynamics::enforcedSlope(std::size_t ced, double limit, double p) const {
  if (ced == kNoCed) return 1.0;
  const CedControl& c = control_.ced[ced];
  const double abs_p = std::abs(p);
  return cedGain(c, abs_p, limit) + cedGainSlope(c, abs_p, limit) * abs_p;
}

double DroopDynamics::enforcedLimit(std::size_t ced, LineIndex line) const {
  const LineTerm& term = terms_[line.value()];
  return network_.line(line).from == control_.ced[ced].bus ? term.limit_from : term.limit_to;
}

double DroopDynamics::gain(std::size_t ced, std::span<const double> state) const {
  const CedControl& c = control_.ced[ced];
  double out = 1.0;
  for (const LineIndex l : enforcedLines(network_, c)) {
    const LineFlow f = flow(l, state);
    const double p = network_.line(l).from == c.bus ? f.from_end : f.to_end;
    out = std::max(out, cedGain(c, std::abs(p), enforcedLimit(ced, l)));
  }
  return out;
}

bool DroopDynamics::beyondBarrier(std::span<const double> state) const {
  if (!any_barrier_) return false;
  for (std::size_t l = 0; l < terms_.size(); ++l) {
    const LineTerm& term = terms_[l];
    const bool from_barrier = term.ced_from != kNoCed && control_.ced[term.ced_from].law == CedLaw::AllIncident;
    const bool to_barrier = term.ced_to != kNoCed && control_.ced[term.ced_to].law == CedLaw::AllIncident;
    if (!from_barrier && !to_barrier) continue;
    const LineFlow f = flow(LineIndex{l}, state);
    if (from_barrier && !(std::abs(f.from_end) < term.limit_from)) return true;
    if (to_barrier && !(std::abs(f.to_end) < term.limit_to)) return true;
  }
  return false;
}

// eq. (7) with the single-incident-line CED law, eqs. (137)/(139), and the all-incident-line
// law of Chapter 4 (eq. (51)): gamma(|P(k,m)|) P(k,m) for every line m the CED bus k enforces.
void DroopDynamics::derivative(std::span<const double> state, std::span<double> rate) const {
  std::copy(net_injection_.begin(), net_injection_.end(), rate.begin());
  bool barrier_crossed = false;
  for (std::size_t l = 0; l < terms_.size(); ++l) {
    const LineTerm& term = terms_[l];
    const LineFlow f = flow(LineIndex{l}, state);
    if (term.from_state != kNoState) {
      const double out = enforcedFlow(term.ced_from, term.limit_from, f.from_end);
      barrier_crossed = barrier_crossed || !std::isfinite(out);
      rate[term.from_state] -= out;
    }
    if (term.to_state != kNoState) {
      const double out = enforcedFlow(term.ced_to, term.limit_to, f.to_end);
      barrier_crossed = barrier_crossed || !std::isfinite(out);
      rate[term.to_state] -= out;
    }
  }
  for (std::size_t s = 0; s < numStates(); ++s) rate[s] *= inverse_damping_[s];
  // Beyond a barrier gamma is +inf, and two crossed lines at one bus could sum to inf - inf: the
  // rate of every state that is not finite is +inf (never NaN).
  if (barrier_crossed)
    for (double& r : rate)
      if (!std::isfinite(r)) r = std::numeric_limits<double>::infinity();
}

void DroopDynamics::jacobianValues(std::span<const double> state, std::span<double> values) const {
  std::fill(values.begin(), values.end(), 0.0);
  for (std::size_t l = 0; l < terms_.size(); ++l) {
    const LineTerm& term = terms_[l];
    const LineFlow f = flow(LineIndex{l}, state);
    const LineFlow slope = flowSlope(LineIndex{l}, state);
    const double dfrom = slope.from_end;
    const double dto = slope.to_end;
    if (term.from_state != kNoState) {
      const double w = enforcedSlope(term.ced_from, term.limit_from, f.from_end) * dfrom * inverse_damping_[term.from_state];
      values[term.pos_ff] -= w;
      if (term.pos_ft != kNoState) values[term.pos_ft] += w;
    }
    if (term.to_state != kNoState) {
      const double w = enforcedSlope(term.ced_to, term.limit_to, f.to_end) * dto * inverse_damping_[term.to_state];
      values[term.pos_tt] += w;
      if (term.pos_tf != kNoState) values[term.pos_tf] -= w;
    }
  }
}

double DroopDynamics::generation(BusIndex bus, std::span<const double> state, double delta_omega) const {
  const Bus& b = network_.bus(bus);
  double out = inputs_.pload[bus.value()] + (b.kind == BusKind::Infinite ? 0.0 : b.load_damping * delta_omega);
  for (const Incidence& inc : network_.incident(bus)) {
    const LineFlow f = flow(inc.line, state);
    out += network_.line(inc.line).from == bus ? f.from_end : f.to_end;
  }
  return out;
}

}  // namespace cedplan
