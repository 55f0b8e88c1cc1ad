#pragma once
// `cedplan audit NET`: an existing network's synchronization margins over its whole expected
// operating range (SPEC §1, "audit"; docs/audit.md). Per line the worst-case flow by the
// tightest rigorous bound (lp / kvl) with the range point where the relaxation attains it, and
// the exact DC worst case; the whole-range loadability λ* (Theorem 3.1 minimized over the box,
// with its critical cut and corner); the DCB condition (approximate) and the cutset-projection
// test (sufficient) with their margins; with N-1, the same per line with each line out, ranked by
// margin, islanding named; the lines that would need CED (rigorous bound > pmax).
// The nonlinear witnesses (equilibria at the corners) are added by the simulation layer
// (simulation/audit_witness.hpp), which this layer cannot call.
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/analysis/dc_worst_case.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/range_loadability.hpp"
#include "cedplan/analysis/sync_conditions.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"
#include "cedplan/model/progress.hpp"

namespace cedplan {

enum class ContingencyMode { None, N1 };
template <>
struct EnumNames<ContingencyMode> {
  static constexpr std::array<EnumName<ContingencyMode>, 2> entries{{{ContingencyMode::None, "none"}, {ContingencyMode::N1, "n-1"}}};
};

struct AuditOptions {
  BoundMethod method = BoundMethod::Kvl;              // the base case's rigorous bound
  ContingencyMode contingencies = ContingencyMode::None;
  BoundMethod contingency_method = BoundMethod::Lp;   // N-1's bound (kvl: ~12 s a case118 contingency)
  std::size_t threads = 1;                            // N-1 contingencies (and witnesses) in parallel
  RangeLoadabilityOptions loadability;
  Progress progress;                                  // N-1: one unit per contingency; stop between them

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"method", "Rigorous flow bound of the base case: lp or kvl (lp plus the angle law, tighter)"}, self.method);
    visit(OptionInfo{"contingencies", "none, or n-1: every line out in turn"}, self.contingencies);
    visit(OptionInfo{"contingency_method", "Rigorous flow bound of each N-1 case: lp or kvl"}, self.contingency_method);
    visit(OptionInfo{"threads", "Worker threads for N-1 and the witnesses (results do not depend on it)", OptionRule::atLeast(1)}, self.threads);
  }
};

// Problems of options that the rules cannot express (the bounds must be lp or kvl: Procedure 5.1
// has no bound on a key-free cycle).
[[nodiscard]] std::vector<std::string> auditOptionProblems(const AuditOptions& options);

struct LineAudit {
  LineIndex line;
  double ub = 0.0;        // rigorous bound (AuditOptions::method), from -> to, p.u.
  double lb = 0.0;
  double bound = 0.0;     // max(ub, -lb)
  int sense = 1;          // +1: ub attains `bound`; -1: lb does
  double loading = 0.0;   // bound / pmax
  bool needs_ced = false; // bound > pmax: Theorem 5.1 cannot certify this line without CED
  std::optional<Injections> corner;  // range point where the relaxation attains `bound`
  double dc_max = 0.0;    // exact DC worst case over the balanced box
  double dc_min = 0.0;
  // The nonlinear witness (simulation layer): the largest |flow| found at a cohesive equilibrium
  // of a range point — a lower bound of the true worst case, `bound` an upper one.
  std::optional<double> witness;      // |P|, p.u.
  double witness_flow = 0.0;          // signed, from -> to
  Injections witness_point;
  std::string witness_source;         // which corner gave it ("bound max 5-6", "dc min 2-3", ...)
};

struct ContingencyAudit {
  LineIndex outage;
  bool islanding = false;
  std::vector<std::vector<BusIndex>> islands;  // when islanding: the buses of each part
  BoundsStatus status = BoundsStatus::Ok;      // of the bounds (not computed when islanding)
  std::vector<double> bound;                   // per line of the network (NaN for the outage)
  std::vector<double> loading;                 // bound / pmax (NaN for the outage)
  std::optional<LineIndex> worst_line;
  double worst_loading = 0.0;
  std::vector<LineIndex> overloaded;           // bound > pmax
  RangeLoadability loadability;
  double dcb_value = 0.0;
  [[nodiscard]] double margin() const { return 1.0 - worst_loading; }
};

struct NetworkAudit {
  BoundMethod method = BoundMethod::Kvl;
  FlowBounds bounds;                   // the base case's rigorous bounds (status, lines)
  std::vector<LineAudit> lines;        // per line, in line order (empty unless bounds are Ok)
  std::vector<std::size_t> ranking;    // indices into lines, most loaded first
  std::vector<LineIndex> ced_lines;    // needs_ced, in line order
  bool dc_feasible = false;
  RangeLoadability loadability;
  SyncConditions sync;
  ContingencyMode contingency_mode = ContingencyMode::None;
  BoundMethod contingency_method = BoundMethod::Lp;
  std::vector<ContingencyAudit> contingencies;  // in ranking order: islanding first, then by margin
  bool interrupted = false;            // N-1 stopped early: contingencies holds those finished
  StopCause stopped_by = StopCause::None;
};

// The audit's rigorous parts. Precondition: checkNetwork(network) is empty and the options pass
// auditOptionProblems. Throws LpSolveError only when CLP itself fails.
[[nodiscard]] NetworkAudit auditNetwork(const Network& network, const AuditOptions& options);

// N-1 (part of auditNetwork): every line out in turn, into audit.contingencies, ranked.
void auditContingencies(const Network& network, const AuditOptions& options, NetworkAudit& audit);

// The network without line `outage` (buses unchanged).
[[nodiscard]] Network withoutLine(const Network& network, LineIndex outage);

// Connected components of the network's buses (each sorted), in order of their first bus.
[[nodiscard]] std::vector<std::vector<BusIndex>> components(const Network& network);

}  // namespace cedplan
