#pragma once
// Helpers shared by the simulation tests: scenarios from input vectors, CED configurations of
// the SPEC examples.
#include <random>
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "support/generators.hpp"

namespace cedplan::testing {

// Every bus's P_Ref and P0_L as one InputChange.
inline InputChange allInputs(const Injections& inputs) {
  InputChange change;
  for (std::size_t b = 0; b < inputs.pref.size(); ++b) {
    change.pref.emplace_back(BusIndex{b}, inputs.pref[b]);
    change.pload.emplace_back(BusIndex{b}, inputs.pload[b]);
  }
  return change;
}

// Inputs `before` until `at`, then `after`, until `duration`.
inline Scenario stepScenario(const Injections& before, double at, const Injections& after, double duration) {
  Scenario s;
  s.name = "step";
  s.duration = duration;
  s.initial = allInputs(before);
  s.steps.push_back({at, allInputs(after)});
  return s;
}

inline Scenario constantScenario(const Injections& inputs, double duration) {
  Scenario s;
  s.name = "constant";
  s.duration = duration;
  s.initial = allInputs(inputs);
  return s;
}

// A CED inverter at `bus` on `line` (ids as in the example files).
inline CedControl cedAt(const Network& network, const char* bus, const char* line, double gamma_max,
                        double epsilon) {
  return {*network.findBus(bus), *network.findLine(line), gamma_max, epsilon};
}

// randomInjections scaled by `scale` (small enough for an equilibrium to exist, mostly).
inline Injections scaledRandom(const Network& net, std::mt19937_64& rng, double scale) {
  Injections in = randomInjections(net, rng);
  for (double& v : in.pref) v *= scale;
  for (double& v : in.pload) v *= scale;
  return in;
}

// `net` with every line's conductance g_over_b times its susceptance.
inline Network withConductance(const Network& net, double g_over_b) {
  std::vector<Line> lines = net.lines();
  for (Line& l : lines) l.conductance = g_over_b * l.susceptance;
  return Network(net.name(), net.buses(), lines);
}

// Tight tolerances for the oracle comparisons.
inline SimulationOptions accurateOptions(std::size_t samples = 0) {
  SimulationOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.series = samples > 0;
  if (samples > 0) o.series_samples = samples;
  return o;
}

}  // namespace cedplan::testing
