#pragma once
// Private engine of Procedure 5.1: the src/snk recursion on directed half-edges.
//
// Half-edge h = 2*l + d of line l runs from -> to when d = 0 and to -> from when d = 1.
// Each half-edge carries two values (SPEC §5): src (HalfEdgeKind::Sourcing) and snk
// (HalfEdgeKind::Sinking). src(a->b) depends on src(c->a) for every other line (c,a) at a;
// snk(a->b) depends on snk(b->p) for every other line (b,p) at b.
//
// Faithful: a key half-edge is the constant pmax, so the dependencies form a DAG exactly
// when the non-key lines form a forest; a cycle of non-key lines is reported instead.
//
// Tightened: a key half-edge is min(pmax, recursive value). Its recursion may run around a
// cycle (through key lines), so the values are defined as the greatest fixpoint of the
// capped recursion (each iterate from +inf is a valid bound, so is the limit). It is
// computed by a memoized DFS in which a dependency still on the DFS stack reads as +inf
// (every such dependency cycle contains a key line, whose cap min(pmax, +inf) = pmax stops
// the +inf), followed by a worklist refinement that lowers values until nothing changes.
// On a tree there are no dependency cycles and the DFS alone is exact. Only a cycle with no
// key line at all is unbounded, exactly as for faithful. The fixpoint is never above the
// faithful values and shrinks when key lines are added, which makes the test monotone.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// Theorem 5.1 test slack, p.u.: sums of many terms round; a bound equal to pmax in exact
// arithmetic must pass (and refinement stops within kRefinementTolerance of the fixpoint).
inline constexpr double kSatisficingTolerance = 1e-9;
// Relative decrease a tightened refinement step must achieve to count as progress; stops
// ulp-level churn (values only ever decrease, so stopping early keeps them valid bounds).
inline constexpr double kRefinementTolerance = 1e-12;
// Refinement budget per half-edge; a range whose recursion decreases forever around a
// cycle admits no balanced operating point, and the values reached are still valid bounds.
inline constexpr std::size_t kRefinementUpdatesPerHalfEdge = 64;

enum class HalfEdgeKind : std::size_t { Sourcing = 0, Sinking = 1 };

[[nodiscard]] inline std::size_t halfEdge(LineIndex l, bool reversed) {
  return 2 * l.value() + (reversed ? 1 : 0);
}
[[nodiscard]] inline LineIndex lineOf(std::size_t half_edge) { return LineIndex{half_edge / 2}; }

struct HalfEdgeFrame {
  std::size_t half_edge = 0;
  std::size_t next = 0;  // next incidence of the pivot bus to read
  double sum = 0.0;
};

struct BusFrame {
  BusIndex bus;
  std::size_t parent_line = 0;  // line index, or kNoLine at a DFS root
  std::size_t next = 0;
};

// Every buffer Procedure 5.1 needs, sized on first use and reused afterwards.
struct HalfEdgeBuffers {
  std::array<std::vector<double>, 2> value;         // [kind][half-edge]
  std::array<std::vector<std::uint8_t>, 2> state;   // HalfEdgeState per [kind][half-edge]
  std::array<std::vector<std::uint8_t>, 2> provisional;  // read a +inf placeholder
  std::vector<HalfEdgeFrame> stack;
  std::vector<std::size_t> queue;                   // refinement ring buffer
  std::vector<std::uint8_t> queued;
  std::vector<std::uint8_t> bus_state;              // key-free cycle search
  std::vector<std::size_t> bus_position;            // position on the bus DFS stack
  std::vector<BusFrame> bus_stack;
  std::vector<LineIndex> cycle;                     // the key-free cycle found, in order
};

// True (and buffers.cycle filled, lines in order around the cycle) when the lines not in
// `key` contain a cycle (Lemma 5.1 then does not apply).
[[nodiscard]] bool findKeyFreeCycle(const Network& network, const KeyLineSet& key,
                                    HalfEdgeBuffers& buffers);

// Evaluates src/snk on half-edges. Precondition: findKeyFreeCycle() returned false.
class HalfEdgeEvaluator {
 public:
  HalfEdgeEvaluator(const Network& network, const KeyLineSet& key, BoundMethod method,
                    HalfEdgeBuffers& buffers);

  // src (Sourcing) or snk (Sinking) of a half-edge. Faithful evaluates lazily (memoized);
  // tightened evaluates everything on first use.
  [[nodiscard]] double value(HalfEdgeKind kind, std::size_t half_edge);
  void evaluateAll();
  // False when the tightened refinement ran out of budget (values valid, not the fixpoint).
  [[nodiscard]] bool converged() const { return converged_; }

 private:
  [[nodiscard]] bool isKey(LineIndex l) const;
  [[nodiscard]] BusIndex pivot(HalfEdgeKind kind, std::size_t half_edge) const;
  [[nodiscard]] std::size_t dependency(HalfEdgeKind kind, LineIndex l, BusIndex pivot) const;
  [[nodiscard]] double base(HalfEdgeKind kind, std::size_t half_edge) const;
  [[nodiscard]] double capped(std::size_t half_edge, double recursive) const;
  [[nodiscard]] double recompute(HalfEdgeKind kind, std::size_t half_edge) const;
  void evaluateFrom(HalfEdgeKind kind, std::size_t root);
  void refine(HalfEdgeKind kind);

  const Network& network_;
  const KeyLineSet& key_;
  BoundMethod method_;
  HalfEdgeBuffers& buffers_;
  bool all_evaluated_ = false;
  bool converged_ = true;
};

}  // namespace cedplan
