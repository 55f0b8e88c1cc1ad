// Procedure 5.1 (SPEC §5): golden tables, hand-worked examples, and properties against an
// exact tree-flow oracle.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "cedplan/analysis/flow_bounds.hpp"
#include "support/example_networks.hpp"
#include "support/flow_oracle.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGoldenEpsilon = 1e-12;
constexpr double kFlowSlack = 1e-9;  // p.u., oracle flows vs bounds

struct Row {
  const char* id;
  bool key;
  double ub_sourcing, ub_sinking, lb_sourcing, lb_sinking, ub, lb, pmax;
  bool ok;
};

void checkRow(const Network& net, const FlowBounds& fb, const KeyLineSet& key, const Row& row) {
  INFO("line " << row.id);
  const LineIndex l = lineId(net, row.id);
  const LineFlowBounds& b = fb.lines.at(l.value());
  const auto same = [](double actual, double expected) {
    if (std::isinf(expected)) return actual == expected;
    return actual == Approx(expected).epsilon(kGoldenEpsilon).margin(kGoldenEpsilon);
  };
  CHECK(key.contains(l) == row.key);
  CHECK(same(b.ub_sourcing, row.ub_sourcing));
  CHECK(same(b.ub_sinking, row.ub_sinking));
  CHECK(same(b.lb_sourcing, row.lb_sourcing));
  CHECK(same(b.lb_sinking, row.lb_sinking));
  CHECK(same(b.ub, row.ub));
  CHECK(same(b.lb, row.lb));
  CHECK(net.line(l).pmax == row.pmax);
  CHECK(b.ok == row.ok);
}

KeyLineSet keys(const Network& net, std::initializer_list<const char*> ids) {
  KeyLineSet set(net.numLines());
  for (const char* id : ids) set.insert(lineId(net, id));
  return set;
}

// Adds lines of reported key-free cycles until Procedure 5.1 succeeds.
KeyLineSet breakAllCycles(const Network& net, KeyLineSet key) {
  for (;;) {
    const FlowBounds fb = boundLineFlows(net, key, BoundMethod::Faithful);
    if (fb.status == BoundsStatus::Ok) return key;
    key.insert(fb.cycle.front());
  }
}

bool notLooser(double tightened, double faithful, bool upper) {
  if (faithful == (upper ? kInf : -kInf)) return true;
  const double slack = 1e-12 * (1.0 + std::abs(faithful));
  return upper ? tightened <= faithful + slack : tightened >= faithful - slack;
}
}  // namespace

TEST_CASE("bound method names parse and print", "[bounds]") {
  CHECK(parseEnum<BoundMethod>("faithful") == BoundMethod::Faithful);
  CHECK(parseEnum<BoundMethod>("tightened") == BoundMethod::Tightened);
  CHECK_FALSE(parseEnum<BoundMethod>("lp-ish").has_value());
  CHECK(std::string(toString(BoundMethod::Faithful)) == "faithful");
  CHECK(std::string(toString(BoundMethod::Tightened)) == "tightened");
}

TEST_CASE("six-bus radial, E_Key empty reproduces Table 5.2", "[bounds][golden]") {
  const Network net = sixBusRadial();
  const KeyLineSet key(net.numLines());
  const FlowBounds fb = boundLineFlows(net, key, BoundMethod::Faithful);
  REQUIRE(fb.status == BoundsStatus::Ok);
  CHECK_FALSE(fb.satisficing);
  CHECK_FALSE(isConstraintSatisficing(net, key, BoundMethod::Faithful));
  const Row rows[] = {
      {"1-3", false, 1.0, 13.0, -5.0, -1.0, 1.0, -1.0, 1.5, true},
      {"2-3", false, 1.0, 13.0, -5.0, -1.0, 1.0, -1.0, 1.5, true},
      {"3-4", false, 3.0, 7.0, -3.0, -7.0, 3.0, -3.0, 1.0, false},
      {"4-5", false, 5.0, 1.0, -1.0, -13.0, 1.0, -1.0, 1.5, true},
      {"4-6", false, 5.0, 1.0, -1.0, -13.0, 1.0, -1.0, 1.5, true},
  };
  for (const Row& row : rows) checkRow(net, fb, key, row);
  // No key line: tightened is the same recursion.
  const FlowBounds t = boundLineFlows(net, key, BoundMethod::Tightened);
  for (const Row& row : rows) checkRow(net, t, key, row);
}

TEST_CASE("six-bus radial, E_Key = {3-4} reproduces Table 5.3", "[bounds][golden]") {
  const Network net = sixBusRadial();
  const KeyLineSet key = keys(net, {"3-4"});
  const FlowBounds fb = boundLineFlows(net, key, BoundMethod::Faithful);
  REQUIRE(fb.status == BoundsStatus::Ok);
  CHECK(fb.satisficing);
  CHECK(isConstraintSatisficing(net, key, BoundMethod::Faithful));
  const Row rows[] = {
      {"1-3", false, 1.0, 7.0, -3.0, -1.0, 1.0, -1.0, 1.5, true},
      {"2-3", false, 1.0, 7.0, -3.0, -1.0, 1.0, -1.0, 1.5, true},
      {"3-4", true, 1.0, 1.0, -1.0, -1.0, 1.0, -1.0, 1.0, true},
      {"4-5", false, 3.0, 1.0, -1.0, -7.0, 1.0, -1.0, 1.5, true},
      {"4-6", false, 3.0, 1.0, -1.0, -7.0, 1.0, -1.0, 1.5, true},
  };
  for (const Row& row : rows) checkRow(net, fb, key, row);
  // Tightened: src(3->4) = min(1, 1 + 1 + 1) = 1 and snk(3->4) = min(1, 4 + 1 + 1 + 1) = 1,
  // so the caps bind and the table is unchanged.
  const FlowBounds t = boundLineFlows(net, key, BoundMethod::Tightened);
  for (const Row& row : rows) checkRow(net, t, key, row);
}

TEST_CASE("directed bounds follow the line direction", "[bounds]") {
  const Network net = sixBusRadial();
  const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), BoundMethod::Faithful);
  const LineIndex l = lineId(net, "3-4");
  CHECK(directedUpper(net, fb, l, busId(net, "3")) == 3.0);
  CHECK(directedLower(net, fb, l, busId(net, "3")) == -3.0);
  const LineIndex m = lineId(net, "1-3");
  CHECK(directedUpper(net, fb, m, busId(net, "3")) == 1.0);   // -lb(1-3)
  CHECK(directedLower(net, fb, m, busId(net, "3")) == -1.0);  // -ub(1-3)
  CHECK(directedUpper(net, fb, m, busId(net, "1")) == 1.0);
}

TEST_CASE("star6 bounds worked by hand", "[bounds]") {
  // Hub 1: network bus, pg = 0, pl_max = 5. Spokes 2..6: pg in [-1, 1], pl_max = 1, pmax 2.
  // Line 1->k: src(1->k) = 0 + 4 spokes * 1 = 4; snk(1->k) = 1 - (-1) = 2;
  // src(k->1) = 1; snk(k->1) = 5 - 0 + 4 * 2 = 13. So (4, 2, -1, -13, ub 2, lb -1): all ok.
  const Network net = star6();
  const KeyLineSet key(net.numLines());
  for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
    const FlowBounds fb = boundLineFlows(net, key, method);
    REQUIRE(fb.status == BoundsStatus::Ok);
    CHECK(fb.satisficing);
    for (const char* id : {"1-2", "1-3", "1-4", "1-5", "1-6"})
      checkRow(net, fb, key, {id, false, 4.0, 2.0, -1.0, -13.0, 2.0, -1.0, 2.0, true});
  }
}

TEST_CASE("grid-tied three-bus: the infinite bus makes some bounds infinite", "[bounds]") {
  // Bus 1: pg [0,1], pl 5. Bus 2: pg [-2,2], pl 6. Bus 3: network, pl 6. Bus 4: infinite
  // (pg = +-inf, pl 0). Lines 1->2 (pmax 7), 2->3 (7), 2->4 (3.5).
  // E_Key = {}:  src(1->2) = 1, snk(1->2) = 6+2 + snk(2->3) 6 + snk(2->4) inf = inf,
  //   src(2->1) = 2 + 0 + inf, snk(2->1) = 5  -> (1, inf, -inf, -5, 1, -5) ok;
  //   2->3: src = 2+1+inf, snk = 6, src(3->2) = 0, snk(3->2) = 8+5+inf -> (inf, 6, 0, -inf, 6, 0);
  //   2->4: src = 2+1+0 = 3, snk = 0+inf, src(4->2) = inf, snk(4->2) = 8+5+6 = 19
  //   -> (3, inf, -inf, -19, 3, -19): not ok (pmax 3.5).
  const Network net = gridTied3();
  const KeyLineSet none(net.numLines());
  const FlowBounds fb = boundLineFlows(net, none, BoundMethod::Faithful);
  REQUIRE(fb.status == BoundsStatus::Ok);
  CHECK_FALSE(fb.satisficing);
  checkRow(net, fb, none, {"1-2", false, 1.0, kInf, -kInf, -5.0, 1.0, -5.0, 7.0, true});
  checkRow(net, fb, none, {"2-3", false, kInf, 6.0, 0.0, -kInf, 6.0, 0.0, 7.0, true});
  checkRow(net, fb, none, {"2-4", false, 3.0, kInf, -kInf, -19.0, 3.0, -19.0, 3.5, false});
  CHECK_FALSE(std::signbit(fb.lines[lineId(net, "2-3").value()].lb));  // no "-0"

  // E_Key = {2-4}, faithful: 2-4 is (3.5, 3.5, -3.5, -3.5); snk(1->2) = 8 + 6 + 3.5 = 17.5,
  // src(2->1) = 2 + 0 + 3.5; src(2->3) = 2 + 1 + 3.5, snk(3->2) = 8 + 5 + 3.5. Satisficing.
  const KeyLineSet key = keys(net, {"2-4"});
  const FlowBounds f = boundLineFlows(net, key, BoundMethod::Faithful);
  CHECK(f.satisficing);
  checkRow(net, f, key, {"1-2", false, 1.0, 17.5, -5.5, -5.0, 1.0, -5.0, 7.0, true});
  checkRow(net, f, key, {"2-3", false, 6.5, 6.0, 0.0, -16.5, 6.0, 0.0, 7.0, true});
  checkRow(net, f, key, {"2-4", true, 3.5, 3.5, -3.5, -3.5, 3.5, -3.5, 3.5, true});
  // Tightened: src(2->4) = min(3.5, 3) = 3, snk(2->4) = min(3.5, inf), src(4->2) = min(3.5, inf),
  // snk(4->2) = min(3.5, 19); the other rows use the capped values, which equal 3.5 upstream.
  const FlowBounds t = boundLineFlows(net, key, BoundMethod::Tightened);
  CHECK(t.satisficing);
  checkRow(net, t, key, {"2-4", true, 3.0, 3.5, -3.5, -3.5, 3.0, -3.5, 3.5, true});
  checkRow(net, t, key, {"1-2", false, 1.0, 17.5, -5.5, -5.0, 1.0, -5.0, 7.0, true});
}

TEST_CASE("six-bus meshed without key lines: unbounded cycle named", "[bounds]") {
  const Network net = sixBusMeshed();
  for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
    const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), method);
    REQUIRE(fb.status == BoundsStatus::UnboundedCycle);
    CHECK_FALSE(fb.satisficing);
    CHECK(fb.lines.empty());
    CHECK(formsSimpleCycle(net, fb.cycle));
    // The only cycle of this network is 4-5-6.
    CHECK(fb.cycle.size() == 3);
    CHECK(sortedBySizeThenLines({[&] {
            KeyLineSet s(net.numLines());
            for (const LineIndex l : fb.cycle) s.insert(l);
            return s;
          }()}).front() == keys(net, {"5-4", "6-4", "6-5"}));
    CHECK_FALSE(isConstraintSatisficing(net, KeyLineSet(net.numLines()), method));
  }
  // One key line on the cycle makes the procedure applicable (with either method).
  const KeyLineSet key = keys(net, {"6-5"});
  const FlowBounds f = boundLineFlows(net, key, BoundMethod::Faithful);
  const FlowBounds t = boundLineFlows(net, key, BoundMethod::Tightened);
  CHECK(f.status == BoundsStatus::Ok);
  CHECK(t.status == BoundsStatus::Ok);
}

TEST_CASE("key-free cycles on random meshes are real cycles", "[bounds][property]") {
  std::mt19937_64 rng(7);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const Network net = randomNetwork({12, 6, 0.2, seed % 2 == 0}, seed);
    const FlowBounds fb = boundLineFlows(net, randomKeySet(net.numLines(), 0.3, rng), BoundMethod::Faithful);
    if (fb.status == BoundsStatus::UnboundedCycle) CHECK(formsSimpleCycle(net, fb.cycle));
  }
}

TEST_CASE("bounds contain every feasible tree flow (E_Key empty)", "[bounds][property]") {
  std::mt19937_64 rng(2024);
  std::size_t points = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const std::size_t size = 2 + seed % 15;
    const Network net = randomNetwork({size, 0, 0.25, seed % 3 == 0}, 100 + seed);
    const KeyLineSet none(net.numLines());
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
      const FlowBounds fb = boundLineFlows(net, none, method);
      REQUIRE(fb.status == BoundsStatus::Ok);
      for (int trial = 0; trial < 50; ++trial) {
        const auto injection = sampleBalancedInjections(net, rng);
        if (!injection) continue;
        const std::vector<double> flows = treeFlows(net, *injection);
        ++points;
        for (std::size_t l = 0; l < net.numLines(); ++l) {
          INFO("seed " << seed << " line " << l << " flow " << flows[l]);
          CHECK(flows[l] <= fb.lines[l].ub + kFlowSlack);
          CHECK(flows[l] >= fb.lines[l].lb - kFlowSlack);
        }
      }
    }
  }
  CHECK(points >= 1000);
}

TEST_CASE("bounds contain every feasible tree flow that respects the key lines", "[bounds][property]") {
  std::mt19937_64 rng(99);
  std::size_t accepted = 0;
  std::size_t sampled = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const std::size_t size = 3 + seed % 12;
    const Network net = randomNetwork({size, 0, 0.25, seed % 3 == 1}, 500 + seed);
    const KeyLineSet key = randomKeySet(net.numLines(), 0.4, rng);
    const FlowBounds faithful = boundLineFlows(net, key, BoundMethod::Faithful);
    const FlowBounds tightened = boundLineFlows(net, key, BoundMethod::Tightened);
    for (int trial = 0; trial < 100; ++trial) {
      const auto injection = sampleBalancedInjections(net, rng);
      if (!injection) continue;
      ++sampled;
      const std::vector<double> flows = treeFlows(net, *injection);
      bool respects_keys = true;
      for (const LineIndex l : key.lines())
        respects_keys = respects_keys && std::abs(flows[l.value()]) <= net.line(l).pmax;
      if (!respects_keys) continue;
      ++accepted;
      for (const FlowBounds* fb : {&faithful, &tightened}) {
        for (std::size_t l = 0; l < net.numLines(); ++l) {
          INFO("seed " << seed << " line " << l << " flow " << flows[l]);
          CHECK(flows[l] <= fb->lines[l].ub + kFlowSlack);
          CHECK(flows[l] >= fb->lines[l].lb - kFlowSlack);
        }
      }
    }
  }
  INFO("accepted " << accepted << " of " << sampled);
  CHECK(accepted >= 1000);
}

TEST_CASE("tightened is never looser than faithful", "[bounds][property]") {
  std::mt19937_64 rng(5);
  std::size_t compared = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const std::size_t extra = seed % 2 == 0 ? 0 : 1 + seed % 7;
    const Network net = randomNetwork({4 + seed % 12, extra, 0.2, seed % 4 == 0}, 900 + seed);
    const KeyLineSet key = breakAllCycles(net, randomKeySet(net.numLines(), 0.3, rng));
    const FlowBounds f = boundLineFlows(net, key, BoundMethod::Faithful);
    const FlowBounds t = boundLineFlows(net, key, BoundMethod::Tightened);
    REQUIRE(f.status == BoundsStatus::Ok);
    REQUIRE(t.status == BoundsStatus::Ok);
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      INFO("seed " << seed << " line " << l);
      CHECK(notLooser(t.lines[l].ub, f.lines[l].ub, true));
      CHECK(notLooser(t.lines[l].lb, f.lines[l].lb, false));
      ++compared;
    }
    if (f.satisficing) CHECK(t.satisficing);
  }
  CHECK(compared > 500);
}

TEST_CASE("the tightened test and bounds are monotone in the key line set", "[bounds][property]") {
  std::mt19937_64 rng(11);
  std::size_t satisficing_cases = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const Network net = randomNetwork({5 + seed % 8, 1 + seed % 6, 0.2, seed % 5 == 0}, 1300 + seed);
    const double share = seed % 2 == 0 ? 0.5 : 0.85;  // large sets are often satisficing
    const KeyLineSet key = breakAllCycles(net, randomKeySet(net.numLines(), share, rng));
    const FlowBounds base = boundLineFlows(net, key, BoundMethod::Tightened);
    REQUIRE(base.status == BoundsStatus::Ok);
    satisficing_cases += base.satisficing ? 1 : 0;
    for (std::size_t e = 0; e < net.numLines(); ++e) {
      if (key.contains(LineIndex{e})) continue;
      KeyLineSet bigger = key;
      bigger.insert(LineIndex{e});
      const FlowBounds more = boundLineFlows(net, bigger, BoundMethod::Tightened);
      INFO("seed " << seed << " adding line " << e);
      if (base.satisficing) CHECK(more.satisficing);
      CHECK(isConstraintSatisficing(net, bigger, BoundMethod::Tightened) == more.satisficing);
      for (std::size_t l = 0; l < net.numLines(); ++l) {
        CHECK(notLooser(more.lines[l].ub, base.lines[l].ub, true));
        CHECK(notLooser(more.lines[l].lb, base.lines[l].lb, false));
      }
    }
  }
  CHECK(satisficing_cases >= 10);
}

TEST_CASE("isConstraintSatisficing agrees with boundLineFlows", "[bounds][property]") {
  std::mt19937_64 rng(3);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Network net = randomNetwork({3 + seed % 10, seed % 4, 0.2, seed % 3 == 0}, 2000 + seed);
    const KeyLineSet key = randomKeySet(net.numLines(), 0.6, rng);
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
      FlowBoundEvaluator evaluator(net, method);
      CHECK(evaluator.isSatisficing(key) == evaluator.bounds(key).satisficing);
    }
  }
}

TEST_CASE("a 10,000-line radial path needs no deep recursion", "[bounds][scale]") {
  constexpr std::size_t kBuses = 10001;
  std::vector<Bus> buses(kBuses);
  std::vector<Line> lines;
  for (std::size_t b = 0; b < kBuses; ++b) {
    buses[b].id = std::to_string(b);
    buses[b].droop_gain = 0.3;
    buses[b].pg_max = 1.0;
    buses[b].pl_max = 1.0;
    if (b > 0) {
      Line line;
      line.id = std::to_string(b - 1) + "-" + std::to_string(b);
      line.from = BusIndex{b - 1};
      line.to = BusIndex{b};
      line.susceptance = 1e5;
      line.pmax = 5e4;
      lines.push_back(line);
    }
  }
  const Network net("path", std::move(buses), std::move(lines));
  for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
    const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), method);
    REQUIRE(fb.status == BoundsStatus::Ok);
    // Line i -> i+1: everything upstream (i+1 buses of pg_max 1) can push i+1.
    CHECK(fb.lines.front().ub_sourcing == 1.0);
    CHECK(fb.lines.back().ub_sourcing == 10000.0);
    CHECK(fb.lines.front().lb_sourcing == -10000.0);
    CHECK(fb.satisficing);
  }
}

TEST_CASE("Procedure 5.1 on 10,000 lines with key lines is fast", "[bounds][scale]") {
  std::mt19937_64 rng(17);
  for (const std::size_t extra : {std::size_t{0}, std::size_t{500}}) {
    const Network net = randomNetwork({10001 - extra, extra, 0.2, true}, 4242 + extra);
    const KeyLineSet key = breakAllCycles(net, randomKeySet(net.numLines(), 0.1, rng));
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
      FlowBoundEvaluator workspace(net, method);
      (void)workspace.bounds(key);  // warm the evaluator
      constexpr int kRepeats = 20;
      const auto start = std::chrono::steady_clock::now();
      bool status_ok = true;
      for (int i = 0; i < kRepeats; ++i)
        status_ok = status_ok && workspace.bounds(key).status == BoundsStatus::Ok;
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / kRepeats;
      WARN("Procedure 5.1 (" << toString(method) << "), " << net.numLines() << " lines, " << key.size()
                             << " key lines, " << extra << " extra: " << ms << " ms");
      CHECK(status_ok);
      CHECK(ms < 200.0);  // generous: the benchmark owns the real target
    }
  }
}

namespace {
// The four half-edge values of every line, read back from the output: src/snk[2l] run
// from -> to, [2l+1] to -> from.
struct HalfEdgeValues {
  std::vector<double> src, snk;
};

HalfEdgeValues readBack(const FlowBounds& fb) {
  HalfEdgeValues v{std::vector<double>(2 * fb.lines.size()), std::vector<double>(2 * fb.lines.size())};
  for (std::size_t l = 0; l < fb.lines.size(); ++l) {
    v.src[2 * l] = fb.lines[l].ub_sourcing;
    v.src[2 * l + 1] = -fb.lines[l].lb_sourcing;
    v.snk[2 * l] = fb.lines[l].ub_sinking;
    v.snk[2 * l + 1] = -fb.lines[l].lb_sinking;
  }
  return v;
}

std::size_t halfEdgeFrom(const Network& net, LineIndex l, BusIndex tail) {
  return 2 * l.value() + (net.line(l).from == tail ? 0 : 1);
}

// SPEC §5 recursion evaluated once on given values (the test's own, naive O(sum deg^2) code).
bool isFixpoint(const Network& net, const KeyLineSet& key, BoundMethod method, const HalfEdgeValues& v) {
  const auto close = [](double a, double b) {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b));
  };
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    for (const bool reversed : {false, true}) {
      const BusIndex a = reversed ? line.to : line.from;
      const BusIndex b = reversed ? line.from : line.to;
      double src = net.bus(a).pg_max;
      for (const Incidence& inc : net.incident(a))
        if (inc.line.value() != l) src += v.src[halfEdgeFrom(net, inc.line, inc.neighbor)];
      double snk = net.bus(b).pl_max - net.bus(b).pg_min;
      for (const Incidence& inc : net.incident(b))
        if (inc.line.value() != l) snk += v.snk[halfEdgeFrom(net, inc.line, b)];
      if (key.contains(LineIndex{l})) {
        src = method == BoundMethod::Faithful ? line.pmax : std::min(line.pmax, src);
        snk = method == BoundMethod::Faithful ? line.pmax : std::min(line.pmax, snk);
      }
      const std::size_t h = 2 * l + (reversed ? 1 : 0);
      if (!close(v.src[h], src) || !close(v.snk[h], snk)) return false;
    }
  }
  return true;
}
}  // namespace

TEST_CASE("tightened on a triangle: the recursion runs around the key line's cycle", "[bounds]") {
  // Buses 1..3: pg in [0, 1], pl_max 1; lines 1->2 (key), 2->3, 3->1, all pmax 5 (B 10).
  // src(1->2) = min(5, 1 + src(3->1)), src(3->1) = 1 + src(2->3), src(2->3) = 1 + src(1->2):
  // x = min(5, 3 + x) has greatest fixpoint 5, so src(2->3) = 6, src(3->1) = 7; likewise
  // snk. Rows: 1-2 (5, 5, -5, -5), 2-3 (6, 7, -7, -6), 3-1 (7, 6, -6, -7): equal to faithful.
  std::vector<Bus> buses(3);
  for (std::size_t b = 0; b < 3; ++b) {
    buses[b].id = std::to_string(b + 1);
    buses[b].droop_gain = 0.3;
    buses[b].pg_max = 1.0;
    buses[b].pl_max = 1.0;
  }
  const auto make_line = [](std::size_t from, std::size_t to) {
    Line line;
    line.id = std::to_string(from + 1) + "-" + std::to_string(to + 1);
    line.from = BusIndex{from};
    line.to = BusIndex{to};
    line.susceptance = 10.0;
    line.pmax = 5.0;
    return line;
  };
  const Network net("triangle", std::move(buses), {make_line(0, 1), make_line(1, 2), make_line(2, 0)});
  const KeyLineSet key = keys(net, {"1-2"});
  for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
    const FlowBounds fb = boundLineFlows(net, key, method);
    REQUIRE(fb.status == BoundsStatus::Ok);
    CHECK_FALSE(fb.satisficing);
    checkRow(net, fb, key, {"1-2", true, 5.0, 5.0, -5.0, -5.0, 5.0, -5.0, 5.0, true});
    checkRow(net, fb, key, {"2-3", false, 6.0, 7.0, -7.0, -6.0, 6.0, -6.0, 5.0, false});
    checkRow(net, fb, key, {"3-1", false, 7.0, 6.0, -6.0, -7.0, 6.0, -6.0, 5.0, false});
  }
}

TEST_CASE("both methods return a fixpoint of their recursion", "[bounds][property]") {
  std::mt19937_64 rng(23);
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const std::size_t extra = seed % 3 == 0 ? 0 : 1 + seed % 9;
    const Network net = randomNetwork({4 + seed % 14, extra, 0.25, seed % 4 == 1}, 3100 + seed);
    const KeyLineSet key = breakAllCycles(net, randomKeySet(net.numLines(), 0.4, rng));
    for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
      const FlowBounds fb = boundLineFlows(net, key, method);
      REQUIRE(fb.status == BoundsStatus::Ok);
      INFO("seed " << seed << " method " << toString(method));
      CHECK(isFixpoint(net, key, method, readBack(fb)));
    }
  }
}

TEST_CASE("hub buses of high degree: same recursion, linear cost", "[bounds][scale]") {
  // Hub bus 0 with 40 spokes (above the prefix/suffix threshold), each spoke bus k has a
  // pendant bus: pg in [-1, 1], pl_max 1 everywhere. E_Key = {}: the spoke line 0->k has
  // src(0->k) = 1 + 39 * src(k->0) = 1 + 39 * (1 + 1) = 79.
  std::mt19937_64 rng(41);
  constexpr std::size_t kSpokes = 40;
  for (const int variant : {0, 1, 2}) {
    const bool grid_hub = variant == 1;
    const bool meshed = variant == 2;  // rim lines k -> k+1 close cycles through the hub
    std::vector<Bus> buses(1 + 2 * kSpokes);
    for (std::size_t b = 0; b < buses.size(); ++b) {
      buses[b].id = std::to_string(b);
      buses[b].droop_gain = 0.3;
      buses[b].pg_min = -1.0;
      buses[b].pg_max = 1.0;
      buses[b].pl_max = 1.0;
    }
    if (grid_hub) {
      buses[0].kind = BusKind::Infinite;
      buses[0].pg_min = -kInf;
      buses[0].pg_max = kInf;
      buses[0].pl_max = 0.0;
    }
    std::vector<Line> lines;
    const auto add = [&](std::size_t from, std::size_t to) {
      Line line;
      line.id = std::to_string(from) + "-" + std::to_string(to);
      line.from = BusIndex{from};
      line.to = BusIndex{to};
      line.susceptance = 500.0;
      line.pmax = 1.5;
      lines.push_back(line);
    };
    for (std::size_t k = 1; k <= kSpokes; ++k) add(0, k);
    for (std::size_t k = 1; k <= kSpokes; ++k) add(k + kSpokes, k);
    if (meshed)
      for (std::size_t k = 1; k < kSpokes; ++k) add(k, k + 1);
    const Network net("hub", std::move(buses), std::move(lines));
    if (!meshed) {
      const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), BoundMethod::Faithful);
      REQUIRE(fb.status == BoundsStatus::Ok);
      CHECK(fb.lines[0].ub_sourcing == (grid_hub ? kInf : 79.0));
      CHECK(fb.lines[0].lb_sourcing == -2.0);
    }
    for (int trial = 0; trial < 10; ++trial) {
      const KeyLineSet key = breakAllCycles(net, randomKeySet(net.numLines(), 0.3, rng));
      for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
        const FlowBounds b = boundLineFlows(net, key, method);
        INFO("variant " << variant << " method " << toString(method));
        REQUIRE(b.status == BoundsStatus::Ok);
        CHECK(isFixpoint(net, key, method, readBack(b)));
      }
    }
  }
}
