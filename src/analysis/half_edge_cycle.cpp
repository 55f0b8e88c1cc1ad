// Compact half-edge topology and key-free cycle detection for Procedure 5.1.
#include <limits>

#include "analysis/half_edge_bounds.hpp"

namespace cedplan {

namespace {
constexpr std::uint32_t kNoLine = std::numeric_limits<std::uint32_t>::max();
enum : std::uint8_t { kUnseen = 0, kOnStack = 1, kFinished = 2 };
}  // namespace

void prepareHalfEdges(const Network& network, const KeyLineSet& key, HalfEdgeBuffers& buffers) {
  HalfEdgeTopology& t = buffers.topology;
  const std::size_t n = network.numBuses();
  const std::size_t num_lines = network.numLines();
  t.radial = num_lines + 1 == n;
  t.offset.assign(n + 1, 0);
  t.tail.resize(2 * num_lines);
  t.key_cap.resize(num_lines);
  for (std::size_t l = 0; l < num_lines; ++l) {
    const Line& line = network.line(LineIndex{l});
    ++t.offset[line.from.value() + 1];
    ++t.offset[line.to.value() + 1];
    t.tail[2 * l] = static_cast<std::uint32_t>(line.from.value());
    t.tail[2 * l + 1] = static_cast<std::uint32_t>(line.to.value());
    const bool is_key = l < key.numLines() && key.contains(LineIndex{l});
    t.key_cap[l] = is_key ? line.pmax : std::numeric_limits<double>::infinity();
  }
  for (std::size_t b = 0; b < n; ++b) t.offset[b + 1] += t.offset[b];
  t.in_half_edge.resize(2 * num_lines);
  // Fill in line order, so each bus lists its lines in line order (as Network::incident does).
  buffers.bus_position.assign(t.offset.begin(), t.offset.end() - 1);
  for (std::size_t l = 0; l < num_lines; ++l) {
    const auto h = static_cast<std::uint32_t>(2 * l);
    t.in_half_edge[buffers.bus_position[t.tail[h]]++] = h + 1;  // to -> from enters `from`
    t.in_half_edge[buffers.bus_position[t.tail[h + 1]]++] = h;  // from -> to enters `to`
  }
  t.source_base.resize(n);
  t.sink_base.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    t.source_base[b] = bus.pg_max;
    t.sink_base[b] = bus.pl_max - bus.pg_min;
  }
}

// Iterative DFS over the buses using non-key lines only. In an undirected DFS the first
// non-tree line met leads to a bus on the stack; the stack path from there is the cycle.
bool findKeyFreeCycle(HalfEdgeBuffers& buffers) {
  const HalfEdgeTopology& t = buffers.topology;
  const std::size_t n = t.source_base.size();
  buffers.bus_state.assign(n, kUnseen);
  buffers.bus_position.resize(n);
  buffers.bus_stack.clear();
  buffers.cycle.clear();
  auto& stack = buffers.bus_stack;
  const auto is_key = [&](std::uint32_t line) { return t.key_cap[line] < std::numeric_limits<double>::infinity(); };

  for (std::uint32_t root = 0; root < n; ++root) {
    if (buffers.bus_state[root] != kUnseen) continue;
    buffers.bus_state[root] = kOnStack;
    buffers.bus_position[root] = 0;
    stack.push_back({root, kNoLine, t.offset[root]});
    while (!stack.empty()) {
      BusFrame& frame = stack.back();
      if (frame.next == t.offset[frame.bus + 1]) {
        buffers.bus_state[frame.bus] = kFinished;
        stack.pop_back();
        continue;
      }
      const std::uint32_t in = t.in_half_edge[frame.next++];
      const std::uint32_t line = in / 2;
      if (is_key(line) || line == frame.parent_line) continue;
      const std::uint32_t other = t.tail[in];
      if (buffers.bus_state[other] == kOnStack) {
        for (std::size_t i = buffers.bus_position[other] + 1; i < stack.size(); ++i)
          buffers.cycle.push_back(LineIndex{stack[i].parent_line});
        buffers.cycle.push_back(LineIndex{line});
        stack.clear();
        return true;
      }
      if (buffers.bus_state[other] == kUnseen) {
        buffers.bus_state[other] = kOnStack;
        buffers.bus_position[other] = static_cast<std::uint32_t>(stack.size());
        stack.push_back({other, line, t.offset[other]});
      }
    }
  }
  return false;
}

}  // namespace cedplan
