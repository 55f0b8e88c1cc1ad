#pragma once
// Worst-case inverter duties over the whole expected operating range: for every inverter, the
// largest and smallest steady P_G a control configuration can drive it to at any balanced point
// of the range (Definition 5.1). Lemma 6.2 assumes every P_G stays in [pg_min, pg_max]; this is
// the bound that checks it, for CED and plain droop inverters alike.
//
// At a steady state every bus turns at one frequency offset dw (0 with an infinite bus), and
// eqs. (3), (4), (7) and (137)-(139) give
//   droop inverter k:  P_G,k = P_Ref,k - dw / R_k
//   CED inverter k:    P_G,k = P_Ref,k - dw / R_k - r_k,   r_k = (gamma(|P_k,s|) - 1) P_k,s,
// s = sigma(k), with the residue r_k of the bounded gain of eq. (138): the power the CED inverter
// supplies or sinks so that its line settles below pmax. Under an asymmetric placement the
// residues also shift dw (Lemma 6.4), and with it every droop inverter's P_G.
//
// The bound is a linear relaxation solved by CLP: KCL at every bus with these injections, the
// balanced box of set-points and loads, the key line flows (Lemma 6.2: a valid design
// keeps them there only while its CED inverters stay within rating, so the relaxation allows up to
// C) and |P| <= C on every line (the principal region), each residue r_k tied to its
// line's flow by the convex hull of the graph of eq. (138)'s residue over an interval of the
// flow. Branch and bound on those intervals tightens the hull until the best bound and a point
// of the relaxation that satisfies the gain law exactly agree within a tolerance, or the node
// budget is spent; the reported bound is valid either way (the largest bound of the open nodes).
// On a radial lossless network KCL fixes every flow, so such a point is a steady state of the
// model and the bound is tight; on a meshed one loop flows are free and the bound is safe but
// may be loose (the angle law is not in the relaxation).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/model/control_configuration.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/progress.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

// Below this (p.u.) a duty outside the rating is LP rounding, not an excess.
inline constexpr double kDutyBoundSlack = 1e-9;
// The branch and bound's default tolerance (DutyBoundOptions::tolerance): a bound that leaves a
// rating limit L by no more than kDutyBoundTolerance * (1 + |L|) is within what the bound resolves
// (a rating set to a bound's fixed point, as the remedies do, sits there), not an excess.
inline constexpr double kDutyBoundTolerance = 1e-6;

struct DutyBoundOptions {
  // Branch and bound ends once bound - attained <= tolerance (p.u.).
  double tolerance = kDutyBoundTolerance;
  // LPs per extreme (one inverter, one direction); then the bound of the open nodes is reported.
  // Random 5-bus trees with one or two CED lines need at most ~660 (tests/analysis/test_duty_bounds.cpp).
  std::size_t max_nodes = 4000;
  // The same on a meshed network, where free loop flows keep the relaxation loose whatever the
  // branching (the angle law is not in it): more LPs would not tighten the bound much.
  std::size_t max_nodes_meshed = 60;
  // The inverters to bound (bus order kept); empty: every inverter. An oracle that needs one
  // inverter's duty (a bisection on a range limit, analysis/remedies.hpp) solves only its LPs.
  std::vector<BusIndex> buses;
  // Looked at before each LP; a stop leaves the status Stopped.
  Progress stop;
};

// One extreme of one inverter's steady P_G.
struct DutyExtreme {
  double bound = 0.0;     // no steady state in the range gives more (supply) / less (sink)
  double attained = 0.0;  // P_G at `point` of the relaxation that satisfies the gain law exactly
  Injections point;       // the range point attaining it (a stress scenario for the simulation)
  // |bound - attained| <= tolerance on a radial network, where `point` is a steady state; never on
  // a meshed one (the relaxation's point need not obey the angle law).
  bool proven = false;
  std::size_t lps = 0;    // LPs solved for this extreme
};


struct InverterDuty {
  BusIndex bus;
  std::optional<LineIndex> ced_line;  // the line it enforces, if it is a CED inverter
  DutyExtreme supply;                 // max P_G
  DutyExtreme sink;                   // min P_G

  // The rating it needs: [min(pg_min, sink.bound), max(pg_max, supply.bound)] against its own.
  // max(0, supply.bound - pg_max) and max(0, pg_min - sink.bound); 0 within the bound's
  // tolerance (kDutyBoundTolerance relative to the limit, at least kDutyBoundSlack).
  [[nodiscard]] double supplyExcess(const Bus& bus) const;
  [[nodiscard]] double sinkExcess(const Bus& bus) const;
};

enum class DutyBoundsStatus {
  Ok,
  Infeasible,  // no balanced point of the range satisfies KCL with the key line limits
  Stopped,     // options.stop asked to stop: `inverters` holds those finished before it
  Failed,      // CLP failed (message)
};
template <>
struct EnumNames<DutyBoundsStatus> {
  static constexpr std::array<EnumName<DutyBoundsStatus>, 4> entries{{{DutyBoundsStatus::Ok, "ok"}, {DutyBoundsStatus::Infeasible, "infeasible"}, {DutyBoundsStatus::Stopped, "stopped"}, {DutyBoundsStatus::Failed, "failed"}}};
};

struct DutyBounds {
  DutyBoundsStatus status = DutyBoundsStatus::Ok;
  std::string message;
  std::vector<InverterDuty> inverters;  // every inverter bus (or options.buses), in bus order

  [[nodiscard]] const InverterDuty* find(BusIndex bus) const;
};

// The steady residue (gamma(|P|) - 1) P of eq. (138) for a line flow P seen from the CED end.
[[nodiscard]] double gainResidue(const CedControl& ced, double pmax, double flow);

// Lemma 6.2's assumption checked over the range: eqs. (4), (137)-(139) at every steady state.
// Preconditions: checkNetwork(network) and controlProblems(network, control) are empty.
[[nodiscard]] DutyBounds boundInverterDuties(const Network& network, const ControlConfiguration& control,
                                             const DutyBoundOptions& options = {});

}  // namespace cedplan
