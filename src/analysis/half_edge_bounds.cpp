#include "analysis/half_edge_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace cedplan {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
enum : std::uint8_t { kUnvisited = 0, kOnStack = 1, kDone = 2 };

constexpr std::size_t index(HalfEdgeKind kind) { return static_cast<std::size_t>(kind); }

// The half-edge a dependency / dependent of `kind` uses at a bus, given the incidence's
// half-edge into that bus: src reads lines into the pivot, snk lines out of it.
constexpr std::uint32_t toward(HalfEdgeKind kind, std::uint32_t in_half_edge) {
  return kind == HalfEdgeKind::Sourcing ? in_half_edge : in_half_edge ^ 1U;
}
}  // namespace

HalfEdgeEvaluator::HalfEdgeEvaluator(BoundMethod method, HalfEdgeBuffers& buffers)
    : method_(method), buffers_(buffers), topology_(buffers.topology) {
  const std::size_t num_half_edges = topology_.tail.size();
  for (std::size_t k = 0; k < 2; ++k) {
    buffers_.value[k].resize(num_half_edges);
    buffers_.state[k].assign(num_half_edges, kUnvisited);
    buffers_.provisional[k].assign(num_half_edges, 0);
  }
  buffers_.stack.clear();
}

bool HalfEdgeEvaluator::isKey(std::uint32_t h) const { return topology_.key_cap[h / 2] < kInf; }

// src(a->b) sums over the lines at a = tail; snk(a->b) over the lines at b = tail of b->a.
std::uint32_t HalfEdgeEvaluator::pivot(HalfEdgeKind kind, std::uint32_t h) const {
  return kind == HalfEdgeKind::Sourcing ? topology_.tail[h] : topology_.tail[h ^ 1U];
}

double HalfEdgeEvaluator::base(HalfEdgeKind kind, std::uint32_t h) const {
  return kind == HalfEdgeKind::Sourcing ? topology_.source_base[pivot(kind, h)]
                                        : topology_.sink_base[pivot(kind, h)];
}

double HalfEdgeEvaluator::recompute(HalfEdgeKind kind, std::uint32_t h) const {
  const std::uint32_t at = pivot(kind, h);
  const auto& values = buffers_.value[index(kind)];
  double sum = base(kind, h);
  for (std::uint32_t i = topology_.offset[at]; i < topology_.offset[at + 1]; ++i) {
    const std::uint32_t in = topology_.in_half_edge[i];
    if (in / 2 != h / 2) sum += values[toward(kind, in)];
  }
  return std::min(topology_.key_cap[h / 2], sum);
}

HalfEdgeFrame HalfEdgeEvaluator::frameFor(HalfEdgeKind kind, std::uint32_t h) const {
  const std::uint32_t at = pivot(kind, h);
  const bool hub_allowed = method_ == BoundMethod::Faithful || topology_.radial;
  const bool hub = hub_allowed && topology_.offset[at + 1] - topology_.offset[at] > kHubDegree;
  return {h, topology_.offset[at], base(kind, h), hub};
}

// All half-edges whose recursion sums over the lines at `bus` (all of its dependencies done):
// the sum over "every line but one" is prefix + suffix.
void HalfEdgeEvaluator::evaluateHub(HalfEdgeKind kind, std::uint32_t bus) {
  const std::size_t k = index(kind);
  auto& values = buffers_.value[k];
  auto& state = buffers_.state[k];
  auto& suffix = buffers_.suffix;
  const std::uint32_t first = topology_.offset[bus];
  const std::uint32_t degree = topology_.offset[bus + 1] - first;
  suffix.resize(degree + 1);
  suffix[degree] = 0.0;
  for (std::uint32_t i = degree; i-- > 0;)
    suffix[i] = suffix[i + 1] + values[toward(kind, topology_.in_half_edge[first + i])];
  const double bus_base = kind == HalfEdgeKind::Sourcing ? topology_.source_base[bus] : topology_.sink_base[bus];
  double prefix = 0.0;
  for (std::uint32_t i = 0; i < degree; ++i) {
    const std::uint32_t in = topology_.in_half_edge[first + i];
    const std::uint32_t h = toward(kind, in) ^ 1U;  // the half-edge with this pivot on this line
    const double recursive = bus_base + (prefix + suffix[i + 1]);
    if (method_ == BoundMethod::Tightened) {
      values[h] = std::min(topology_.key_cap[h / 2], recursive);
      state[h] = kDone;
    } else if (!isKey(h)) {
      values[h] = recursive;
      state[h] = kDone;
    }
    prefix += values[toward(kind, in)];
  }
}

// Procedure 5.1, eqs. (104)-(111) / (116)-(123): memoized, with an explicit stack so that
// deep radial networks cannot overflow the call stack. Values lie in (-inf, +inf], so the
// sums never meet inf - inf.
void HalfEdgeEvaluator::evaluateFrom(HalfEdgeKind kind, std::uint32_t root) {
  const std::size_t k = index(kind);
  auto& state = buffers_.state[k];
  auto& values = buffers_.value[k];
  auto& stack = buffers_.stack;
  const bool faithful = method_ == BoundMethod::Faithful;

  if (state[root] == kDone) return;
  if (faithful && isKey(root)) {
    values[root] = topology_.key_cap[root / 2];
    state[root] = kDone;
    return;
  }
  state[root] = kOnStack;
  stack.push_back(frameFor(kind, root));
  while (!stack.empty()) {
    HalfEdgeFrame& frame = stack.back();
    const std::uint32_t h = frame.half_edge;
    const std::uint32_t end = topology_.offset[pivot(kind, h) + 1];
    std::uint32_t descend_to = 0;
    bool descended = false;
    while (frame.next < end) {
      const std::uint32_t in = topology_.in_half_edge[frame.next];
      const std::uint32_t d = toward(kind, in);
      if (in / 2 == h / 2 && !frame.hub) {
        ++frame.next;
      } else if (state[d] == kDone) {
        frame.sum += values[d];
        ++frame.next;
      } else if (state[d] == kOnStack) {
        // A dependency cycle; it holds a key line (findKeyFreeCycle ran first), which caps it.
        frame.sum = kInf;
        buffers_.provisional[k][h] = 1;
        ++frame.next;
      } else if (faithful && isKey(d)) {
        values[d] = topology_.key_cap[d / 2];
        state[d] = kDone;
      } else {
        descend_to = d;  // read again once it is done
        descended = true;
        break;
      }
    }
    if (descended) {
      state[descend_to] = kOnStack;
      stack.push_back(frameFor(kind, descend_to));
      continue;
    }
    if (frame.hub) {
      evaluateHub(kind, pivot(kind, h));
    } else {
      values[h] = faithful ? frame.sum : std::min(topology_.key_cap[h / 2], frame.sum);
      state[h] = kDone;
    }
    stack.pop_back();
  }
}

// Tightened only: lower values to the greatest fixpoint, starting from the half-edges whose
// DFS evaluation read a +inf placeholder. Values only decrease and each stays a valid bound.
void HalfEdgeEvaluator::refine(HalfEdgeKind kind) {
  const std::size_t k = index(kind);
  const auto& provisional = buffers_.provisional[k];
  if (std::find(provisional.begin(), provisional.end(), std::uint8_t{1}) == provisional.end()) return;
  const std::size_t num_half_edges = topology_.tail.size();
  auto& values = buffers_.value[k];
  auto& queue = buffers_.queue;
  auto& queued = buffers_.queued;
  queue.resize(num_half_edges);
  queued.assign(num_half_edges, 0);
  std::size_t head = 0;
  std::size_t count = 0;
  const auto push = [&](std::uint32_t h) {
    if (queued[h] != 0) return;
    queued[h] = 1;
    queue[(head + count) % num_half_edges] = h;
    ++count;
  };
  for (std::uint32_t h = 0; h < num_half_edges; ++h)
    if (provisional[h] != 0) push(h);

  std::size_t budget = kRefinementUpdatesPerHalfEdge * num_half_edges;
  while (count > 0) {
    if (budget-- == 0) {
      converged_ = false;
      return;
    }
    const std::uint32_t h = queue[head];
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
    // Dependents: src(a->b) feeds src(b->c) (lines at b); snk(a->b) feeds snk(p->a) (at a).
    const std::uint32_t at = kind == HalfEdgeKind::Sourcing ? topology_.tail[h ^ 1U] : topology_.tail[h];
    for (std::uint32_t i = topology_.offset[at]; i < topology_.offset[at + 1]; ++i) {
      const std::uint32_t in = topology_.in_half_edge[i];
      if (in / 2 != h / 2) push(toward(kind, in) ^ 1U);
    }
  }
}

void HalfEdgeEvaluator::evaluateAll() {
  if (all_evaluated_) return;
  const auto num_half_edges = static_cast<std::uint32_t>(topology_.tail.size());
  for (const HalfEdgeKind kind : {HalfEdgeKind::Sourcing, HalfEdgeKind::Sinking}) {
    for (std::uint32_t h = 0; h < num_half_edges; ++h) evaluateFrom(kind, h);
    if (method_ == BoundMethod::Tightened) refine(kind);
  }
  all_evaluated_ = true;
}

double HalfEdgeEvaluator::value(HalfEdgeKind kind, std::size_t h) {
  if (method_ == BoundMethod::Tightened) {
    evaluateAll();
  } else {
    evaluateFrom(kind, static_cast<std::uint32_t>(h));
  }
  return buffers_.value[index(kind)][h];
}

}  // namespace cedplan
