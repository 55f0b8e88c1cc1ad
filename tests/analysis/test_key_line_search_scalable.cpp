// Scalable Procedure 5.2 modes (SPEC §6, issue 4): minimal and irreducible against brute force,
// forced lines, time limit, determinism across thread counts, a 400-line network.
#include <catch2/catch.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/analysis/placement.hpp"
#include "support/example_networks.hpp"
#include "support/flow_oracle.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// Every method the build knows (lp joins once BoundMethod::Lp parses).
std::vector<BoundMethod> allMethods() {
  std::vector<BoundMethod> methods;
  for (const char* name : {"faithful", "tightened", "lp"})
    if (const auto m = parseEnum<BoundMethod>(name)) methods.push_back(*m);
  return methods;
}

bool deployable(const Network& net, const KeyLineSet& key) {
  for (const LineIndex l : key.lines())
    if (deployOptions(net, key, l, PlacementPolicy::Auto).empty()) return false;
  return true;
}

bool satisfices(const Network& net, const KeyLineSet& key, BoundMethod method) {
  return boundLineFlows(net, key, method).satisficing;
}

// Networks with at most max_lines lines: trees and meshes, some with an infinite bus.
std::vector<Network> smallNetworks(std::size_t count, std::size_t max_lines, std::uint64_t seed0) {
  std::vector<Network> nets;
  for (std::uint64_t seed = seed0; nets.size() < count; ++seed) {
    const std::size_t buses = 3 + seed % 9;                        // 3..11 buses
    const std::size_t extra = seed % 3 == 0 ? 0 : 1 + seed % 5;    // radial and meshed
    Network net = randomNetwork({buses, extra, 0.25, seed % 4 == 1}, seed);
    if (net.numLines() <= max_lines) nets.push_back(std::move(net));
  }
  return nets;
}

// Brute force, or nothing when the method refuses the network (lp throws when the range
// with the key limits admits no balanced operating point).
// For lp (an LP per bound) the satisficing sets come from one warm-started workspace instead
// of bruteForceSearch's fresh model per set; still every one of the 2^L subsets.
BruteForceSearch lpBruteForce(const Network& net, BoundMethod method) {
  const std::size_t num_lines = net.numLines();
  FlowBoundEvaluator evaluator(net, method);
  std::vector<KeyLineSet> satisficing;
  for (std::size_t mask = 0; mask < (std::size_t{1} << num_lines); ++mask) {
    KeyLineSet set(num_lines);
    for (std::size_t l = 0; l < num_lines; ++l)
      if ((mask >> l) & 1U) set.insert(LineIndex{l});
    if (evaluator.isSatisficing(set)) satisficing.push_back(set);
  }
  BruteForceSearch brute;
  for (const KeyLineSet& s : satisficing) {
    bool reducible = false;
    for (const LineIndex l : s.lines()) {
      KeyLineSet smaller = s;
      smaller.erase(l);
      reducible = reducible || std::find(satisficing.begin(), satisficing.end(), smaller) != satisficing.end();
    }
    if (!reducible) brute.irreducible.push_back(s);
  }
  std::size_t smallest = num_lines + 1;
  for (const KeyLineSet& s : brute.irreducible) smallest = std::min(smallest, s.size());
  for (const KeyLineSet& s : brute.irreducible)
    if (s.size() == smallest) brute.minimal.push_back(s);
  brute.satisficing = std::move(satisficing);
  return brute;
}

std::optional<BruteForceSearch> tryBruteForce(const Network& net, BoundMethod method) {
  try {
    if (method != BoundMethod::Faithful && method != BoundMethod::Tightened) return lpBruteForce(net, method);
    return bruteForceSearch(net, method);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::size_t> smallestSize(const std::vector<KeyLineSet>& sets) {
  std::optional<std::size_t> smallest;
  for (const KeyLineSet& s : sets)
    if (!smallest || s.size() < *smallest) smallest = s.size();
  return smallest;
}

void checkProofIndependently(const Network& net, const SearchResult& result, BoundMethod method) {
  const std::vector<KeyLineSet> irreducible = result.irreducible();
  const std::vector<IrreducibilityProof> proofs = result.proofs();
  REQUIRE(proofs.size() == irreducible.size());
  for (std::size_t i = 0; i < irreducible.size(); ++i) {
    const KeyLineSet& set = irreducible[i];
    CHECK(proofs[i].set == set);
    CHECK(satisfices(net, set, method));
    REQUIRE(proofs[i].removals.size() == set.size());
    for (const RemovalCheck& check : proofs[i].removals) {
      CHECK(set.contains(check.line));
      CHECK_FALSE(check.satisficing);
      KeyLineSet smaller = set;
      smaller.erase(check.line);
      CHECK_FALSE(satisfices(net, smaller, method));
    }
  }
}

SearchOptions scalable(SearchMode mode, BoundMethod method) {
  SearchOptions options;
  options.mode = mode;
  options.bounds.method = method;
  return options;
}

}  // namespace

TEST_CASE("minimal equals brute force on random networks, every method", "[search][scalable][property]") {
  for (const BoundMethod method : allMethods()) {
    // lp runs an LP per bound: brute force over 2^L sets is kept smaller for it.
    const std::size_t max_lines = method == BoundMethod::Faithful || method == BoundMethod::Tightened ? 14 : 10;
    const std::size_t count = method == BoundMethod::Faithful || method == BoundMethod::Tightened ? 110 : 130;
    std::size_t compared = 0;
    std::size_t solved = 0;
    std::size_t forced_seen = 0;
    for (const Network& net : smallNetworks(count, max_lines, 500)) {
      INFO(toString(method) << " " << net.name() << ", " << net.numLines() << " lines");
      const auto maybe_brute = tryBruteForce(net, method);
      if (!maybe_brute) continue;
      ++compared;
      const BruteForceSearch& brute = *maybe_brute;
      const SearchResult result = searchKeyLineSets(net, scalable(SearchMode::Minimal, method));
      REQUIRE(result.complete());
      REQUIRE(result.proven());
      const auto brute_min = smallestSize(brute.satisficing);
      if (!brute_min) {
        CHECK(result.minimal().empty());
        continue;
      }
      ++solved;
      REQUIRE(result.minimal().size() == 1);
      const KeyLineSet best = result.minimal().front();
      CHECK(best.size() == *brute_min);
      CHECK(result.minimumSize() == brute_min);
      CHECK(result.sizeBounds()->lower_bound == brute_min);
      CHECK(result.gap() == std::optional<std::size_t>{0});
      CHECK(std::find(brute.satisficing.begin(), brute.satisficing.end(), best) != brute.satisficing.end());
      CHECK(std::find(brute.minimal.begin(), brute.minimal.end(), best) != brute.minimal.end());
      checkProofIndependently(net, result, method);
      // Forced lines lie in every satisficing set.
      for (const LineIndex l : result.sizeBounds()->forced) {
        ++forced_seen;
        for (const KeyLineSet& s : brute.satisficing) CHECK(s.contains(l));
      }
    }
    INFO(toString(method) << ": " << compared << " networks compared, " << solved << " with a satisficing set");
    CHECK(compared >= 100);
    CHECK(solved >= count / 2);
    CHECK(forced_seen > 0);
  }
}

TEST_CASE("irreducible results are irreducible, checked independently", "[search][scalable][property]") {
  for (const BoundMethod method : allMethods()) {
    const std::size_t max_lines = method == BoundMethod::Lp ? 8 : 14;
    for (const Network& net : smallNetworks(method == BoundMethod::Lp ? 20 : 60, max_lines, 900)) {
      INFO(toString(method) << " " << net.name());
      const auto maybe_brute = tryBruteForce(net, method);
      if (!maybe_brute) continue;
      const SearchResult result = searchKeyLineSets(net, scalable(SearchMode::Irreducible, method));
      CHECK(result.complete());
      if (maybe_brute->satisficing.empty()) {  // lp: E itself can fail (no point within the limits)
        CHECK(result.irreducible().empty());
        continue;
      }
      REQUIRE_FALSE(result.irreducible().empty());  // E satisfices, so a descent ends somewhere
      checkProofIndependently(net, result, method);
      CHECK(result.sizeBounds()->lower_bound.value() <= result.upperBound().value());
      if (method != BoundMethod::Faithful) {  // monotone: no satisficing proper subset at all
        const BruteForceSearch& brute = *maybe_brute;
        for (const KeyLineSet& set : result.irreducible())
          CHECK(std::find(brute.irreducible.begin(), brute.irreducible.end(), set) != brute.irreducible.end());
      }
    }
  }
}

TEST_CASE("faithful-satisficing sets pass tightened (the relaxation the search prunes with)", "[search][scalable]") {
  for (const Network& net : smallNetworks(40, 12, 1300)) {
    const BruteForceSearch faithful = bruteForceSearch(net, BoundMethod::Faithful);
    for (const KeyLineSet& s : faithful.satisficing) CHECK(satisfices(net, s, BoundMethod::Tightened));
  }
}

TEST_CASE("deployable minimal equals brute force over deployable satisficing sets", "[search][scalable][property]") {
  std::size_t compared = 0, shortcuts = 0, crowded = 0;
  for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
    for (const Network& net : smallNetworks(40, 12, 1700)) {
      INFO(toString(method) << " " << net.name());
      const BruteForceSearch brute = bruteForceSearch(net, method);
      std::vector<KeyLineSet> ok;
      for (const KeyLineSet& s : brute.satisficing)
        if (deployable(net, s)) ok.push_back(s);
      SearchOptions options = scalable(SearchMode::Minimal, method);
      options.deployable = true;
      const SearchResult result = searchKeyLineSets(net, options);
      REQUIRE(result.proven());
      // The short proofs that no deployable set exists: each named line is in every satisficing
      // set and has a network-bus end; or keying every line without one fails.
      for (const LineIndex l : result.summary.needed_undeployable) {
        const Line& line = net.line(l);
        CHECK((net.bus(line.from).kind == BusKind::Network || net.bus(line.to).kind == BusKind::Network));
        for (const KeyLineSet& set : brute.satisficing) CHECK(set.contains(l));
      }
      if (result.summary.placeable_fail) {
        KeyLineSet placeable(net.numLines());
        for (std::size_t l = 0; l < net.numLines(); ++l) {
          const Line& line = net.line(LineIndex{l});
          if (net.bus(line.from).kind != BusKind::Network && net.bus(line.to).kind != BusKind::Network)
            placeable.insert(LineIndex{l});
        }
        CHECK_FALSE(satisfices(net, placeable, BoundMethod::Tightened));
      }
      // Or each named line is in every satisficing set, and each of its ends is no inverter or
      // carries another line that every satisficing set contains (so no key set deploys it).
      for (const LineIndex l : result.summary.needed_crowded) {
        const Line& line = net.line(l);
        for (const KeyLineSet& set : brute.satisficing) CHECK(set.contains(l));
        for (const BusIndex end : {line.from, line.to}) {
          if (net.bus(end).kind != BusKind::Inverter) continue;
          bool carries_forced = false;
          for (std::size_t m = 0; m < net.numLines() && !carries_forced; ++m) {
            const Line& other = net.line(LineIndex{m});
            if (m == l.value() || (other.from != end && other.to != end)) continue;
            carries_forced = std::all_of(brute.satisficing.begin(), brute.satisficing.end(),
                                         [&](const KeyLineSet& set) { return set.contains(LineIndex{m}); });
          }
          CHECK(carries_forced);
        }
      }
      crowded += result.summary.needed_crowded.empty() ? 0 : 1;
      const bool short_proof = !result.summary.needed_undeployable.empty() || result.summary.placeable_fail ||
                               !result.summary.needed_crowded.empty();
      shortcuts += short_proof ? 1 : 0;
      const auto smallest = smallestSize(ok);
      if (!smallest) {
        CHECK(result.minimal().empty());
        continue;
      }
      CHECK_FALSE(short_proof);
      ++compared;
      REQUIRE(result.minimal().size() == 1);
      CHECK(result.minimal().front().size() == *smallest);
      CHECK(std::find(ok.begin(), ok.end(), result.minimal().front()) != ok.end());
    }
  }
  CHECK(compared >= 10);
  CHECK(shortcuts >= 3);
  WARN(crowded << " proofs by crowded forced lines");
}

TEST_CASE("six-bus radial: minimal and irreducible are {3-4} for every method", "[search][scalable][golden]") {
  const Network net = sixBusRadial();
  KeyLineSet only_3_4(net.numLines());
  only_3_4.insert(lineId(net, "3-4"));
  for (const BoundMethod method : allMethods()) {
    INFO(toString(method));
    for (const SearchMode mode : {SearchMode::Minimal, SearchMode::Irreducible}) {
      const SearchResult result = searchKeyLineSets(net, scalable(mode, method));
      CHECK(result.complete());
      CHECK(result.proven());
      CHECK(result.minimal() == std::vector<KeyLineSet>{only_3_4});
      CHECK(result.irreducible() == std::vector<KeyLineSet>{only_3_4});
      CHECK(result.minimumSize() == std::optional<std::size_t>{1});
      CHECK(result.sizeBounds()->forced == std::vector<LineIndex>{lineId(net, "3-4")});
    }
  }
}

TEST_CASE("one and two threads give identical results", "[search][scalable]") {
  for (const std::uint64_t seed : {11u, 12u, 13u}) {
    const Network net = randomNetwork({30, 8 + seed % 3, 0.2, seed == 12}, seed);
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
      for (const SearchMode mode : {SearchMode::Minimal, SearchMode::Irreducible}) {
        SearchOptions options = scalable(mode, method);
        options.time_limit = 30.0;
        options.threads = 1;
        const SearchResult one = searchKeyLineSets(net, options);
        options.threads = 2;
        const SearchResult two = searchKeyLineSets(net, options);
        INFO(toString(method) << " seed " << seed);
        CHECK(one.complete());  // not stopped by the clock, else the comparison is moot
        if (mode == SearchMode::Minimal) CHECK(one.proven());
        CHECK(one.minimal() == two.minimal());
        CHECK(one.irreducible() == two.irreducible());
        CHECK(one.sizeBounds()->forced == two.sizeBounds()->forced);
        CHECK(one.sizeBounds()->lower_bound == two.sizeBounds()->lower_bound);
        CHECK(one.tested() == two.tested());
        CHECK(one.proven() == two.proven());
      }
    }
  }
}

TEST_CASE("a tiny time limit returns the best set, a lower bound and the gap", "[search][scalable]") {
  const Network net = randomNetwork({250, 150, 0.2, false}, 4242);
  SearchOptions options = scalable(SearchMode::Minimal, BoundMethod::Tightened);
  options.time_limit = 1e-3;
  const SearchResult result = searchKeyLineSets(net, options);
  CHECK_FALSE(result.complete());
  CHECK_FALSE(result.proven());
  CHECK_FALSE(result.minimumSize().has_value());
  REQUIRE(result.sizeBounds()->lower_bound.has_value());
  CHECK(result.summary.stopped_by == SearchStop::TimeLimit);
  if (!result.minimal().empty()) {
    CHECK(*result.sizeBounds()->lower_bound <= result.minimal().front().size());
    CHECK(result.gap() == result.minimal().front().size() - *result.sizeBounds()->lower_bound);
    CHECK(satisfices(net, result.minimal().front(), BoundMethod::Tightened));
  }
}

TEST_CASE("400-line network: minimal tightened and faithful end with a proof or a gap", "[search][scalable][large]") {
  const Network net = randomNetwork({300, 100, 0.2, false}, 2024);
  REQUIRE(net.numLines() == 399);
  for (const BoundMethod method : {BoundMethod::Tightened, BoundMethod::Faithful}) {
    SearchOptions options = scalable(SearchMode::Minimal, method);
    options.time_limit = 20.0;
    const auto start = std::chrono::steady_clock::now();
    const SearchResult result = searchKeyLineSets(net, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "[search timing] 399 lines, " << toString(method) << ": " << seconds << " s, proven "
              << result.proven() << ", size " << (result.minimal().empty() ? 0 : result.minimal().front().size())
              << ", lower bound " << result.sizeBounds()->lower_bound.value_or(0) << ", tested " << result.tested() << "\n";
    CHECK(seconds < 25.0);
    REQUIRE(result.minimal().size() == 1);
    CHECK(satisfices(net, result.minimal().front(), method));
    CHECK(*result.sizeBounds()->lower_bound <= result.minimal().front().size());
  }
}

TEST_CASE("faithful on a 299-line radial network: stopped at the limit with a proven bound and a gap", "[search][scalable][large]") {
  // Faithful is not monotone: below the tightened lower bound each candidate that passes
  // tightened but fails faithful excludes only itself, so large gaps close slowly.
  const Network net = randomNetwork({300, 0, 0.2, false}, 1);
  SearchOptions options = scalable(SearchMode::Minimal, BoundMethod::Faithful);
  options.time_limit = 2.0;
  const SearchResult result = searchKeyLineSets(net, options);
  REQUIRE(result.minimal().size() == 1);
  const KeyLineSet best = result.minimal().front();
  CHECK(satisfices(net, best, BoundMethod::Faithful));
  REQUIRE(result.sizeBounds()->lower_bound.has_value());
  CHECK(*result.sizeBounds()->lower_bound <= best.size());
  CHECK(result.gap() == best.size() - *result.sizeBounds()->lower_bound);
  CHECK(result.proven() == (result.gap() == std::optional<std::size_t>{0}));
  CHECK(result.complete() == result.proven());
  for (const LineIndex l : result.sizeBounds()->forced) CHECK(best.contains(l));
  std::cout << "[search timing] 299-line radial, faithful, 2 s limit: size " << best.size() << ", lower bound "
            << *result.sizeBounds()->lower_bound << ", proven " << result.proven() << "\n";
}
