// Key-free cycle detection for Procedure 5.1 (Lemma 5.1 needs a key line on every cycle).
#include <limits>

#include "analysis/half_edge_bounds.hpp"

namespace cedplan {

namespace {
constexpr std::size_t kNoLine = std::numeric_limits<std::size_t>::max();
enum : std::uint8_t { kUnseen = 0, kOnStack = 1, kFinished = 2 };

bool isKeyLine(const KeyLineSet& key, LineIndex l) {
  return l.value() < key.numLines() && key.contains(l);
}
}  // namespace

// Iterative DFS over the buses using non-key lines only. In an undirected DFS the first
// non-tree line met leads to a bus on the stack; the stack path from there is the cycle.
bool findKeyFreeCycle(const Network& network, const KeyLineSet& key, HalfEdgeBuffers& buffers) {
  const std::size_t n = network.numBuses();
  buffers.bus_state.assign(n, kUnseen);
  buffers.bus_position.resize(n);
  buffers.bus_stack.clear();
  buffers.cycle.clear();
  auto& stack = buffers.bus_stack;

  for (std::size_t root = 0; root < n; ++root) {
    if (buffers.bus_state[root] != kUnseen) continue;
    buffers.bus_state[root] = kOnStack;
    buffers.bus_position[root] = 0;
    stack.push_back({BusIndex{root}, kNoLine, 0});
    while (!stack.empty()) {
      BusFrame& frame = stack.back();
      const auto incidences = network.incident(frame.bus);
      if (frame.next == incidences.size()) {
        buffers.bus_state[frame.bus.value()] = kFinished;
        stack.pop_back();
        continue;
      }
      const Incidence incidence = incidences[frame.next++];
      if (isKeyLine(key, incidence.line) || incidence.line.value() == frame.parent_line) continue;
      const std::size_t other = incidence.neighbor.value();
      if (buffers.bus_state[other] == kOnStack) {
        for (std::size_t i = buffers.bus_position[other] + 1; i < stack.size(); ++i)
          buffers.cycle.push_back(LineIndex{stack[i].parent_line});
        buffers.cycle.push_back(incidence.line);
        stack.clear();
        return true;
      }
      if (buffers.bus_state[other] == kUnseen) {
        buffers.bus_state[other] = kOnStack;
        buffers.bus_position[other] = stack.size();
        stack.push_back({incidence.neighbor, incidence.line.value(), 0});
      }
    }
  }
  return false;
}

}  // namespace cedplan
