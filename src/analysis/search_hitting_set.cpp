#include "analysis/search_hitting_set.hpp"

#include <algorithm>
#include <numeric>

namespace cedplan::search {

namespace {
// Read the clock once per this many branch-and-bound nodes (the work budget: at every node).
constexpr std::uint64_t kClockStride = 256;

class UnionFind {
 public:
  void reset(std::size_t n) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  bool unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[a] = b;
    return true;
  }

 private:
  std::vector<std::size_t> parent_;
};

class BranchAndBound {
 public:
  BranchAndBound(const HittingSetProblem& problem, std::size_t limit, const Deadline& deadline)
      : p_(problem), net_(*problem.network), limit_(limit), deadline_(deadline) {
    const std::size_t num_lines = net_.numLines();
    // Cores by size for the packing bound; lines by how many cores they hit for branching.
    order_.resize(p_.cores.size());
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return p_.cores[a].count() < p_.cores[b].count(); });
    std::vector<std::size_t> frequency(num_lines, 0);
    for (const LineBits& core : p_.cores) core.forEach([&](std::size_t l) { ++frequency[l]; });
    rank_.resize(num_lines);
    std::vector<std::size_t> lines(num_lines);
    std::iota(lines.begin(), lines.end(), std::size_t{0});
    std::stable_sort(lines.begin(), lines.end(),
                     [&](std::size_t a, std::size_t b) { return frequency[a] > frequency[b]; });
    for (std::size_t r = 0; r < num_lines; ++r) rank_[lines[r]] = r;
  }

  HittingSearch run() {
    HittingSearch out;
    LineBits chosen = p_.fixed;
    LineBits excluded(net_.numLines());
    const bool found = explore(chosen, chosen.count(), excluded);
    out.nodes = nodes_;
    if (stopped_) {
      out.outcome = HittingOutcome::Stopped;
    } else if (found) {
      out.outcome = HittingOutcome::Found;
      out.set = found_;
    } else {
      out.outcome = HittingOutcome::None;
    }
    return out;
  }

 private:
  // The rest E \ X: false if the excluded lines already close a cycle (no forest can keep
  // them all); otherwise its cyclomatic number, and one cycle's free lines in `cycle`.
  bool analyseRest(const LineBits& chosen, const LineBits& excluded, std::size_t& cyclomatic,
                   std::vector<std::size_t>& cycle) {
    const std::size_t num_lines = net_.numLines();
    uf_.reset(net_.numBuses());
    forest_.clear();
    cyclomatic = 0;
    std::optional<std::size_t> closing;
    const auto ends = [&](std::size_t l) {
      const Line& line = net_.line(LineIndex{l});
      return std::pair{line.from.value(), line.to.value()};
    };
    bool excluded_acyclic = true;
    excluded.forEach([&](std::size_t l) {
      const auto [a, b] = ends(l);
      if (!uf_.unite(a, b)) excluded_acyclic = false;
      forest_.push_back(l);
    });
    if (!excluded_acyclic) return false;
    for (std::size_t l = 0; l < num_lines; ++l) {
      if (chosen.test(l) || excluded.test(l)) continue;
      const auto [a, b] = ends(l);
      if (uf_.unite(a, b)) {
        forest_.push_back(l);
      } else {
        ++cyclomatic;
        if (!closing) closing = l;
      }
    }
    cycle.clear();
    if (closing) {
      // The closing line plus the forest path between its ends (breadth-first search).
      const auto [from, to] = ends(*closing);
      // Buffers kept across nodes: a node costs no allocation once they have grown.
      auto& adjacent = adjacent_;
      adjacent.resize(net_.numBuses());
      for (auto& next : adjacent) next.clear();
      for (const std::size_t l : forest_) {
        const auto [a, b] = ends(l);
        adjacent[a].push_back({l, b});
        adjacent[b].push_back({l, a});
      }
      auto& via = via_;
      via.assign(net_.numBuses(), num_lines);
      auto& seen = seen_;
      seen.assign(net_.numBuses(), 0);
      auto& queue = queue_;
      queue.assign(1, from);
      seen[from] = 1;
      for (std::size_t head = 0; head < queue.size() && seen[to] == 0; ++head)
        for (const auto& [l, next] : adjacent[queue[head]])
          if (seen[next] == 0) {
            seen[next] = 1;
            via[next] = l;
            queue.push_back(next);
          }
      cycle.push_back(*closing);
      for (std::size_t bus = to; bus != from;) {
        const std::size_t l = via[bus];
        if (!excluded.test(l)) cycle.push_back(l);
        const auto [a, b] = ends(l);
        bus = a == bus ? b : a;
      }
    }
    return true;
  }

  bool explore(LineBits& chosen, std::size_t size, LineBits& excluded) {
    ++nodes_;
    if (deadline_.overBudget(nodes_) || (nodes_ % kClockStride == 0 && deadline_.passed(nodes_))) stopped_ = true;
    if (stopped_ || size > limit_) return false;
    std::size_t cyclomatic = 0;
    std::vector<std::size_t> branch;
    if (p_.acyclic_rest) {
      if (!analyseRest(chosen, excluded, cyclomatic, branch)) return false;
      if (size + cyclomatic > limit_) return false;
    }
    // Uncovered cores: the packing bound, and the one with the fewest free lines.
    LineBits used(net_.numLines());
    std::size_t packing = 0;
    std::optional<std::size_t> pick;
    std::size_t pick_free = 0;
    for (const std::size_t c : order_) {
      const LineBits& core = p_.cores[c];
      if (core.intersects(chosen)) continue;
      const std::size_t n_free = core.countWithout(excluded);  // the core's free lines: core \ X
      if (n_free == 0) return false;
      if (!pick || n_free < pick_free) {
        pick = c;
        pick_free = n_free;
      }
      if (!core.intersectsWithout(excluded, used)) {
        used.orWithout(core, excluded);
        ++packing;
      }
    }
    if (size + packing > limit_) return false;
    if (pick) {
      branch = p_.cores[*pick].without(excluded).indices();
    } else if (cyclomatic == 0) {
      found_ = chosen;
      return true;
    }
    std::stable_sort(branch.begin(), branch.end(), [&](std::size_t a, std::size_t b) { return rank_[a] < rank_[b]; });
    std::size_t excluded_here = 0;
    bool found = false;
    for (const std::size_t l : branch) {
      chosen.set(l);
      found = explore(chosen, size + 1, excluded);
      chosen.reset(l);
      if (found || stopped_) break;
      excluded.set(l);
      ++excluded_here;
    }
    for (std::size_t i = 0; i < excluded_here; ++i) excluded.reset(branch[i]);
    return found;
  }

  const HittingSetProblem& p_;
  const Network& net_;
  std::size_t limit_;
  const Deadline& deadline_;
  std::vector<std::size_t> order_;
  std::vector<std::size_t> rank_;
  UnionFind uf_;
  std::vector<std::size_t> forest_;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> adjacent_;
  std::vector<std::size_t> via_;
  std::vector<char> seen_;
  std::vector<std::size_t> queue_;
  LineBits found_;
  std::uint64_t nodes_ = 0;
  bool stopped_ = false;
};
}  // namespace

std::size_t cyclomaticNumber(const Network& network, const LineBits& lines) {
  UnionFind uf;
  uf.reset(network.numBuses());
  std::size_t cyclomatic = 0;
  for (const std::size_t l : lines.indices()) {
    const Line& line = network.line(LineIndex{l});
    if (!uf.unite(line.from.value(), line.to.value())) ++cyclomatic;
  }
  return cyclomatic;
}

HittingSearch findHittingSet(const HittingSetProblem& problem, std::size_t limit, const Deadline& deadline) {
  return BranchAndBound(problem, limit, deadline).run();
}

}  // namespace cedplan::search
