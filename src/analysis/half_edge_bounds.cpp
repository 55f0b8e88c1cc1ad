#include "analysis/half_edge_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace cedplan {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
enum : std::uint8_t { kUnvisited = 0, kOnStack = 1, kDone = 2 };

constexpr std::size_t index(HalfEdgeKind kind) { return static_cast<std::size_t>(kind); }

// Half-edge of line l pointing into bus x / out of bus x.
std::size_t intoBus(const Network& network, LineIndex l, BusIndex x) {
  return halfEdge(l, network.line(l).to != x);
}
std::size_t outOfBus(const Network& network, LineIndex l, BusIndex x) {
  return halfEdge(l, network.line(l).from != x);
}
BusIndex tailOf(const Network& network, std::size_t h) {
  const Line& line = network.line(lineOf(h));
  return h % 2 == 0 ? line.from : line.to;
}
BusIndex headOf(const Network& network, std::size_t h) {
  const Line& line = network.line(lineOf(h));
  return h % 2 == 0 ? line.to : line.from;
}
}  // namespace

HalfEdgeEvaluator::HalfEdgeEvaluator(const Network& network, const KeyLineSet& key,
                                     BoundMethod method, HalfEdgeBuffers& buffers)
    : network_(network), key_(key), method_(method), buffers_(buffers) {
  const std::size_t num_half_edges = 2 * network.numLines();
  for (std::size_t k = 0; k < 2; ++k) {
    buffers_.value[k].resize(num_half_edges);
    buffers_.state[k].assign(num_half_edges, kUnvisited);
    buffers_.provisional[k].assign(num_half_edges, 0);
  }
  buffers_.stack.clear();
}

bool HalfEdgeEvaluator::isKey(LineIndex l) const {
  return l.value() < key_.numLines() && key_.contains(l);
}

BusIndex HalfEdgeEvaluator::pivot(HalfEdgeKind kind, std::size_t h) const {
  return kind == HalfEdgeKind::Sourcing ? tailOf(network_, h) : headOf(network_, h);
}

std::size_t HalfEdgeEvaluator::dependency(HalfEdgeKind kind, LineIndex l, BusIndex at) const {
  return kind == HalfEdgeKind::Sourcing ? intoBus(network_, l, at) : outOfBus(network_, l, at);
}

double HalfEdgeEvaluator::base(HalfEdgeKind kind, std::size_t h) const {
  if (kind == HalfEdgeKind::Sourcing) return network_.bus(tailOf(network_, h)).pg_max;
  const Bus& head = network_.bus(headOf(network_, h));
  return head.pl_max - head.pg_min;
}

double HalfEdgeEvaluator::capped(std::size_t h, double recursive) const {
  const LineIndex l = lineOf(h);
  return isKey(l) ? std::min(network_.line(l).pmax, recursive) : recursive;
}

double HalfEdgeEvaluator::recompute(HalfEdgeKind kind, std::size_t h) const {
  const BusIndex at = pivot(kind, h);
  const auto& values = buffers_.value[index(kind)];
  double sum = base(kind, h);
  for (const Incidence& incidence : network_.incident(at))
    if (incidence.line != lineOf(h)) sum += values[dependency(kind, incidence.line, at)];
  return capped(h, sum);
}

// Procedure 5.1, eqs. (104)-(111) / (116)-(123): memoized, with an explicit stack so that
// deep radial networks cannot overflow the call stack. Values lie in (-inf, +inf], so the
// sums never meet inf - inf.
void HalfEdgeEvaluator::evaluateFrom(HalfEdgeKind kind, std::size_t root) {
  const std::size_t k = index(kind);
  auto& state = buffers_.state[k];
  auto& values = buffers_.value[k];
  auto& stack = buffers_.stack;
  const bool faithful = method_ == BoundMethod::Faithful;
  const auto is_constant = [&](std::size_t h) { return faithful && isKey(lineOf(h)); };

  if (state[root] == kDone) return;
  if (is_constant(root)) {
    values[root] = network_.line(lineOf(root)).pmax;
    state[root] = kDone;
    return;
  }
  state[root] = kOnStack;
  stack.push_back({root, 0, base(kind, root)});
  while (!stack.empty()) {
    const std::size_t top = stack.size() - 1;
    const std::size_t h = stack[top].half_edge;
    const BusIndex at = pivot(kind, h);
    const auto incidences = network_.incident(at);
    bool descended = false;
    while (stack[top].next < incidences.size() && !descended) {
      const Incidence incidence = incidences[stack[top].next++];
      if (incidence.line == lineOf(h)) continue;
      const std::size_t d = dependency(kind, incidence.line, at);
      if (state[d] == kDone) {
        stack[top].sum += values[d];
      } else if (state[d] == kOnStack) {
        // A dependency cycle; it holds a key line (findKeyFreeCycle ran first), which caps it.
        stack[top].sum = kInf;
        buffers_.provisional[k][h] = 1;
      } else if (is_constant(d)) {
        values[d] = network_.line(lineOf(d)).pmax;
        state[d] = kDone;
        stack[top].sum += values[d];
      } else {
        --stack[top].next;  // read d again once it is done
        state[d] = kOnStack;
        stack.push_back({d, 0, base(kind, d)});
        descended = true;
      }
    }
    if (descended) continue;
    values[h] = faithful ? stack[top].sum : capped(h, stack[top].sum);
    state[h] = kDone;
    stack.pop_back();
  }
}

// Tightened only: lower values to the greatest fixpoint, starting from the half-edges whose
// DFS evaluation read a +inf placeholder. Values only decrease and each stays a valid bound.
void HalfEdgeEvaluator::refine(HalfEdgeKind kind) {
  const std::size_t k = index(kind);
  const std::size_t num_half_edges = buffers_.value[k].size();
  auto& values = buffers_.value[k];
  auto& queue = buffers_.queue;
  auto& queued = buffers_.queued;
  queue.resize(num_half_edges);
  queued.assign(num_half_edges, 0);
  std::size_t head = 0;
  std::size_t count = 0;
  const auto push = [&](std::size_t h) {
    if (queued[h] != 0) return;
    queued[h] = 1;
    queue[(head + count) % num_half_edges] = h;
    ++count;
  };
  for (std::size_t h = 0; h < num_half_edges; ++h)
    if (buffers_.provisional[k][h] != 0) push(h);

  std::size_t budget = kRefinementUpdatesPerHalfEdge * num_half_edges;
  while (count > 0) {
    if (budget-- == 0) {
      converged_ = false;
      return;
    }
    const std::size_t h = queue[head];
    head = (head + 1) % num_half_edges;
    --count;
    queued[h] = 0;
    const double old_value = values[h];
    const double new_value = recompute(kind, h);
    const bool lower = std::isinf(old_value)
                           ? new_value < old_value
                           : new_value < old_value - kRefinementTolerance * std::max(1.0, std::abs(old_value));
    if (!lower) continue;
    values[h] = new_value;
    // Dependents: src(a->b) feeds src(b->c); snk(a->b) feeds snk(p->a).
    const BusIndex at = kind == HalfEdgeKind::Sourcing ? headOf(network_, h) : tailOf(network_, h);
    for (const Incidence& incidence : network_.incident(at)) {
      if (incidence.line == lineOf(h)) continue;
      push(kind == HalfEdgeKind::Sourcing ? outOfBus(network_, incidence.line, at)
                                          : intoBus(network_, incidence.line, at));
    }
  }
}

void HalfEdgeEvaluator::evaluateAll() {
  if (all_evaluated_) return;
  const std::size_t num_half_edges = 2 * network_.numLines();
  for (const HalfEdgeKind kind : {HalfEdgeKind::Sourcing, HalfEdgeKind::Sinking}) {
    for (std::size_t h = 0; h < num_half_edges; ++h) evaluateFrom(kind, h);
    if (method_ == BoundMethod::Tightened) refine(kind);
  }
  all_evaluated_ = true;
}

double HalfEdgeEvaluator::value(HalfEdgeKind kind, std::size_t h) {
  if (method_ == BoundMethod::Tightened) {
    evaluateAll();
  } else {
    evaluateFrom(kind, h);
  }
  return buffers_.value[index(kind)][h];
}

}  // namespace cedplan
