#include "cedplan/simulation/droop_dynamics.hpp"

#include <algorithm>
#include <cmath>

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
    LineTerm& term = terms_[ced.line.value()];
    (network.line(ced.line).from == ced.bus ? term.ced_from : term.ced_to) = i;
    ced_pmax_.push_back(network.line(ced.line).pmax);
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

double DroopDynamics::enforcedFlow(std::size_t ced, double p) const {
  if (ced == kNoCed) return p;
  const CedControl& c = control_.ced[ced];
  return boundedGain(std::abs(p), ced_pmax_[ced], c.gamma_max, c.epsilon) * p;
}

double DroopDynamics::enforcedSlope(std::size_t ced, double p) const {
  if (ced == kNoCed) return 1.0;
  const CedControl& c = control_.ced[ced];
  const double abs_p = std::abs(p);
  return boundedGain(abs_p, ced_pmax_[ced], c.gamma_max, c.epsilon) +
         boundedGainSlope(abs_p, ced_pmax_[ced], c.gamma_max, c.epsilon) * abs_p;
}

double DroopDynamics::gain(std::size_t ced, std::span<const double> state) const {
  const CedControl& c = control_.ced[ced];
  const LineFlow f = flow(c.line, state);
  const double p = network_.line(c.line).from == c.bus ? f.from_end : f.to_end;
  return boundedGain(std::abs(p), ced_pmax_[ced], c.gamma_max, c.epsilon);
}

// eq. (7) with the single-incident-line CED law, eqs. (137)/(139).
void DroopDynamics::derivative(std::span<const double> state, std::span<double> rate) const {
  std::copy(net_injection_.begin(), net_injection_.end(), rate.begin());
  for (std::size_t l = 0; l < terms_.size(); ++l) {
    const LineTerm& term = terms_[l];
    const LineFlow f = flow(LineIndex{l}, state);
    if (term.from_state != kNoState) rate[term.from_state] -= enforcedFlow(term.ced_from, f.from_end);
    if (term.to_state != kNoState) rate[term.to_state] -= enforcedFlow(term.ced_to, f.to_end);
  }
  for (std::size_t s = 0; s < numStates(); ++s) rate[s] *= inverse_damping_[s];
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
      const double w = enforcedSlope(term.ced_from, f.from_end) * dfrom * inverse_damping_[term.from_state];
      values[term.pos_ff] -= w;
      if (term.pos_ft != kNoState) values[term.pos_ft] += w;
    }
    if (term.to_state != kNoState) {
      const double w = enforcedSlope(term.ced_to, f.to_end) * dto * inverse_damping_[term.to_state];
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
