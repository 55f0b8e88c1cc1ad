#pragma once
// Plain result data of one verification simulation (SPEC §9). Units: p.u., rad, rad/s, s.
#include "cedplan/model/enum_names.hpp"
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/simulation/equilibrium.hpp"

namespace cedplan {

enum class SimulationStatus {
  Ok,
  InvalidInput,          // options, control configuration or initial angles rejected (message)
  NoInitialEquilibrium,  // the scenario's initial inputs have no (principal) steady state
  IntegratorFailure,     // a CVODE call failed (message names the call, time and flag)
  NonFinite,             // the state or its derivative became NaN / infinite
  Stopped,               // SimulationOptions::progress asked to stop (or its deadline passed) mid-run
};

template <>
struct EnumNames<SimulationStatus> {
  static constexpr std::array<EnumName<SimulationStatus>, 6> entries{{{SimulationStatus::Ok, "ok"}, {SimulationStatus::InvalidInput, "invalid_input"}, {SimulationStatus::NoInitialEquilibrium, "no_initial_equilibrium"}, {SimulationStatus::IntegratorFailure, "integrator_failure"}, {SimulationStatus::NonFinite, "non_finite"}, {SimulationStatus::Stopped, "stopped"}}};
};

// Flows are measured at each end (SPEC §2: P(k,m) at bus k); lossless lines carry the same |P|
// at both. `max_abs_flow` is the one judged against pmax, at the end(s) Line::limit_at names.
struct LineResult {
  double max_abs_flow = 0.0;       // max over time of judgedFlow(limit_at, |P(from,to)|, |P(to,from)|)
  double time_of_max = 0.0;        // s, when max_abs_flow was reached
  double max_abs_flow_from = 0.0;  // max over time of |P(from,to)|
  double max_abs_flow_to = 0.0;    // max over time of |P(to,from)|
  double final_flow = 0.0;         // P(from, to) at the end (= final_flow_from, kept for old readers)
  double final_flow_to = 0.0;      // P(to, from) at the end
  int turns = 0;                   // net crossings of +-pi from the branch it started on (phase slips)
  double final_angle = 0.0;   // delta_from - delta_to at the end (not wrapped)
  bool slipped = false;       // phase slip on this line (see simulation_tolerance)
  double slip_time = 0.0;     // when the slip rule first held (crossing of pi, or end of the dwell), on the step polynomial
};

struct BusResult {
  double final_delta_omega = 0.0;  // rad/s; 0 at an infinite bus
  double final_pg = 0.0;           // power balance P0_L + D' dw + sum P (see DroopDynamics)
  double final_angle = 0.0;        // rad, not wrapped; infinite bus 0
};

struct CedResult {
  BusIndex bus;
  LineIndex line;
  double gamma_peak = 1.0;   // gamma(max |P| of its line seen from its end)
  double pg_min_seen = 0.0;  // min / max of its P_G over the internal steps
  double pg_max_seen = 0.0;
  bool within_rating = true;  // [pg_min_seen, pg_max_seen] inside the bus's [pg_min, pg_max]
                              // (Lemma 6.2's assumption; false = inverter under-sized)
};

// Loss of synchronization: lines that slipped and the bus groups that separated
// (connected components once the slipping lines are removed).
struct PhaseSlip {
  bool detected = false;
  double first_time = 0.0;
  double last_time = 0.0;       // the last crossing of +-pi (or dwell) seen on any line
  bool resynchronized = false;  // after its slips the run settled (Synchronization::Resynchronized)
  std::vector<LineIndex> lines;
  std::vector<std::vector<BusIndex>> groups;
};

// Centre-of-mass frequency sum_k D_k dw_k / sum_k D_k over non-infinite buses (eq. 14).
struct ComFrequency {
  double predicted = 0.0;      // (sum P_Ref - sum P0_L) / sum D of the final inputs; 0 with an infinite bus
  double simulated = 0.0;      // at the end
  double max_deviation = 0.0;  // max over the run of |simulated(t) - predicted(inputs at t)|
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;
  long jacobian_evals = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  int restarts = 0;          // CVodeReInit calls (one per scenario step time)
  bool sparse = false;       // KLU on a CSR Jacobian (else dense LU)
};

// Uniform-in-time samples (at most SimulationOptions::series_samples, when series is set), flattened row-major:
// entry [i * width + j] of each block is sample i, element j.
struct TimeSeries {
  std::vector<double> time;
  std::vector<double> delta_omega;  // width numBuses
  std::vector<double> flow;         // P(from,to), width numLines
  std::vector<double> flow_to;      // P(to,from), width numLines
  std::vector<double> pg;           // P_G per inverter, width = inverters.size()
  std::vector<double> gamma;        // per CED entry, width = configuration size
  std::vector<BusIndex> inverters;  // column order of `pg`
};

// What the run says about synchronization (SPEC §9), judged on the network's own scales.
enum class Synchronization {
  Synchronized,  // no phase slip, final spread below the band, and the run lasted long enough
  Lost,          // a phase slip, or a final spread above the band that is not converging to a
                 // steady state (or the run failed)
  Resynchronized,  // a phase slip, after which the run settled (small spread, lasted long enough
                   // after the last slip): the groups re-locked at another winding; not synchronized
                   // in the verdict's sense (the line went past its angle limit)
  Inconclusive,  // not settled by the end of its extension (RunExtension): a small spread after
                 // fewer than kSettleTimeConstants of the network's slowest mode since the last
                 // step, or a spread still converging when the extension reached its cap
};
template <>
struct EnumNames<Synchronization> {
  static constexpr std::array<EnumName<Synchronization>, 4> entries{{{Synchronization::Synchronized, "synchronized"}, {Synchronization::Lost, "lost"}, {Synchronization::Resynchronized, "resynchronized"}, {Synchronization::Inconclusive, "inconclusive"}}};
};

// Why a run went on past its nominal duration, or did not (docs/verification.md, "Durations and
// the extension"). A run still settling at its end continues from its final state, in chunks, up
// to a cap, so that no verdict fails for lack of simulated time.
enum class ExtensionOutcome {
  NotNeeded,      // judged at its nominal end: settled, slipped, or the run failed
  Off,            // SimulationOptions::extend is false
  Settled,        // extended, then judged synchronized
  Slipped,        // extended, then a phase slip: lost
  NotConverging,  // extended, and its frequency spread stopped decreasing: lost
  NoSteadyState,  // unsettled, and the final inputs have no principal steady state: lost, not extended
  CapReached,     // still converging when the extension reached the cap: inconclusive
  BeyondCap,      // the settling check needs a longer run than the cap allows: inconclusive, not extended
};
template <>
struct EnumNames<ExtensionOutcome> {
  static constexpr std::array<EnumName<ExtensionOutcome>, 8> entries{{{ExtensionOutcome::NotNeeded, "not_needed"}, {ExtensionOutcome::Off, "off"}, {ExtensionOutcome::Settled, "settled"}, {ExtensionOutcome::Slipped, "slipped"}, {ExtensionOutcome::NotConverging, "not_converging"}, {ExtensionOutcome::NoSteadyState, "no_steady_state"}, {ExtensionOutcome::CapReached, "cap_reached"}, {ExtensionOutcome::BeyondCap, "beyond_cap"}}};
};

struct RunExtension {
  double nominal_duration = 0.0;      // s: the scenario's duration (the extension only appends)
  double cap = 0.0;                   // s: the latest end an extension may reach
  std::optional<double> extended_to;  // s: the end reached, when the run went past its duration
  int chunks = 0;                     // stretches integrated past the duration
  ExtensionOutcome outcome = ExtensionOutcome::NotNeeded;
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::Ok;
  std::string message;
  double end_time = 0.0;  // time reached: the duration, or the end of its extension, or where a failure stopped it
  RunExtension extension;

  bool synchronized = false;          // synchronization == Synchronized
  Synchronization synchronization = Synchronization::Lost;
  double spread_band = 0.0;           // rad/s: kSynchronizedSpread x max(1 rad/s, |predicted COM frequency|)
  std::optional<double> slowest_time_constant;  // s, of the settling check (1 / fastestSlowestDecayRate); unset when lost
  double final_frequency_spread = 0.0;  // max dw - min dw, infinite bus (dw = 0) included
  double settling_time = 0.0;         // last time the spread was above kSettleBand (0 if never)
  PhaseSlip slip;
  ComFrequency com;

  std::vector<LineResult> lines;  // in line order
  std::vector<BusResult> buses;   // in bus order
  std::vector<CedResult> ced;     // in configuration order
  TimeSeries series;
  IntegratorStats stats;
  std::optional<Equilibrium> initial_equilibrium;  // when the run started from one
  bool given_start = false;  // started from the scenario's initial.state, not a steady state
};

}  // namespace cedplan
