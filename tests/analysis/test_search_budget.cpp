// SearchOptions::work_limit: a deterministic work budget (Theorem 5.1 tests + hitting-set nodes).
// The same network and options must give byte-identical search JSON whatever the thread count
// and across runs, also when the budget cuts the search; a budget the search does not reach
// changes nothing.
#include <catch2/catch.hpp>
#include <string>

#include "cedplan/report/outcome_text.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/model/network_generator.hpp"
#include "cedplan/report/json_report.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using cedplan::testing::randomNetwork;

namespace {

SearchOptions budgeted(SearchMode mode, BoundMethod method, std::optional<std::uint64_t> budget, std::size_t threads) {
  SearchOptions options;
  options.mode = mode;
  options.bounds.method = method;
  options.search_budget = budget;
  options.threads = threads;
  return options;
}

std::string searchJson(const Network& net, const SearchOptions& options) {
  return searchReport(net, options, searchKeyLineSets(net, options)).dump();
}

}  // namespace

TEST_CASE("a work budget that cuts the search gives byte-identical JSON for 1 and 2 threads and across runs",
          "[search][budget]") {
  // `cedplan generate --buses 30 --extra-lines 3 --network-fraction 0 --seed 1`: its deployable
  // minimal search (what `design` runs) needs more than 50 units of work, irreducible
  // more than 50. (The batch default's typical input, the same with 10 % passive buses, is now
  // proven without a deployable set in 38 tests: its forced lines crowd each other.)
  const Network batch_net = generateNetwork({30, 3, 0.0}, 1);
  // `cedplan generate --buses 60 --extra-lines 25 --seed 515`: irreducible needs > 150 tests,
  // minimal (which starts bottom-up) more than 40.
  const Network mesh = generateNetwork({60, 25}, 515);
  struct Case {
    const Network* net;
    SearchMode mode;
    bool deployable;
    std::uint64_t budget;
  };
  for (const Case& c : {Case{&batch_net, SearchMode::Minimal, true, 40}, Case{&batch_net, SearchMode::Minimal, true, 50},
                        Case{&batch_net, SearchMode::Irreducible, true, 50}, Case{&mesh, SearchMode::Irreducible, false, 150},
                        Case{&mesh, SearchMode::Minimal, false, 40}}) {
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened, BoundMethod::Lp}) {
      INFO(c.net->name() << ' ' << toString(method) << ' ' << toString(c.mode) << " budget " << c.budget);
      const auto options = [&](std::size_t threads) {
        SearchOptions o = budgeted(c.mode, method, c.budget, threads);
        o.deployable = c.deployable;
        return o;
      };
      const SearchResult cut = searchKeyLineSets(*c.net, options(1));
      REQUIRE_FALSE(cut.complete());  // the budget stopped it, else the comparison is moot
      CHECK_FALSE(cut.proven());
      CHECK_FALSE(cut.interrupted());
      CHECK(cut.summary.stopped_by == SearchStop::WorkBudget);
      const std::string one = searchJson(*c.net, options(1));
      CHECK(one == searchJson(*c.net, options(2)));
      CHECK(one == searchJson(*c.net, options(2)));
      CHECK(one == searchJson(*c.net, options(1)));
    }
  }
}

TEST_CASE("mode all stops after exactly the budgeted number of tests", "[search][budget]") {
  // `cedplan generate --buses 9 --extra-lines 4 --seed 77`: 12 lines, the top-down walk tests 144.
  const Network net = generateNetwork({9, 4}, 77);
  REQUIRE(net.numLines() == 12);
  const SearchResult full = searchKeyLineSets(net, budgeted(SearchMode::All, BoundMethod::Tightened, std::nullopt, 1));
  REQUIRE(full.complete());
  REQUIRE(full.tested() > 100);
  const SearchResult cut = searchKeyLineSets(net, budgeted(SearchMode::All, BoundMethod::Tightened, 100, 1));
  CHECK_FALSE(cut.complete());
  CHECK(cut.tested() == 100);  // one unit per test, checked before each test
  CHECK(cut.summary.stopped_by == SearchStop::WorkBudget);
  CHECK(searchNote(budgeted(SearchMode::All, BoundMethod::Tightened, 100, 1), cut).find("stopped by the work budget after 100 tests") != std::string::npos);
  // A budget one above the full search's test count is never reached.
  const auto exact = budgeted(SearchMode::All, BoundMethod::Tightened, full.tested() + 1, 1);
  CHECK(searchJson(net, exact) == searchJson(net, budgeted(SearchMode::All, BoundMethod::Tightened, std::nullopt, 1)));
}

TEST_CASE("a budget the search does not reach gives the same JSON as no budget", "[search][budget]") {
  for (const std::uint64_t seed : {11u, 12u}) {
    const Network net = randomNetwork({30, 8 + seed % 3, 0.2, seed == 12}, seed);
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
      for (const SearchMode mode : {SearchMode::Minimal, SearchMode::Irreducible}) {
        INFO(toString(method) << ' ' << toString(mode) << " seed " << seed);
        const SearchResult free = searchKeyLineSets(net, budgeted(mode, method, std::nullopt, 2));
        REQUIRE(free.complete());  // within the default 50 s wall-clock limit
        const std::string unbudgeted = searchJson(net, budgeted(mode, method, std::nullopt, 2));
        CHECK(searchJson(net, budgeted(mode, method, std::uint64_t{1} << 40, 2)) == unbudgeted);
        CHECK(searchJson(net, budgeted(mode, method, std::uint64_t{1} << 40, 1)) == unbudgeted);
      }
    }
  }
}

TEST_CASE("mode all stops at the memory cap, with the lists so far", "[search][budget]") {
  // `cedplan generate --buses 9 --extra-lines 4 --seed 77`: the full walk tests 144 sets.
  const Network net = generateNetwork({9, 4}, 77);
  SearchOptions options = budgeted(SearchMode::All, BoundMethod::Tightened, std::nullopt, 1);
  const SearchResult full = searchKeyLineSets(net, options);
  REQUIRE(full.complete());
  // Each tested set is charged 3 x (sizeof(KeyLineSet) + 8 bytes of bits + 4 pointers), and a
  // satisficing one 100 bytes per line besides (its ids in the report). E (12 lines) passes.
  const std::size_t per_test = 3 * (sizeof(KeyLineSet) + 8 + 4 * sizeof(void*));
  options.memory_cap_bytes = per_test + 12 * 100;  // room for E alone
  const SearchResult capped = searchKeyLineSets(net, options);
  CHECK(capped.summary.stopped_by == SearchStop::MemoryCap);
  CHECK(capped.tested() == 1);
  CHECK(capped.satisficing().size() == 1);
  options.memory_cap_bytes = 20'000;
  const SearchResult more = searchKeyLineSets(net, options);
  CHECK(more.summary.stopped_by == SearchStop::MemoryCap);
  CHECK(more.tested() > 1);
  CHECK(more.tested() < full.tested());
  for (const KeyLineSet& set : more.satisficing()) CHECK(isConstraintSatisficing(net, set, BoundMethod::Tightened));
}
