// Procedure 5.2 (SPEC §6), mode all: the public example, brute force, time limit, refusal.
#include <catch2/catch.hpp>
#include <algorithm>
#include <random>

#include "cedplan/report/outcome_text.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "support/example_networks.hpp"
#include "support/flow_oracle.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

TEST_CASE("six-bus radial, faithful: 16 satisficing sets, unique minimal {3-4}", "[search][golden]") {
  const Network net = sixBusRadial();
  SearchOptions options;
  options.bounds.method = BoundMethod::Faithful;
  REQUIRE_FALSE(searchIsHopeless(net, options));
  const SearchResult result = searchKeyLineSets(net, options);
  CHECK(result.complete());
  CHECK(result.satisficing().size() == 16);
  KeyLineSet only_3_4(net.numLines());
  only_3_4.insert(lineId(net, "3-4"));
  CHECK(result.irreducible() == std::vector<KeyLineSet>{only_3_4});
  CHECK(result.minimal() == std::vector<KeyLineSet>{only_3_4});
  CHECK(result.minimumSize() == std::optional<std::size_t>{1});
  CHECK(result.tested() >= result.satisficing().size());
  CHECK(searchNote(options, result).find("not monotone") != std::string::npos);
  // Every listed set passes the test, each is listed once, in size-then-lines order.
  CHECK(result.satisficing() == sortedBySizeThenLines(result.satisficing()));
  for (const KeyLineSet& set : result.satisficing()) CHECK(isConstraintSatisficing(net, set, BoundMethod::Faithful));
  CHECK(result.satisficing().back() == KeyLineSet::all(net.numLines()));
}

TEST_CASE("six-bus radial: faithful search equals brute force there", "[search]") {
  // The 16 sets are exactly the supersets of {3-4}; nothing hides below a failing set.
  const Network net = sixBusRadial();
  const BruteForceSearch brute = bruteForceSearch(net, BoundMethod::Faithful);
  const SearchResult result = searchKeyLineSets(net, {});
  CHECK(result.satisficing() == brute.satisficing);
  CHECK(result.irreducible() == brute.irreducible);
}

TEST_CASE("tightened search equals brute force on small random networks", "[search][property]") {
  std::size_t networks = 0;
  std::size_t with_solutions = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const std::size_t buses = 3 + seed % 6;                  // 3..8 buses
    const std::size_t extra = seed % 3 == 0 ? 0 : seed % 4;  // radial and meshed
    const Network net = randomNetwork({buses, extra, 0.2, seed % 5 == 0}, 7000 + seed);
    if (net.numLines() > 10) continue;
    ++networks;
    SearchOptions options;
    options.bounds.method = BoundMethod::Tightened;
    const SearchResult result = searchKeyLineSets(net, options);
    const BruteForceSearch brute = bruteForceSearch(net, BoundMethod::Tightened);
    INFO("seed " << seed << ", " << net.numLines() << " lines");
    REQUIRE(result.complete());
    CHECK(result.satisficing() == brute.satisficing);
    CHECK(result.irreducible() == brute.irreducible);
    CHECK(result.minimal() == brute.minimal);
    if (!brute.minimal.empty()) {
      ++with_solutions;
      CHECK(result.minimumSize() == brute.minimal.front().size());
    }
    CHECK(result.tested() <= (std::uint64_t{1} << net.numLines()));
    CHECK(searchNote(options, result).find("monotone") != std::string::npos);
  }
  CHECK(networks >= 30);
  CHECK(with_solutions >= 30);
}

TEST_CASE("faithful search finds only truly satisficing sets on random networks", "[search][property]") {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Network net = randomNetwork({3 + seed % 5, seed % 3, 0.2, seed % 4 == 0}, 8100 + seed);
    const SearchResult result = searchKeyLineSets(net, {});
    const BruteForceSearch brute = bruteForceSearch(net, BoundMethod::Faithful);
    INFO("seed " << seed);
    // Pruning may miss sets below failing ones, never invent any.
    for (const KeyLineSet& set : result.satisficing())
      CHECK(std::find(brute.satisficing.begin(), brute.satisficing.end(), set) != brute.satisficing.end());
    for (const KeyLineSet& set : result.irreducible()) {
      for (const LineIndex l : set.lines()) {
        KeyLineSet smaller = set;
        smaller.erase(l);
        CHECK_FALSE(isConstraintSatisficing(net, smaller, BoundMethod::Faithful));
      }
    }
  }
}

TEST_CASE("a tiny time limit stops the search with a partial result", "[search]") {
  const Network net = randomNetwork({16, 4, 0.2, false}, 31337);
  SearchOptions options;
  options.bounds.method = BoundMethod::Tightened;
  options.time_limit = 1e-4;
  const SearchResult result = searchKeyLineSets(net, options);
  CHECK_FALSE(result.complete());
  CHECK(result.tested() < (std::uint64_t{1} << net.numLines()));
  CHECK(result.summary.stopped_by == SearchStop::TimeLimit);
  CHECK(searchNote(options, result).find("stopped by the time limit") != std::string::npos);
  for (const KeyLineSet& set : result.satisficing()) CHECK(isConstraintSatisficing(net, set, BoundMethod::Tightened));
}

TEST_CASE("mode all refuses large networks unless forced", "[search]") {
  const Network net = randomNetwork({20, 10, 0.2, false}, 4);
  REQUIRE(net.numLines() == 29);
  SearchOptions options;
  CHECK(searchIsHopeless(net, options));  // the CLI's refusal message: tests/cli/test_cli.cpp
  options.force = true;
  CHECK_FALSE(searchIsHopeless(net, options));
  options.force = false;
  options.max_lines_for_all = 29;
  CHECK_FALSE(searchIsHopeless(net, options));
  CHECK_FALSE(searchIsHopeless(sixBusRadial(), SearchOptions{}));
}
