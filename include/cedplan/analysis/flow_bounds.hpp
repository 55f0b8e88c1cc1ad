#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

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
};

struct FlowBounds {
  BoundsStatus status = BoundsStatus::Ok;
  std::string message;                // lp: what the solver found when status is Infeasible
  std::vector<LineIndex> cycle;       // the key-free cycle's lines when UnboundedCycle
  bool satisficing = false;           // Theorem 5.1 verdict for the key line set
  std::vector<LineFlowBounds> lines;  // per line, empty when UnboundedCycle
};

// How to bound: the method, and for BoundMethod::Lp whether the per-line capacity rows
// |P| <= B*V*V are in the relaxation (SPEC §5; `--no-capacity-rows` drops them). Ignored
// by faithful and tightened.
struct BoundOptions {
  BoundMethod method = BoundMethod::Faithful;
  bool capacity_rows = true;
};

struct HalfEdgeBuffers;  // private, src/analysis/half_edge_bounds.hpp
struct LpBoundsCache;    // private, src/analysis/lp_bounds.hpp

// Reusable buffers for Procedure 5.1: callers that bound many key line sets (Procedure 5.2,
// benchmarks) keep one workspace so that repeated calls allocate nothing. For BoundMethod::Lp
// it also keeps one CLP model per network, warm-started across key line sets. Not
// thread-safe: one workspace per thread.
class BoundsWorkspace {
 public:
  BoundsWorkspace();
  ~BoundsWorkspace();
  BoundsWorkspace(BoundsWorkspace&&) noexcept;
  BoundsWorkspace& operator=(BoundsWorkspace&&) noexcept;
  BoundsWorkspace(const BoundsWorkspace&) = delete;
  BoundsWorkspace& operator=(const BoundsWorkspace&) = delete;

  [[nodiscard]] HalfEdgeBuffers& buffers() { return *buffers_; }
  [[nodiscard]] LpBoundsCache& lpCache() { return *lp_; }

 private:
  std::unique_ptr<HalfEdgeBuffers> buffers_;
  std::unique_ptr<LpBoundsCache> lp_;
};

// Procedure 5.1, eqs. (104)-(123): bounds on every line flow given the key line set.
// Faithful fails (UnboundedCycle) exactly when the non-key lines contain a cycle; so does
// tightened (a key line on a cycle caps it: see docs in src/analysis/half_edge_bounds.hpp).
// Lp (docs/lp-method.md) never fails that way: with the capacity rows every bound is finite;
// without them a key-free cycle gives +-inf on its lines (status Ok). When no point of the
// range satisfies the key line limits the status is Infeasible, not satisficing (lines
// empty). Lp throws LpSolveError (flow_relaxation.hpp) only when CLP itself fails.
// The BoundMethod overloads use BoundOptions{method}.
[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        BoundMethod method);
[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        BoundMethod method, BoundsWorkspace& workspace);

[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        const BoundOptions& options);
[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        const BoundOptions& options, BoundsWorkspace& workspace);

// Theorem 5.1 test only (same computation, no per-line output kept; faithful and lp stop at
// the first failing line).
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           BoundMethod method);
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           BoundMethod method, BoundsWorkspace& workspace);
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           const BoundOptions& options);
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           const BoundOptions& options, BoundsWorkspace& workspace);

// Directed bounds UB(tail -> other end) / LB(tail -> other end) of line l (SPEC §8).
[[nodiscard]] double directedUpper(const Network& network, const FlowBounds& bounds, LineIndex l,
                                   BusIndex tail);
[[nodiscard]] double directedLower(const Network& network, const FlowBounds& bounds, LineIndex l,
                                   BusIndex tail);

}  // namespace cedplan
