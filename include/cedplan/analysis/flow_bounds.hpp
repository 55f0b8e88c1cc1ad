#pragma once
#include <memory>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// Bounds on the flow of one line in its given direction from -> to (eqs. 114-115).
// Values may be +-infinity (infinite bus upstream / downstream).
struct LineFlowBounds {
  double ub_sourcing = 0.0;  // src(from -> to)
  double ub_sinking = 0.0;   // snk(from -> to)
  double lb_sourcing = 0.0;  // -src(to -> from)
  double lb_sinking = 0.0;   // -snk(to -> from)
  double ub = 0.0;           // min(ub_sourcing, ub_sinking)
  double lb = 0.0;           // max(lb_sourcing, lb_sinking)
  bool ok = false;           // ub <= pmax and lb >= -pmax (Theorem 5.1, per line)
};

enum class BoundsStatus {
  Ok,
  UnboundedCycle,  // a cycle without a key line: Lemma 5.1 does not apply
};

struct FlowBounds {
  BoundsStatus status = BoundsStatus::Ok;
  std::vector<LineIndex> cycle;       // the key-free cycle's lines when UnboundedCycle
  bool satisficing = false;           // Theorem 5.1 verdict for the key line set
  std::vector<LineFlowBounds> lines;  // per line, empty when UnboundedCycle
};

struct HalfEdgeBuffers;  // private, src/analysis/half_edge_bounds.hpp

// Reusable buffers for Procedure 5.1: callers that bound many key line sets (Procedure 5.2,
// benchmarks) keep one workspace so that repeated calls allocate nothing. Not thread-safe:
// one workspace per thread.
class BoundsWorkspace {
 public:
  BoundsWorkspace();
  ~BoundsWorkspace();
  BoundsWorkspace(BoundsWorkspace&&) noexcept;
  BoundsWorkspace& operator=(BoundsWorkspace&&) noexcept;
  BoundsWorkspace(const BoundsWorkspace&) = delete;
  BoundsWorkspace& operator=(const BoundsWorkspace&) = delete;

  [[nodiscard]] HalfEdgeBuffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<HalfEdgeBuffers> buffers_;
};

// Procedure 5.1, eqs. (104)-(123): bounds on every line flow given the key line set.
// Faithful fails (UnboundedCycle) exactly when the non-key lines contain a cycle; so does
// tightened (a key line on a cycle caps it: see docs in src/analysis/half_edge_bounds.hpp).
[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        BoundMethod method);
[[nodiscard]] FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key,
                                        BoundMethod method, BoundsWorkspace& workspace);

// Theorem 5.1 test only (same computation, no per-line output kept; faithful stops at the
// first failing line).
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           BoundMethod method);
[[nodiscard]] bool isConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                           BoundMethod method, BoundsWorkspace& workspace);

// Directed bounds UB(tail -> other end) / LB(tail -> other end) of line l (SPEC §8).
[[nodiscard]] double directedUpper(const Network& network, const FlowBounds& bounds, LineIndex l,
                                   BusIndex tail);
[[nodiscard]] double directedLower(const Network& network, const FlowBounds& bounds, LineIndex l,
                                   BusIndex tail);

}  // namespace cedplan
