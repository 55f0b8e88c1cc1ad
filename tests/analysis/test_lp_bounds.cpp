// --method lp (SPEC §5, docs/lp-method.md): the exact optimum of the flow relaxation, against
// Procedure 5.1 (never looser; equal on key-free trees), against two independent exact
// formulations (subtree export intervals on trees, Hoffman's circulation theorem by subset
// enumeration on small meshes), and the Theorem 5.1 test built on it.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <random>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "support/example_networks.hpp"
#include "support/flow_oracle.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLpSlack = 1e-9;  // p.u., LP vs exact values and vs Procedure 5.1

BoundOptions lp(bool capacity_rows) { return BoundOptions{BoundMethod::Lp, capacity_rows}; }

KeyLineSet keys(const Network& net, std::initializer_list<const char*> ids) {
  KeyLineSet set(net.numLines());
  for (const char* id : ids) set.insert(lineId(net, id));
  return set;
}

KeyLineSet breakAllCycles(const Network& net, KeyLineSet key) {
  for (;;) {
    const FlowBounds fb = boundLineFlows(net, key, BoundMethod::Faithful);
    if (fb.status == BoundsStatus::Ok) return key;
    key.insert(fb.cycle.front());
  }
}

bool same(double actual, double expected) {
  if (std::isinf(expected)) return actual == expected;
  return std::abs(actual - expected) <= kLpSlack * (1.0 + std::abs(expected));
}

// The limit |f| <= cap of a line in the relaxation.
double lineCap(const Network& net, const KeyLineSet& key, LineIndex l, bool capacity_rows) {
  double cap = capacity_rows ? net.capacity(l) : kInf;
  if (key.contains(l)) cap = std::min(cap, net.line(l).pmax);
  return cap;
}

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  [[nodiscard]] bool empty() const { return lo > hi; }
};

// Oracle 1 (trees): the net export of the subtree hanging at `v` (away from `parent_line`)
// is an interval, the injection box of v plus each child's export clipped to its line cap
// (children are independent on a tree, so the Minkowski sum is exact). Empty: infeasible.
Interval subtreeExport(const Network& net, const KeyLineSet& key, bool rows, BusIndex v, LineIndex parent_line) {
  const Bus& bus = net.bus(v);
  Interval out{bus.pg_min - bus.pl_max, bus.pg_max};
  for (const Incidence& inc : net.incident(v)) {
    if (inc.line == parent_line) continue;
    Interval child = subtreeExport(net, key, rows, inc.neighbor, inc.line);
    const double cap = lineCap(net, key, inc.line, rows);
    child.lo = std::max(child.lo, -cap);
    child.hi = std::min(child.hi, cap);
    if (child.empty()) return {1.0, 0.0};
    out.lo += child.lo;
    out.hi += child.hi;
  }
  return out;
}

// Range of the flow of tree line l (from -> to): export of the from-side, minus the export of
// the to-side, and the line's own cap, intersected. nullopt when the relaxation is infeasible.
std::optional<Interval> treeFlowRange(const Network& net, const KeyLineSet& key, bool rows, LineIndex l) {
  const Line& line = net.line(l);
  const Interval a = subtreeExport(net, key, rows, line.from, l);
  const Interval b = subtreeExport(net, key, rows, line.to, l);
  const double cap = lineCap(net, key, l, rows);
  const Interval f{std::max({a.lo, -b.hi, -cap}), std::min({a.hi, -b.lo, cap})};
  if (a.empty() || b.empty() || f.empty()) return std::nullopt;
  return f;
}

// Oracle 2 (any small network): Hoffman's circulation theorem. Nodes: the buses and a
// super-node S; arc S->b carries the injection in [pg_min - pl_max, pg_max]; every line other
// than l is an arc from->to in [-cap, cap]; line l carries the value v. A circulation exists
// iff for every node set X: (sum of lower bounds into X) <= (sum of upper bounds out of X).
// Each X gives v <= U - L (l enters X), v >= L - U (l leaves X), or L <= U (neither).
std::optional<Interval> hoffmanFlowRange(const Network& net, const KeyLineSet& key, bool rows, LineIndex l) {
  const std::size_t n = net.numBuses();
  const std::size_t s = n;  // the super-node
  struct Arc {
    std::size_t tail, head;
    double lower, upper;
  };
  std::vector<Arc> arcs;
  for (std::size_t b = 0; b < n; ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    arcs.push_back({s, b, bus.pg_min - bus.pl_max, bus.pg_max});
  }
  for (std::size_t j = 0; j < net.numLines(); ++j) {
    if (j == l.value()) continue;
    const double cap = lineCap(net, key, LineIndex{j}, rows);
    arcs.push_back({net.line(LineIndex{j}).from.value(), net.line(LineIndex{j}).to.value(), -cap, cap});
  }
  const double cap_l = lineCap(net, key, l, rows);
  Interval v{-cap_l, cap_l};
  const std::size_t from = net.line(l).from.value();
  const std::size_t to = net.line(l).to.value();
  for (std::size_t mask = 0; mask < (std::size_t{1} << (n + 1)); ++mask) {
    const auto in = [&](std::size_t node) { return ((mask >> node) & 1U) != 0; };
    double lower_in = 0.0;
    double upper_out = 0.0;
    for (const Arc& a : arcs) {
      if (in(a.head) && !in(a.tail)) lower_in += a.lower;
      if (in(a.tail) && !in(a.head)) upper_out += a.upper;
    }
    if (in(to) && !in(from)) v.hi = std::min(v.hi, upper_out - lower_in);
    else if (in(from) && !in(to)) v.lo = std::max(v.lo, lower_in - upper_out);
    else if (lower_in > upper_out) return std::nullopt;
  }
  if (v.empty()) return std::nullopt;
  return v;
}

// LP bounds, or nullopt when the relaxation is infeasible.
std::optional<FlowBounds> lpBounds(const Network& net, const KeyLineSet& key, bool rows) {
  FlowBounds fb = boundLineFlows(net, key, lp(rows));
  if (fb.status == BoundsStatus::Infeasible) {
    CHECK_FALSE(fb.satisficing);
    CHECK(fb.lines.empty());
    CHECK_FALSE(fb.message.empty());
    return std::nullopt;
  }
  REQUIRE(fb.status == BoundsStatus::Ok);
  return fb;
}
}  // namespace

TEST_CASE("lp parses and prints; its rows carry no sourcing/sinking split", "[lp-bounds]") {
  CHECK(parseEnum<BoundMethod>("lp") == BoundMethod::Lp);
  CHECK(std::string(toString(BoundMethod::Lp)) == "lp");
  const Network net = sixBusRadial();
  const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), BoundMethod::Lp);
  REQUIRE(fb.status == BoundsStatus::Ok);
  for (const LineFlowBounds& b : fb.lines) {
    CHECK_FALSE(b.has_sourcing_sinking);
    CHECK(b.ub_sourcing == b.ub);
    CHECK(b.ub_sinking == b.ub);
    CHECK(b.lb_sourcing == b.lb);
    CHECK(b.lb_sinking == b.lb);
  }
  for (const LineFlowBounds& b : boundLineFlows(net, KeyLineSet(net.numLines()), BoundMethod::Faithful).lines)
    CHECK(b.has_sourcing_sinking);
}

TEST_CASE("six-bus radial: lp without capacity rows reproduces ub/lb of Tables 5.2 and 5.3", "[lp-bounds][golden]") {
  const Network net = sixBusRadial();
  struct Row {
    const char* id;
    double ub, lb;
    bool ok;
  };
  const std::vector<Row> table52{{"1-3", 1, -1, true}, {"2-3", 1, -1, true}, {"3-4", 3, -3, false},
                                 {"4-5", 1, -1, true}, {"4-6", 1, -1, true}};
  const std::vector<Row> table53{{"1-3", 1, -1, true}, {"2-3", 1, -1, true}, {"3-4", 1, -1, true},
                                 {"4-5", 1, -1, true}, {"4-6", 1, -1, true}};
  for (const auto& [key, table, satisficing] :
       {std::tuple{KeyLineSet(net.numLines()), table52, false}, std::tuple{keys(net, {"3-4"}), table53, true}}) {
    const FlowBounds fb = boundLineFlows(net, key, lp(false));
    REQUIRE(fb.status == BoundsStatus::Ok);
    CHECK(fb.satisficing == satisficing);
    CHECK(isConstraintSatisficing(net, key, lp(false)) == satisficing);
    for (const Row& row : table) {
      INFO("line " << row.id << " keys " << key.size());
      const LineFlowBounds& b = fb.lines[lineId(net, row.id).value()];
      INFO(std::setprecision(17) << "ub " << b.ub << " lb " << b.lb);
      CHECK(b.ub == Approx(row.ub).epsilon(1e-12));
      CHECK(b.lb == Approx(row.lb).epsilon(1e-12));
      CHECK(b.ok == row.ok);
    }
  }
  // With the capacity rows line 3-4 (C = 1.5) is capped below Table 5.2's 3.0: still not ok.
  const FlowBounds rows = boundLineFlows(net, KeyLineSet(net.numLines()), lp(true));
  CHECK(rows.lines[lineId(net, "3-4").value()].ub == Approx(1.5).epsilon(1e-12));
  CHECK_FALSE(rows.satisficing);
}

TEST_CASE("grid-tied three-bus: lp bounds worked by hand", "[lp-bounds]") {
  // E_Key = {2-4}: 1-2 carries at most bus 1's pg_max = 1 and at least -(bus 1's sink 5);
  // 2-3 at most bus 3's sink 6, at least 0 (bus 3 never generates); 2-4 at most what buses
  // 1-3 can supply, 1 + 2 + 0 = 3, and at least -3.5 (the key limit; they could absorb 19).
  const Network net = gridTied3();
  const KeyLineSet key = keys(net, {"2-4"});
  for (const bool rows : {false, true}) {
    const FlowBounds fb = boundLineFlows(net, key, lp(rows));
    CHECK(fb.satisficing);
    CHECK(fb.lines[lineId(net, "1-2").value()].ub == Approx(1.0));
    CHECK(fb.lines[lineId(net, "1-2").value()].lb == Approx(-5.0));
    CHECK(fb.lines[lineId(net, "2-3").value()].ub == Approx(6.0));
    CHECK(fb.lines[lineId(net, "2-3").value()].lb == 0.0);
    CHECK_FALSE(std::signbit(fb.lines[lineId(net, "2-3").value()].lb));
    CHECK(fb.lines[lineId(net, "2-4").value()].ub == Approx(3.0));  // 1 + 2 + 0: bus 1, 2, 3 supply
    CHECK(fb.lines[lineId(net, "2-4").value()].lb == Approx(-3.5));
  }
  // E_Key = {}: without rows the grid feeds 2-4 whatever buses 1-3 absorb, 5 + 8 + 6 = 19;
  // with rows C(2-4) = 4 caps it.
  const KeyLineSet none(net.numLines());
  const FlowBounds open = boundLineFlows(net, none, lp(false));
  CHECK(open.lines[lineId(net, "2-4").value()].lb == Approx(-19.0));
  CHECK(open.lines[lineId(net, "1-2").value()].lb == Approx(-5.0));
  CHECK(open.lines[lineId(net, "2-3").value()].ub == Approx(6.0));
  CHECK(open.lines[lineId(net, "1-2").value()].ub == Approx(1.0));
  const FlowBounds capped = boundLineFlows(net, none, lp(true));
  CHECK(capped.lines[lineId(net, "2-4").value()].lb == Approx(-4.0));
  CHECK(capped.lines[lineId(net, "2-4").value()].ub == Approx(3.0));
}

TEST_CASE("capacity rows bound key-free meshes: six-bus meshed with E_Key empty", "[lp-bounds]") {
  const Network net = sixBusMeshed();
  const KeyLineSet none(net.numLines());
  REQUIRE(boundLineFlows(net, none, BoundMethod::Faithful).status == BoundsStatus::UnboundedCycle);
  const FlowBounds fb = boundLineFlows(net, none, lp(true));
  REQUIRE(fb.status == BoundsStatus::Ok);
  REQUIRE(fb.lines.size() == net.numLines());
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    INFO("line " << net.line(LineIndex{l}).id);
    CHECK(std::isfinite(fb.lines[l].ub));
    CHECK(std::isfinite(fb.lines[l].lb));
    CHECK(fb.lines[l].ub <= net.capacity(LineIndex{l}) + kLpSlack);
    CHECK(fb.lines[l].lb >= -net.capacity(LineIndex{l}) - kLpSlack);
  }
  // Without the rows the circulation around 4-5-6 is unbounded on exactly its lines.
  const FlowBounds open = boundLineFlows(net, none, lp(false));
  for (const char* id : {"5-4", "6-4", "6-5"}) CHECK(open.lines[lineId(net, id).value()].ub == kInf);
  for (const char* id : {"4-1", "4-2", "5-3"}) CHECK(std::isfinite(open.lines[lineId(net, id).value()].ub));
  CHECK_FALSE(open.satisficing);
}

TEST_CASE("lp is never looser than Procedure 5.1 on random trees and meshes", "[lp-bounds][property]") {
  std::mt19937_64 rng(17);
  std::size_t compared = 0;
  std::size_t networks = 0;
  std::size_t strictly_tighter = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const std::size_t extra = seed % 2 == 0 ? 0 : 1 + seed % 7;
    const Network net = randomNetwork({4 + seed % 14, extra, 0.2, seed % 4 == 0}, 3100 + seed);
    const KeyLineSet key = breakAllCycles(net, randomKeySet(net.numLines(), 0.3, rng));
    const FlowBounds f = boundLineFlows(net, key, BoundMethod::Faithful);
    const FlowBounds t = boundLineFlows(net, key, BoundMethod::Tightened);
    REQUIRE(f.status == BoundsStatus::Ok);
    for (const bool rows : {false, true}) {
      const auto l = lpBounds(net, key, rows);
      if (!l) continue;  // range admits no balanced point (checked against Hoffman below)
      ++networks;
      for (std::size_t i = 0; i < net.numLines(); ++i) {
        INFO("seed " << seed << " rows " << rows << " line " << i);
        for (const FlowBounds* p : {&f, &t}) {
          CHECK(l->lines[i].ub <= p->lines[i].ub + kLpSlack);
          CHECK(l->lines[i].lb >= p->lines[i].lb - kLpSlack);
        }
        strictly_tighter += l->lines[i].ub < f.lines[i].ub - 1e-6 ? 1 : 0;
        ++compared;
      }
      if (f.satisficing) CHECK(l->satisficing);
      if (t.satisficing) CHECK(l->satisficing);
    }
  }
  INFO("networks " << networks << ", strictly tighter " << strictly_tighter);
  CHECK(networks >= 100);
  CHECK(compared >= 800);
  CHECK(strictly_tighter >= 20);
}

TEST_CASE("lp equals Procedure 5.1 on key-free random trees (no capacity rows)", "[lp-bounds][property]") {
  std::size_t compared = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Network net = randomNetwork({2 + seed % 20, 0, 0.25, seed % 3 == 0}, 4200 + seed);
    const KeyLineSet none(net.numLines());
    const FlowBounds f = boundLineFlows(net, none, BoundMethod::Faithful);
    const auto l = lpBounds(net, none, false);
    if (!l) continue;
    for (std::size_t i = 0; i < net.numLines(); ++i) {
      INFO("seed " << seed << " line " << i);
      CHECK(same(l->lines[i].ub, f.lines[i].ub));
      CHECK(same(l->lines[i].lb, f.lines[i].lb));
      ++compared;
    }
    CHECK(l->satisficing == f.satisficing);
  }
  CHECK(compared >= 400);
}

TEST_CASE("lp on trees equals the subtree export intervals (keys, rows, infinite bus)", "[lp-bounds][oracle]") {
  std::mt19937_64 rng(23);
  std::size_t compared = 0;
  std::size_t infeasible = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const Network net = randomNetwork({2 + seed % 25, 0, 0.25, seed % 3 == 0}, 5300 + seed);
    const KeyLineSet key = randomKeySet(net.numLines(), 0.4, rng);
    for (const bool rows : {false, true}) {
      const auto l = lpBounds(net, key, rows);
      for (std::size_t i = 0; i < net.numLines(); ++i) {
        const auto range = treeFlowRange(net, key, rows, LineIndex{i});
        INFO("seed " << seed << " rows " << rows << " line " << i);
        REQUIRE(range.has_value() == l.has_value());  // both see the same (in)feasibility
        if (!range) continue;
        CHECK(same(l->lines[i].ub, range->hi));
        CHECK(same(l->lines[i].lb, range->lo));
        ++compared;
      }
      infeasible += l ? 0 : 1;
    }
  }
  INFO("infeasible ranges " << infeasible);
  CHECK(compared >= 1500);
}

TEST_CASE("lp on small meshes equals Hoffman's circulation theorem", "[lp-bounds][oracle]") {
  std::mt19937_64 rng(29);
  std::size_t compared = 0;
  std::size_t unbounded = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Network net = randomNetwork({3 + seed % 6, 1 + seed % 5, 0.25, seed % 4 == 0}, 6400 + seed);
    const KeyLineSet key = randomKeySet(net.numLines(), 0.35, rng);
    for (const bool rows : {false, true}) {
      const auto l = lpBounds(net, key, rows);
      for (std::size_t i = 0; i < net.numLines(); ++i) {
        const auto range = hoffmanFlowRange(net, key, rows, LineIndex{i});
        INFO("seed " << seed << " rows " << rows << " line " << i);
        REQUIRE(range.has_value() == l.has_value());
        if (!range) continue;
        CHECK(same(l->lines[i].ub, range->hi));
        CHECK(same(l->lines[i].lb, range->lo));
        unbounded += std::isinf(range->hi) ? 1 : 0;
        ++compared;
      }
    }
  }
  INFO("unbounded directions " << unbounded);
  CHECK(compared >= 500);
  CHECK(unbounded >= 20);  // key-free cycles without rows, infinite buses
}

TEST_CASE("the lp test agrees with the lp bounds and is monotone in the key line set", "[lp-bounds][property]") {
  std::mt19937_64 rng(31);
  std::size_t satisficing_cases = 0;
  std::size_t supersets = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Network net = randomNetwork({5 + seed % 8, 1 + seed % 6, 0.2, seed % 5 == 0}, 7500 + seed);
    const KeyLineSet key = randomKeySet(net.numLines(), seed % 2 == 0 ? 0.5 : 0.85, rng);
    for (const bool rows : {true, false}) {
      FlowBoundEvaluator evaluator(net, lp(rows));  // warm-started across the supersets
      const auto base = lpBounds(net, key, rows);
      if (!base) continue;
      const bool ok = evaluator.isSatisficing(key);
      CHECK(ok == base->satisficing);
      satisficing_cases += ok ? 1 : 0;
      for (std::size_t e = 0; e < net.numLines(); ++e) {
        if (key.contains(LineIndex{e})) continue;
        KeyLineSet bigger = key;
        bigger.insert(LineIndex{e});
        INFO("seed " << seed << " rows " << rows << " adding line " << e);
        const auto more = lpBounds(net, bigger, rows);
        if (!more) continue;
        ++supersets;
        const bool more_ok = evaluator.isSatisficing(bigger);
        CHECK(more_ok == more->satisficing);
        if (ok) CHECK(more_ok);
        for (std::size_t i = 0; i < net.numLines(); ++i) {
          CHECK(more->lines[i].ub <= base->lines[i].ub + kLpSlack);
          CHECK(more->lines[i].lb >= base->lines[i].lb - kLpSlack);
        }
      }
    }
  }
  CHECK(satisficing_cases >= 10);
  CHECK(supersets >= 200);
}

TEST_CASE("one evaluator per network serves many key sets, warm, as fresh ones do", "[lp-bounds]") {
  std::mt19937_64 rng(37);
  for (std::uint64_t round = 0; round < 30; ++round) {
    const Network net = randomNetwork({4 + round % 7, round % 3, 0.2, round % 4 == 0}, 8600 + round % 5);
    for (const bool rows : {true, false}) {
      FlowBoundEvaluator evaluator(net, lp(rows));
      for (int set = 0; set < 4; ++set) {
      const KeyLineSet key = randomKeySet(net.numLines(), 0.5, rng);
      const FlowBounds fresh = boundLineFlows(net, key, lp(rows));
      const FlowBounds reused = evaluator.bounds(key);
      REQUIRE(fresh.status == reused.status);
      CHECK(evaluator.isSatisficing(key) == fresh.satisficing);
      if (fresh.status != BoundsStatus::Ok) continue;
      for (std::size_t i = 0; i < net.numLines(); ++i) {
        CHECK(same(reused.lines[i].ub, fresh.lines[i].ub));
        CHECK(same(reused.lines[i].lb, fresh.lines[i].lb));
      }
      }
    }
  }
}

TEST_CASE("an empty relaxation is reported as infeasible and not satisficing", "[lp-bounds]") {
  // Two inverters that can only consume: no point of the range balances.
  Bus a;
  a.id = "a";
  a.droop_gain = 0.3;
  a.pg_min = -1.0;
  a.pg_max = -0.5;
  a.pl_max = 1.0;
  Bus b = a;
  b.id = "b";
  Line line;
  line.from = BusIndex{0};
  line.to = BusIndex{1};
  line.id = "a-b";
  line.susceptance = 2.0;
  line.pmax = 1.0;
  const Network net("consumers", {a, b}, {line});
  const FlowBounds fb = boundLineFlows(net, KeyLineSet(1), BoundMethod::Lp);
  CHECK(fb.status == BoundsStatus::Infeasible);
  CHECK_FALSE(fb.satisficing);
  // Procedure 5.1 certifies the line (src = pg_max < 0), so the test needs its feasibility solve.
  CHECK(boundLineFlows(net, KeyLineSet(1), BoundMethod::Tightened).satisficing);
  CHECK_FALSE(isConstraintSatisficing(net, KeyLineSet(1), BoundMethod::Lp));

  // A key line too weak for a transfer the range forces at every point: bus "a" must import
  // at least 0.5 (pg_max = -0.5), bus "c" can export 1, but key a-c allows only 0.3.
  Bus c = a;
  c.id = "c";
  c.pg_min = 0.0;
  c.pg_max = 1.0;
  c.pl_max = 0.0;
  Line weak = line;
  weak.to = BusIndex{1};
  weak.id = "a-c";
  weak.pmax = 0.3;
  const Network forced("forced", {a, c}, {weak});
  KeyLineSet key(1);
  key.insert(LineIndex{0});
  CHECK(boundLineFlows(forced, key, BoundMethod::Faithful).satisficing);  // vacuous premise
  CHECK(boundLineFlows(forced, key, BoundMethod::Lp).status == BoundsStatus::Infeasible);
  CHECK_FALSE(isConstraintSatisficing(forced, key, BoundMethod::Lp));
  CHECK(boundLineFlows(forced, KeyLineSet(1), BoundMethod::Lp).status == BoundsStatus::Ok);
}

// A random network with a range every key set can hold: each inverter can both generate and
// consume, loads are light, and pmax is 90 % of the capacity.
Network benign(const Network& net) {
  std::vector<Bus> buses = net.buses();
  std::vector<Line> lines = net.lines();
  for (Bus& b : buses) {
    b.pl_max *= 0.2;
    if (b.kind == BusKind::Inverter) {
      b.pg_min = -0.1;
      b.pg_max = 0.2;
    }
  }
  for (Line& l : lines) l.pmax = 0.9 * l.susceptance * buses[l.from.value()].voltage * buses[l.to.value()].voltage;
  return Network(net.name(), std::move(buses), std::move(lines));
}

// Timings for the report (run with: test_analysis "[.lp-benchmark]" -s).
TEST_CASE("lp bounds and test timings on 100- and 400-line meshes", "[.lp-benchmark]") {
  for (const auto& [buses, extra] : {std::pair<std::size_t, std::size_t>{80, 21}, {300, 101}}) {
    const Network net = benign(randomNetwork({buses, extra, 0.2, false}, 99));
    std::mt19937_64 rng(41);
    FlowBoundEvaluator ws(net, lp(true));
    const KeyLineSet key = randomKeySet(net.numLines(), 0.3, rng);
    auto start = std::chrono::steady_clock::now();
    const FlowBounds fb = ws.bounds(key);
    const double first = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    start = std::chrono::steady_clock::now();
    constexpr int kSets = 20;
    int satisficing = 0;
    for (int i = 0; i < kSets; ++i)
      satisficing += ws.bounds(randomKeySet(net.numLines(), 0.5, rng)).satisficing;
    const double warm =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / kSets;
    start = std::chrono::steady_clock::now();
    constexpr int kTests = 200;
    int passed = 0;
    for (int i = 0; i < kTests; ++i)
      passed += ws.isSatisficing(randomKeySet(net.numLines(), i % 2 == 0 ? 0.5 : 0.95, rng));
    const double test =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / kTests;
    // The tests near the answer of a search: one set, then one line removed at a time.
    KeyLineSet all = KeyLineSet::all(net.numLines());
    start = std::chrono::steady_clock::now();
    int passed_all = 0;
    for (std::size_t e = 0; e < net.numLines(); ++e) {
      KeyLineSet s = all;
      s.erase(LineIndex{e});
      passed_all += ws.isSatisficing(s);
    }
    const double near_all =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / net.numLines();
    WARN(net.numLines() << " lines, " << net.numBuses() << " buses: bounds (cold) " << first << " ms, bounds (warm, "
                        << kSets << " key sets, " << satisficing << " satisficing) " << warm << " ms/set; test "
                        << test << " ms/call (" << passed << "/" << kTests << " pass); E minus one line " << near_all
                        << " ms/call (" << passed_all << " pass); first bounds status " << static_cast<int>(fb.status)
                        << " satisficing " << fb.satisficing);
  }
}
