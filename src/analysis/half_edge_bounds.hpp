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

// Buses of larger degree get all their half-edges evaluated at once, from prefix and suffix
// sums of the bus's dependencies (O(deg) instead of O(deg^2); no subtraction, so no
// inf - inf and no cancellation). Below it, the direct sum is cheaper. Used where that adds
// no dependency cycle: faithful always (non-key lines form a forest), tightened on radial
// networks; tightened on meshes keeps the direct sums (O(deg^2) at a hub).
inline constexpr std::size_t kHubDegree = 16;

enum class HalfEdgeKind : std::size_t { Sourcing = 0, Sinking = 1 };

[[nodiscard]] inline std::size_t halfEdge(LineIndex l, bool reversed) {
  return 2 * l.value() + (reversed ? 1 : 0);
}
[[nodiscard]] inline LineIndex lineOf(std::size_t half_edge) { return LineIndex{half_edge / 2}; }

struct HalfEdgeFrame {
  std::uint32_t half_edge = 0;
  std::uint32_t next = 0;  // next incidence of the pivot bus to read
  double sum = 0.0;
  bool hub = false;        // evaluates all half-edges of its pivot (see kHubDegree)
};

struct BusFrame {
  std::uint32_t bus = 0;
  std::uint32_t parent_line = 0;  // line index, or kNoLine at a DFS root
  std::uint32_t next = 0;
};

// Compact copy of what the recursion reads, rebuilt by prepareHalfEdges() in two sequential
// passes over the lines, so that the DFS touches small arrays instead of Bus/Line records.
struct HalfEdgeTopology {
  std::vector<std::uint32_t> offset;        // incidences of bus b: [offset[b], offset[b+1])
  std::vector<std::uint32_t> in_half_edge;  // per incidence: the half-edge into the bus (line order)
  std::vector<std::uint32_t> tail;          // per half-edge: its tail bus
  std::vector<double> source_base;          // per bus: pg_max
  std::vector<double> sink_base;            // per bus: pl_max - pg_min
  std::vector<double> key_cap;              // per line: pmax if key line, else +inf
  bool radial = false;                      // L + 1 = N (networks are connected)
};

// Every buffer Procedure 5.1 needs, sized on first use and reused afterwards.
struct HalfEdgeBuffers {
  HalfEdgeTopology topology;
  std::array<std::vector<double>, 2> value;         // [kind][half-edge]
  std::array<std::vector<std::uint8_t>, 2> state;   // DFS state per [kind][half-edge]
  std::array<std::vector<std::uint8_t>, 2> provisional;  // read a +inf placeholder
  std::vector<HalfEdgeFrame> stack;
  std::vector<double> suffix;                       // hub evaluation scratch
  std::vector<std::uint32_t> queue;                 // refinement ring buffer
  std::vector<std::uint8_t> queued;
  std::vector<std::uint8_t> bus_state;              // key-free cycle search
  std::vector<std::uint32_t> bus_position;          // position on the bus DFS stack
  std::vector<BusFrame> bus_stack;
  std::vector<LineIndex> cycle;                     // the key-free cycle found, in order
};

// Fills buffers.topology for this network and key line set (networks up to 2^31 lines).
void prepareHalfEdges(const Network& network, const KeyLineSet& key, HalfEdgeBuffers& buffers);

// True (and buffers.cycle filled, lines in order around the cycle) when the lines not in
// the key line set contain a cycle (Lemma 5.1 then does not apply). After prepareHalfEdges().
[[nodiscard]] bool findKeyFreeCycle(HalfEdgeBuffers& buffers);

// Evaluates src/snk on half-edges. Preconditions: prepareHalfEdges() ran and
// findKeyFreeCycle() returned false.
class HalfEdgeEvaluator {
 public:
  HalfEdgeEvaluator(BoundMethod method, HalfEdgeBuffers& buffers);

  // src (Sourcing) or snk (Sinking) of a half-edge. Faithful evaluates lazily (memoized);
  // tightened evaluates everything on first use.
  [[nodiscard]] double value(HalfEdgeKind kind, std::size_t half_edge);
  void evaluateAll();
  // False when the tightened refinement ran out of budget (values valid, not the fixpoint).
  [[nodiscard]] bool converged() const { return converged_; }

 private:
  [[nodiscard]] bool isKey(std::uint32_t half_edge) const;
  [[nodiscard]] std::uint32_t pivot(HalfEdgeKind kind, std::uint32_t half_edge) const;
  [[nodiscard]] double base(HalfEdgeKind kind, std::uint32_t half_edge) const;
  [[nodiscard]] double recompute(HalfEdgeKind kind, std::uint32_t half_edge) const;
  [[nodiscard]] HalfEdgeFrame frameFor(HalfEdgeKind kind, std::uint32_t half_edge) const;
  void evaluateHub(HalfEdgeKind kind, std::uint32_t bus);
  void evaluateFrom(HalfEdgeKind kind, std::uint32_t root);
  void refine(HalfEdgeKind kind);

  BoundMethod method_;
  HalfEdgeBuffers& buffers_;
  const HalfEdgeTopology& topology_;
  bool all_evaluated_ = false;
  bool converged_ = true;
};

}  // namespace cedplan
