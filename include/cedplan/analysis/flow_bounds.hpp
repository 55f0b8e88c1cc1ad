#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cedplan/analysis/angle_domain.hpp"
#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"
#include "cedplan/model/progress.hpp"

namespace cedplan {

// Bounds on the flow of one line in its given direction from -> to (eqs. 114-115).
// Values may be +-infinity (infinite bus upstream / downstream).
// BoundMethod::Lp has no sourcing/sinking split: has_sourcing_sinking is false and the four
// fields repeat ub / lb (finite or +-inf, never NaN); reports omit them (SPEC §11).
struct LineFlowBounds {
  double ub_sourcing = 0.0;  // src(from -> to)
  double ub_sinking = 0.0;   // snk(from -> to)
  double lb_sourcing = 0.0;  // -src(to -> from)
  double lb_sinking = 0.0;   // -snk(to -> from)
  double ub = 0.0;           // min(ub_sourcing, ub_sinking); lp: max flow of the relaxation
  double lb = 0.0;           // max(lb_sourcing, lb_sinking); lp: min flow of the relaxation
  bool ok = false;           // ub <= pmax and lb >= -pmax (Theorem 5.1, per line)
  bool has_sourcing_sinking = true;  // false for BoundMethod::Lp
};

enum class BoundsStatus {
  Ok,
  UnboundedCycle,  // a cycle without a key line: Lemma 5.1 does not apply
  Infeasible,      // lp only: no point of the range satisfies KCL with the key line limits
                   // (and capacity rows): the key set cannot be enforced inside the range
  Stopped,         // lp only: the evaluator's Progress asked to stop (or its deadline passed)
                   // before every line was bounded: nothing is claimed (lines empty)
};

template <>
struct EnumNames<BoundsStatus> {
  static constexpr std::array<EnumName<BoundsStatus>, 4> entries{{{BoundsStatus::Ok, "ok"}, {BoundsStatus::UnboundedCycle, "unbounded_cycle"}, {BoundsStatus::Infeasible, "infeasible"}, {BoundsStatus::Stopped, "stopped"}}};
};

struct FlowBounds {
  BoundsStatus status = BoundsStatus::Ok;
  std::string message;                // lp: what the solver found when status is Infeasible
  std::vector<LineIndex> cycle;       // the key-free cycle's lines when UnboundedCycle
  bool satisficing = false;           // Theorem 5.1 verdict for the key line set
  std::vector<LineFlowBounds> lines;  // per line, empty when UnboundedCycle
  // kvl only (empty otherwise): per line, the angle interval every covered state satisfies
  // (docs/lp-method.md §4); ExactTension reuses it.
  std::vector<AngleDomain> angle_domains;
  std::size_t sweeps = 0;             // kvl only: Gauss-Seidel sweeps of the angle-domain fixpoint
};

// How to bound (SPEC §5): the method, and for BoundMethod::Lp / Kvl whether the per-line
// capacity rows |P| <= B*V*V are in the relaxation. Ignored by faithful and tightened.
struct BoundOptions {
  BoundMethod method = BoundMethod::Faithful;
  bool capacity_rows = true;
  // kvl: the fixpoint's two blocks on two threads (2) or one after the other (1); the results
  // are the same. Searches that test key sets on several workers set 1.
  std::size_t threads = 2;

  BoundOptions() = default;
  BoundOptions(BoundMethod m, bool rows = true) : method(m), capacity_rows(rows) {}  // NOLINT: implicit on purpose

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"method", "How line flows are bounded (SPEC §5)"}, self.method);
    visit(OptionInfo{"capacity_rows", "lp: the |P| <= B*V*V row of every line (on by default)"}, self.capacity_rows);
  }
};

struct HalfEdgeBuffers;  // private, src/analysis/half_edge_bounds.hpp
struct LpBoundsEngine;   // private, src/analysis/lp_bounds.hpp
struct AngleLawBoundsEngine;  // private, src/analysis/angle_law_bounds.hpp

// Procedure 5.1 / the LP bounds of one network, for any number of key line sets: it owns the
// half-edge buffers and, for BoundMethod::Lp, one CLP model of the network, warm-started from
// the last basis across key line sets (so repeated calls allocate nothing and re-solve little).
// `network` must outlive the evaluator. Not thread-safe: one evaluator per thread.
// `stop` is looked at before each line's pair of LPs in bounds() (2L solves: minutes on 20,000
// lines); a stop gives BoundsStatus::Stopped. isSatisficing() never stops half-way (a searcher
// looks at its own deadline between tests, and a false "not satisficing" would be a wrong proof).
class FlowBoundEvaluator {
 public:
  FlowBoundEvaluator(const Network& network, BoundOptions options, Progress stop = {});
  ~FlowBoundEvaluator();
  FlowBoundEvaluator(FlowBoundEvaluator&&) noexcept;
  FlowBoundEvaluator& operator=(FlowBoundEvaluator&&) noexcept;
  FlowBoundEvaluator(const FlowBoundEvaluator&) = delete;
  FlowBoundEvaluator& operator=(const FlowBoundEvaluator&) = delete;

  [[nodiscard]] const Network& network() const { return *network_; }
  [[nodiscard]] const BoundOptions& options() const { return options_; }

  // Procedure 5.1, eqs. (104)-(123): bounds on every line flow given the key line set.
  // Faithful fails (UnboundedCycle) exactly when the non-key lines contain a cycle; so does
  // tightened (a key line on a cycle caps it: see src/analysis/half_edge_bounds.hpp).
  // Lp (docs/lp-method.md) never fails that way: with the capacity rows every bound is finite;
  // without them a key-free cycle gives +-inf on its lines (status Ok). When no point of the
  // range satisfies the key line limits the status is Infeasible, not satisficing (lines
  // empty). Lp throws LpSolveError (flow_relaxation.hpp) only when CLP itself fails.
  [[nodiscard]] FlowBounds bounds(const KeyLineSet& key);

  // Theorem 5.1 test only (same verdict as bounds(key).satisficing; faithful and lp stop at the
  // first failing line).
  [[nodiscard]] bool isSatisficing(const KeyLineSet& key);

  // True when the last isSatisficing said false only because the stop request came first (kvl;
  // the other methods finish a test in milliseconds and are never cut short).
  [[nodiscard]] bool lastTestStopped() const { return last_stopped_; }

  // Threads of the next calls (kvl: its two blocks in parallel or in turn; the results are the
  // same). A search gives a worker both cores while the other worker is idle.
  void setThreads(std::size_t threads);

 private:
  const Network* network_;
  BoundOptions options_;
  Progress stop_;
  std::unique_ptr<HalfEdgeBuffers> buffers_;
  std::unique_ptr<LpBoundsEngine> lp_;  // BoundMethod::Lp only
  std::unique_ptr<AngleLawBoundsEngine> kvl_;  // BoundMethod::Kvl only
  bool last_stopped_ = false;
};

// One-off forms of the evaluator's calls (a fresh evaluator each).
[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        const BoundOptions& options = {});
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           const BoundOptions& options = {});

// Directed bounds UB(tail -> other end) / LB(tail -> other end) of line l (SPEC §8).
[[nodiscard]] double directedUpper(const Network& network, const FlowBounds& bounds, LineIndex l,
                                   BusIndex tail);
[[nodiscard]] double directedLower(const Network& network, const FlowBounds& bounds, LineIndex l,
                                   BusIndex tail);

}  // namespace cedplan
