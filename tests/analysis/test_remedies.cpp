// Remedies (analysis/remedies.hpp) against the contract of issue 11 item 7: applied to the network,
// each alternative makes the design valid and every duty bound lie within its rating. Expected
// numbers by hand (KCL on a tree), by brute force over bus sets, or by the duty bound re-run.
#include <catch2/catch.hpp>

#include <numbers>
#include <sstream>

#include "cedplan/analysis/remedies.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {

constexpr double kR = std::numbers::pi / 10.0;

Bus inverterBus(const char* id, double pg_min, double pg_max, double pl_max) {
  Bus b;
  b.id = id;
  b.kind = BusKind::Inverter;
  b.droop_gain = kR;
  b.load_damping = 0.001;
  b.pg_min = pg_min;
  b.pg_max = pg_max;
  b.pl_max = pl_max;
  return b;
}

Bus networkBus(const char* id, double pl_max) {
  Bus b;
  b.id = id;
  b.kind = BusKind::Network;
  b.load_damping = 0.01;
  b.pl_max = pl_max;
  return b;
}

Line lineOf(std::size_t from, std::size_t to, double b, double pmax) {
  Line l;
  l.from = BusIndex{from - 1};
  l.to = BusIndex{to - 1};
  l.id = std::to_string(from) + "-" + std::to_string(to);
  l.susceptance = b;
  l.pmax = pmax;
  return l;
}

// A path 1 - 2 - 3 - 4: inverter 1 generates [0, 2], passive buses 2 and 3 carry nothing of
// their own, inverter 4 generates [0, 0.5] and loads up to 2. On the balanced range
// P_Ref1 = P_L4 - P_Ref4 in [0, 2] flows unchanged along the path, so only line 2-3
// (pmax 1 < 2; the others have pmax 3) can be overloaded.
Network passivePath() {
  return Network("passive path",
                 {inverterBus("1", 0.0, 2.0, 0.0), networkBus("2", 0.0), networkBus("3", 0.0),
                  inverterBus("4", 0.0, 0.5, 2.0)},
                 {lineOf(1, 2, 4.0, 3.0), lineOf(2, 3, 2.0, 1.0), lineOf(3, 4, 4.0, 3.0)});
}

const Remedy* findRemedy(const std::vector<Remedy>& remedies, RemedyKind kind, BusIndex bus) {
  for (const Remedy& r : remedies)
    if (r.kind == kind && r.bus == bus) return &r;
  return nullptr;
}

// Every inverter's duty bound within its rating, to the bound's own tolerance.
bool dutiesWithin(const Network& net, const DutyBounds& duties, const std::vector<BusIndex>& buses, std::string& where) {
  const DutyBoundOptions options;
  for (const InverterDuty& d : duties.inverters) {
    if (!buses.empty() && std::find(buses.begin(), buses.end(), d.bus) == buses.end()) continue;
    const Bus& bus = net.bus(d.bus);
    if (!withinDutyTolerance(d.supply.bound - bus.pg_max, bus.pg_max, options) ||
        !withinDutyTolerance(bus.pg_min - d.sink.bound, bus.pg_min, options)) {
      std::ostringstream s;
      s << "bus " << bus.id << " duty [" << d.sink.bound << ", " << d.supply.bound << "] rating [" << bus.pg_min
        << ", " << bus.pg_max << "]";
      where = s.str();
      return false;
    }
  }
  return true;
}

// The network with `buses` made inverters with their present ratings (the same R rule as the
// remedies: the median R of the network's inverters).
Network converted(const Network& net, const std::vector<BusIndex>& buses) {
  std::vector<Remedy> add;
  std::vector<double> gains;
  for (const Bus& b : net.buses())
    if (b.kind == BusKind::Inverter) gains.push_back(b.droop_gain);
  std::sort(gains.begin(), gains.end());
  for (const BusIndex b : buses) {
    Remedy r;
    r.kind = RemedyKind::AddCedInverter;
    r.bus = b;
    r.pg_min = net.bus(b).pg_min;
    r.pg_max = net.bus(b).pg_max;
    r.droop_gain = gains.empty() ? kR : gains[gains.size() / 2];
    add.push_back(r);
  }
  return applyRemedies(net, add);
}

// The remedies' rating rule written out once more: convert `buses` with their present ratings,
// then design, bound the duties and widen each added rating to its duty bound (outward to 1e-4)
// until the design is valid with every added duty in its rating. True if that happens.
bool settlesByRule(const Network& net, const std::vector<BusIndex>& buses) {
  Network current = converted(net, buses);
  for (int pass = 0; pass < 25; ++pass) {
    const Design d = designConfiguration(current, DesignOptions{});
    if (!d.valid) return false;  // wider ratings only lose satisficing sets: no later pass is valid
    const DutyBounds duties = boundInverterDuties(current, controlFromDesign(d));
    if (duties.status != DutyBoundsStatus::Ok) return false;
    std::string where;
    if (dutiesWithin(current, duties, buses, where)) return true;
    std::vector<Remedy> widen;
    for (const BusIndex b : buses) {
      const InverterDuty* x = duties.find(b);
      Remedy r;
      r.kind = RemedyKind::RateDroopInverter;
      r.bus = b;
      r.pg_min = std::min(current.bus(b).pg_min, std::floor(x->sink.bound * 1e4) / 1e4);
      r.pg_max = std::max(current.bus(b).pg_max, std::ceil(x->supply.bound * 1e4) / 1e4);
      widen.push_back(r);
    }
    current = applyRemedies(current, widen);
  }
  return false;
}

}  // namespace

TEST_CASE("remedies: a key line between two passive buses needs an inverter at both ends, each rated by hand",
          "[remedies]") {
  const Network net = passivePath();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE_FALSE(design.valid);
  REQUIRE(design.selection == KeySelectionOutcome::NoneDeployable);
  REQUIRE(design.key.lines() == std::vector<LineIndex>{lineId(net, "2-3")});

  const RemedySearch search = addInverterRemedies(net, DesignOptions{});
  INFO(search.note);
  CHECK(search.complete);
  // Only 2-3 can be overloaded, so every satisficing set keys it (keying a line whose flow never
  // exceeds its pmax changes no bound), and Definition 6.6 needs an inverter at both its ends:
  // no set without both 2 and 3 can do, so {2, 3} is the only one tried.
  REQUIRE(search.remedies.size() == 2);
  CHECK(search.bus_sets_tried == 1);
  const Remedy* at2 = findRemedy(search.remedies, RemedyKind::AddCedInverter, busId(net, "2"));
  const Remedy* at3 = findRemedy(search.remedies, RemedyKind::AddCedInverter, busId(net, "3"));
  REQUIRE(at2 != nullptr);
  REQUIRE(at3 != nullptr);
  CHECK(at2->line == lineId(net, "2-3"));
  CHECK(at3->line == lineId(net, "2-3"));
  CHECK(at2->enforces_line);  // no infinite bus: auto places the pair symmetric
  CHECK(at3->enforces_line);
  CHECK(at2->droop_gain == Approx(kR).epsilon(1e-15));
  // By hand. Symmetric pair, balanced range: r2 = -r3 and dw = 0, so P_G2 = P_Ref2 - g(P23) with
  // the residue g of eq. (138), and KCL at bus 2 gives h(P23) = P23 + g(P23) = P12 + P_Ref2,
  // P12 = P_Ref1 in [0, 2]. dP_G2/dP_Ref2 = 1 - g'/(1 + g') > 0, so the least P_G2 has P_Ref2 at
  // its lower end L and P12 = 2: P_G2 = L - g(h^-1(2 + L)). It equals L (a rating that holds its
  // own duty) exactly when 2 + L <= (1 - eps) pmax = 0.8, where g = 0: L = -1.2. Bus 3 mirrors
  // it: P_G3 = P_Ref3 + g(P23) <= 1.2. The upper duty of 2 (and lower of 3) is 0, at P12 = 0.
  // The fixed point is approached from inside and rounded outward to 1e-4.
  CHECK(at2->pg_min == Approx(-1.2).margin(1e-4 + 1e-9));
  CHECK(at2->pg_max == Approx(0.0).margin(1e-9));
  CHECK(at3->pg_min == Approx(0.0).margin(1e-9));
  CHECK(at3->pg_max == Approx(1.2).margin(1e-4 + 1e-9));

  // The contract: applied, the design is valid and the new inverters' duties lie in their ratings.
  const Network remedied = applyRemedies(net, search.remedies);
  const Design after = designConfiguration(remedied, DesignOptions{});
  REQUIRE(after.valid);
  CHECK(after.key.lines() == std::vector<LineIndex>{lineId(net, "2-3")});
  const DutyBounds duties = boundInverterDuties(remedied, controlFromDesign(after));
  REQUIRE(duties.status == DutyBoundsStatus::Ok);
  std::string where;
  CHECK(dutiesWithin(remedied, duties, {busId(net, "2"), busId(net, "3")}, where));
  INFO(where);
  CHECK(duties.find(busId(net, "2"))->sink.bound == Approx(at2->pg_min).margin(1e-6));
  CHECK(duties.find(busId(net, "3"))->supply.bound == Approx(at3->pg_max).margin(1e-6));
}

TEST_CASE("remedies: on random trees without a deployable key set, the added inverters make the design valid and "
          "no smaller bus set can",
          "[remedies][property]") {
  std::size_t tested = 0;
  std::size_t two_or_more = 0;
  std::size_t settled_by_rule_only = 0;  // smaller sets excluded only by the rating rule
  // The sanitized build checks memory on a few (each network takes minutes there).
  const std::size_t wanted = CEDPLAN_SANITIZED_BUILD ? 3 : 12;
  for (std::uint64_t seed = 1; seed < 3000 && tested < wanted; ++seed) {
    cedplan::testing::GeneratorOptions g;
    g.num_buses = 5 + seed % 2;
    g.network_bus_fraction = 0.45;
    const Network net = cedplan::testing::randomNetwork(g, seed);
    const Design design = designConfiguration(net, DesignOptions{});
    if (design.valid || design.selection != KeySelectionOutcome::NoneDeployable) continue;
    INFO("seed " << seed);
    const RemedySearch search = addInverterRemedies(net, DesignOptions{});
    INFO(search.note);
    REQUIRE(search.complete);
    if (search.remedies.empty()) continue;  // beyond max_added_inverters or no fixed point: not this test's subject
    ++tested;
    std::vector<BusIndex> added;
    for (const Remedy& r : search.remedies) {
      CHECK(r.kind == RemedyKind::AddCedInverter);
      CHECK(net.bus(*r.bus).kind == BusKind::Network);
      REQUIRE(r.line.has_value());
      CHECK(r.pg_min <= net.bus(*r.bus).pg_min);
      CHECK(r.pg_max >= net.bus(*r.bus).pg_max);
      added.push_back(*r.bus);
    }
    if (added.size() >= 2) ++two_or_more;
    const Network remedied = applyRemedies(net, search.remedies);
    const Design after = designConfiguration(remedied, DesignOptions{});
    REQUIRE(after.valid);
    const DutyBounds duties = boundInverterDuties(remedied, controlFromDesign(after));
    REQUIRE(duties.status == DutyBoundsStatus::Ok);
    std::string where;
    CHECK(dutiesWithin(remedied, duties, added, where));
    INFO(where);
    // Brute force over every smaller set of passive buses: none settles by the same rating rule.
    // Where the design with the present ratings is not valid that is proven without the rule:
    // wider ratings only widen the range, the flow bounds (lp) are monotone in it, and so no
    // rating makes a key set satisficing that is not satisficing there.
    std::vector<BusIndex> passive;
    for (std::size_t b = 0; b < net.numBuses(); ++b)
      if (net.bus(BusIndex{b}).kind == BusKind::Network) passive.push_back(BusIndex{b});
    for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << passive.size()); ++mask) {
      std::vector<BusIndex> subset;
      for (std::size_t i = 0; i < passive.size(); ++i)
        if ((mask >> i) & 1) subset.push_back(passive[i]);
      if (subset.size() >= added.size()) continue;
      INFO("smaller set of " << subset.size());
      if (!designConfiguration(converted(net, subset), DesignOptions{}).valid) continue;
      ++settled_by_rule_only;
      CHECK_FALSE(settlesByRule(net, subset));
    }
  }
  CHECK(tested >= wanted - (CEDPLAN_SANITIZED_BUILD ? 0 : 2));
  if (!CEDPLAN_SANITIZED_BUILD) CHECK(two_or_more >= 1);
  WARN(tested << " networks, " << two_or_more << " needing two or more inverters, " << settled_by_rule_only
              << " smaller sets deployable but not settling");
}

TEST_CASE("remedies: six-bus radial, both CED inverters rated to the fixed point of their worst-case duty, which "
          "the rating then holds (issue 11: 'an upper duty of about 3.0')",
          "[remedies]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE(design.valid);
  REQUIRE(design.ced.size() == 2);  // symmetric on 3-4
  // eps 0.2 is the design's; run's rating step picks eps 0.01 on this network (the numbers).
  for (const double eps : {0.2, 0.01}) {
    INFO("epsilon " << eps);
    ControlConfiguration control = controlFromDesign(design);
    for (CedControl& c : control.ced) c.epsilon = eps;
    const DutyBounds duties = boundInverterDuties(net, control);
    REQUIRE(duties.status == DutyBoundsStatus::Ok);
    const std::vector<Remedy> remedies = ratingRemedies(net, control, duties);
    REQUIRE(remedies.size() == 2);  // the droop inverters keep [0, 1]: dw = 0 under the symmetric pair
    for (const char* id : {"3", "4"}) {
      INFO("bus " << id);
      const Remedy* r = findRemedy(remedies, RemedyKind::RateCedInverter, busId(net, id));
      REQUIRE(r != nullptr);
      const InverterDuty* d = duties.find(busId(net, id));
      CHECK(r->duty_max == d->supply.bound);
      CHECK(r->duty_min == d->sink.bound);
      if (eps == 0.01) {  // the numbers: about [-1.0100, 3.0055] with the present range
        CHECK(r->duty_max == Approx(3.0055).margin(1e-4));
        CHECK(r->duty_min == Approx(-1.0100).margin(1e-4));
      }
      // By hand. The rating is also the set-point box, so the remedy is the fixed point: with
      // P_Ref3 in [L, U], dw = 0 and r3 = -r4, P_G3 = P_Ref3 - g(P34) and KCL at bus 3 gives
      // h(P34) = P34 + g(P34) = P_Ref3 - P_L3 - P31 - P32 with P_L3 <= 4 and P31 = P_L1 - P_Ref1
      // in [-1, 1] (bus 2 alike). P_G3 grows with P_Ref3 (slope 1 - g'/(1 + g') > 0), so its
      // largest value has P_Ref3 = U and is U exactly when h(P34) >= U - 6 never falls below
      // -(1 - eps) pmax, where g < 0: U = 6 - (1 - eps) = 5 + eps. Likewise the least is L when
      // h(P34) <= L + 2 never passes (1 - eps): L = -1 - eps. Bus 4 mirrors bus 3.
      CHECK(r->pg_max == Approx(5.0 + eps).margin(1e-4 + 1e-9));
      CHECK(r->pg_min == Approx(-1.0 - eps).margin(1e-4 + 1e-9));
    }
    // Applied, the same configuration's duty bounds lie within every rating; the first bound
    // does not (re-rating moves the duty: the set-points may now reach the new rating).
    const Network remedied = applyRemedies(net, remedies);
    const DutyBounds after = boundInverterDuties(remedied, control);
    REQUIRE(after.status == DutyBoundsStatus::Ok);
    std::string where;
    CHECK(dutiesWithin(remedied, after, {}, where));
    INFO(where);
    CHECK(after.find(busId(net, "3"))->supply.bound > duties.find(busId(net, "3"))->supply.bound + 1.0);
    // A new design of the re-rated network is still valid (its gains grow with the range).
    CHECK(designConfiguration(remedied, DesignOptions{}).valid);
  }
}

TEST_CASE("remedies: a CED inverter that cannot absorb is never rated below 0: the export that drives its sink duty "
          "is narrowed instead, to the limit found by hand",
          "[remedies]") {
  // Six-bus radial with photovoltaic-like CED ends (P_G in [0, 1] at buses 3 and 4) and the outer
  // inverters generating [0, 0.5].
  std::vector<Bus> buses = cedplan::testing::sixBusRadial().buses();
  for (const char* id : {"1", "2", "5", "6"}) buses[std::stoul(id) - 1].pg_max = 0.5;
  for (const char* id : {"3", "4"}) buses[std::stoul(id) - 1].pg_min = 0.0;
  const Network net("six-bus, CED ends cannot absorb", buses, cedplan::testing::sixBusRadial().lines());
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE(design.valid);
  const ControlConfiguration control = controlFromDesign(design);
  const DutyBounds duties = boundInverterDuties(net, control);
  REQUIRE(duties.status == DutyBoundsStatus::Ok);
  REQUIRE(duties.find(busId(net, "3"))->sink.bound < -1e-3);  // it would have to absorb
  const std::vector<Remedy> remedies = ratingRemedies(net, control, duties);
  for (const Remedy& r : remedies) {
    INFO(r.why);
    if (r.kind == RemedyKind::RateCedInverter || r.kind == RemedyKind::RateDroopInverter)
      CHECK(r.pg_min >= 0.0);
  }
  // By hand (as in the six-bus case): P_G3 = P_Ref3 - g(P34), least at P_Ref3 = 0, with
  // h(P34) = -P_L3 - P31 - P32 <= pg_max1 + pg_max2 (buses 1 and 2 export at most their pg_max).
  // It never needs to sink once h(P34) <= (1 - eps) pmax = 0.8, i.e. pg_max1 + pg_max2 <= 0.8:
  // one quantity alone, pg_max of bus 1 (the first of the two equal choices) <= 0.3, removing
  // 40% of its range. Bus 4 mirrors it with bus 5.
  const Remedy* at1 = findRemedy(remedies, RemedyKind::NarrowRange, busId(net, "1"));
  const Remedy* at5 = findRemedy(remedies, RemedyKind::NarrowRange, busId(net, "5"));
  REQUIRE(at1 != nullptr);
  REQUIRE(at5 != nullptr);
  CHECK(at1->quantity == RangeQuantity::PgMax);
  CHECK(at1->limit == Approx(0.3).margin(1e-4 + 1e-9));
  CHECK(at5->quantity == RangeQuantity::PgMax);
  CHECK(at5->limit == Approx(0.3).margin(1e-4 + 1e-9));
  // The supply side is rated to its fixed point, 6 - 0.8 as before (the load side is unchanged).
  const Remedy* at3 = findRemedy(remedies, RemedyKind::RateCedInverter, busId(net, "3"));
  REQUIRE(at3 != nullptr);
  CHECK(at3->pg_max == Approx(5.2).margin(1e-4 + 1e-9));
  CHECK(at3->pg_min == 0.0);
  const Network remedied = applyRemedies(net, remedies);
  const DutyBounds after = boundInverterDuties(remedied, control);
  std::string where;
  CHECK(dutiesWithin(remedied, after, {}, where));
  INFO(where);
}

TEST_CASE("remedies: uprate_line raises the passive key line to the flow it must carry, with B where that reaches "
          "its capacity",
          "[remedies]") {
  const Network net = passivePath();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE(design.selection == KeySelectionOutcome::NoneDeployable);
  const std::vector<Remedy> remedies = uprateRemedies(net, DesignOptions{}, design);
  // 2-3 is the shown key set's only line and cannot be deployed, so no key line is kept: its flow
  // P23 = P_Ref1 reaches 2 = its capacity B V V (the box, not the capacity row, binds), so pmax 2
  // needs B > 2: B = 2 / 0.9.
  REQUIRE(remedies.size() == 1);
  CHECK(remedies[0].kind == RemedyKind::UprateLine);
  CHECK(remedies[0].line == lineId(net, "2-3"));
  CHECK(remedies[0].pmax == Approx(2.0).margin(1e-9));
  REQUIRE(remedies[0].susceptance.has_value());
  CHECK(*remedies[0].susceptance == Approx(2.0 / 0.9).epsilon(1e-12));
  const Design after = designConfiguration(applyRemedies(net, remedies), DesignOptions{});
  CHECK(after.valid);
  CHECK(after.key.empty());  // plain droop keeps every line within its limit
}

TEST_CASE("remedies: a pmax at its capacity (Lemma 3.4) gets B with pmax 90% of the new capacity", "[remedies]") {
  std::vector<Line> lines = cedplan::testing::sixBusRadial().lines();
  lines[0].pmax = lines[0].susceptance;  // 1-3: pmax = B V V = 2
  const Network net("six-bus, 1-3 at capacity", cedplan::testing::sixBusRadial().buses(), lines);
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE_FALSE(design.valid);
  const std::vector<Remedy> remedies = uprateRemedies(net, DesignOptions{}, design);
  REQUIRE(remedies.size() == 1);
  CHECK(remedies[0].line == lineId(net, "1-3"));
  CHECK(remedies[0].pmax == 2.0);
  CHECK(*remedies[0].susceptance == Approx(2.0 / 0.9).epsilon(1e-12));
  CHECK(designConfiguration(applyRemedies(net, remedies), DesignOptions{}).valid);
}

TEST_CASE("remedies: change_placement names a policy whose design is valid when this one's is not", "[remedies]") {
  // Grid-tied: the key line ends at the infinite bus, which cannot host a CED inverter, so the
  // symmetric policy cannot deploy it; auto (asymmetric with an infinite bus) can.
  const Network net = cedplan::testing::gridTied3();
  DesignOptions symmetric;
  symmetric.placement = PlacementPolicy::Symmetric;
  const Design design = designConfiguration(net, symmetric);
  REQUIRE_FALSE(design.valid);
  const std::vector<Remedy> remedies = placementRemedies(net, symmetric, design);
  REQUIRE(remedies.size() == 1);
  CHECK(remedies[0].kind == RemedyKind::ChangePlacement);
  CHECK(remedies[0].placement == PlacementPolicy::Auto);
  DesignOptions other;
  other.placement = remedies[0].placement;
  CHECK(designConfiguration(net, other).valid);
}

TEST_CASE("remedies: change_placement on six-bus compares the one-CED deployments of 3-4 with the symmetric pair by "
          "their duty excess",
          "[remedies]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE(design.valid);
  const DutyBounds base = boundInverterDuties(net, controlFromDesign(design));
  const std::vector<Remedy> remedies = placementRemedies(net, DesignOptions{}, design);
  // The second method: the asymmetric design (CED at bus 3: both ends need gamma 9, the from end
  // is kept) bounded on its own.
  DesignOptions asymmetric;
  asymmetric.placement = PlacementPolicy::Asymmetric;
  const Design alt = designConfiguration(net, asymmetric);
  REQUIRE(alt.valid);
  const DutyBounds alt_duties = boundInverterDuties(net, controlFromDesign(alt));
  double base_excess = 0.0, alt_excess = 0.0;
  for (const InverterDuty& d : base.inverters) base_excess += d.supplyExcess(net.bus(d.bus)) + d.sinkExcess(net.bus(d.bus));
  for (const InverterDuty& d : alt_duties.inverters) alt_excess += d.supplyExcess(net.bus(d.bus)) + d.sinkExcess(net.bus(d.bus));
  INFO("symmetric excess " << base_excess << ", asymmetric at bus 3 " << alt_excess);
  // Asymmetric enforcement shifts dw (Lemma 6.4), so the droop inverters leave their ranges too:
  // more than twice the symmetric excess. Bus 4's asymmetric deployment mirrors bus 3's on this
  // mirror-symmetric network. So no change is proposed.
  CHECK(alt_excess > 2.0 * base_excess);
  CHECK(base_excess > 1.0);
  CHECK(remedies.empty());
}

TEST_CASE("remedies: designRemedies gives the passive path two alternatives, each valid when applied alone",
          "[remedies]") {
  const Network net = passivePath();
  const Design design = designConfiguration(net, DesignOptions{});
  const RemedySearch search = designRemedies(net, DesignOptions{}, design, controlFromDesign(design), DutyBounds{});
  CHECK(search.complete);
  std::size_t alternatives = 0;
  for (const Remedy& r : search.remedies) alternatives = std::max(alternatives, r.alternative + 1);
  REQUIRE(alternatives == 2);
  for (std::size_t a = 0; a < alternatives; ++a) {
    std::vector<Remedy> one;
    for (const Remedy& r : search.remedies)
      if (r.alternative == a) one.push_back(r);
    INFO("alternative " << a << ": " << toString(one.front().kind));
    CHECK(designConfiguration(applyRemedies(net, one), DesignOptions{}).valid);
  }
}

// A path 1 - 2 - 3 - 4 of inverters with a passive leaf 5 on bus 4: inverter 1 generates [0, 2],
// 2 and 3 generate [0, 2] and load up to 2, 4 loads up to 2; the leaf carries nothing. Each path
// line can carry 2 > pmax 1 with nothing keyed (1-2: P_Ref1 = 2 to a load at 2), and keying its
// neighbours leaves it at least 1 + 2 (2-3: P12 = 1 plus bus 2's 2 to a load at 3).
Network crowdedPath() {
  return Network("crowded path",
                 {inverterBus("1", 0.0, 2.0, 0.0), inverterBus("2", 0.0, 2.0, 2.0), inverterBus("3", 0.0, 2.0, 2.0),
                  inverterBus("4", 0.0, 0.0, 2.0), networkBus("5", 0.0)},
                 {lineOf(1, 2, 4.0, 1.0), lineOf(2, 3, 4.0, 1.0), lineOf(3, 4, 4.0, 1.0), lineOf(4, 5, 4.0, 3.0)});
}

TEST_CASE("remedies: no added inverter helps a forced line whose ends both carry other forced lines", "[remedies]") {
  const Network net = crowdedPath();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE_FALSE(design.valid);
  REQUIRE(design.selection == KeySelectionOutcome::NoneDeployable);
  // By hand: every satisficing set keys all three path lines (see crowdedPath);
  // a CED inverter enforces one line, and buses 2 and 3 each carry two of them: 2-3 has no CED
  // end in any satisficing set, whichever network bus gets an inverter.
  const RemedySearch search = addInverterRemedies(net, DesignOptions{});
  INFO(search.note);
  CHECK(search.complete);
  CHECK(search.remedies.empty());
  CHECK(search.bus_sets_tried == 0);
  CHECK(search.note.find("line 2-3,") != std::string::npos);
  // The same network with an inverter at 5 (the only passive bus) still has no valid design.
  CHECK_FALSE(designConfiguration(converted(net, {busId(net, "5")}), DesignOptions{}).valid);
}

TEST_CASE("remedies: a stop request ends the bus set search incomplete, with nothing claimed", "[remedies]") {
  const Network net = passivePath();
  RemedyOptions options;
  options.progress = Progress{}.withTimeLimit(1e-9);
  const RemedySearch search = addInverterRemedies(net, DesignOptions{}, options);
  CHECK_FALSE(search.complete);
  CHECK(search.remedies.empty());
  CHECK(search.bus_sets_tried == 0);
}

TEST_CASE("remedies: the bus set loop's own time limit ends it incomplete, then the shown set's passive ends are "
          "tried",
          "[remedies]") {
  const Network net = passivePath();
  RemedyOptions options;
  options.bus_set_time_limit = 0.0;  // past before the first bus set
  const RemedySearch search = addInverterRemedies(net, DesignOptions{}, options);
  INFO(search.note);
  CHECK_FALSE(search.complete);
  CHECK(search.bus_sets_tried == 0);
  // Not a stop request: the fallback still runs, and the ends of key line 2-3 deploy it.
  REQUIRE(search.remedies.size() == 2);
  CHECK(search.remedies[0].bus == busId(net, "2"));
  CHECK(search.remedies[1].bus == busId(net, "3"));
  CHECK(search.note.find("not proven") != std::string::npos);
}

TEST_CASE("remedies: applyRemedies changes exactly what each remedy names", "[remedies]") {
  const Network net = cedplan::testing::sixBusRadial();
  Remedy rate;
  rate.kind = RemedyKind::RateCedInverter;
  rate.bus = busId(net, "3");
  rate.pg_min = -2.0;
  rate.pg_max = 4.0;
  Remedy narrow;
  narrow.kind = RemedyKind::NarrowRange;
  narrow.bus = busId(net, "4");
  narrow.quantity = RangeQuantity::PlMax;
  narrow.limit = 2.5;
  Remedy raise;
  raise.kind = RemedyKind::NarrowRange;
  raise.bus = busId(net, "5");
  raise.quantity = RangeQuantity::PgMin;
  raise.limit = 0.25;
  Remedy uprate;
  uprate.kind = RemedyKind::UprateLine;
  uprate.line = lineId(net, "3-4");
  uprate.pmax = 1.4;
  Remedy placement;
  placement.kind = RemedyKind::ChangePlacement;
  const Network out = applyRemedies(net, {rate, narrow, raise, uprate, placement});
  CHECK(out.bus(busId(net, "3")).pg_min == -2.0);
  CHECK(out.bus(busId(net, "3")).pg_max == 4.0);
  CHECK(out.bus(busId(net, "4")).pl_max == 2.5);
  CHECK(out.bus(busId(net, "5")).pg_min == 0.25);
  CHECK(out.line(lineId(net, "3-4")).pmax == 1.4);
  CHECK(out.line(lineId(net, "3-4")).susceptance == 1.5);
  CHECK(out.scenarios().size() == 1);
  for (const char* id : {"1", "2", "6"}) {
    CHECK(out.bus(busId(net, id)).pg_min == net.bus(busId(net, id)).pg_min);
    CHECK(out.bus(busId(net, id)).pg_max == net.bus(busId(net, id)).pg_max);
    CHECK(out.bus(busId(net, id)).pl_max == net.bus(busId(net, id)).pl_max);
  }
}

TEST_CASE("remedies: with a given key set (--key), the inverters are added where that set needs them", "[remedies]") {
  const Network net = passivePath();
  DesignOptions given;
  KeyLineSet key(net.numLines());
  key.insert(lineId(net, "2-3"));
  given.key = key;
  const Design design = designConfiguration(net, given);
  REQUIRE_FALSE(design.valid);
  REQUIRE(design.selection == KeySelectionOutcome::Given);
  const RemedySearch search = designRemedies(net, given, design, controlFromDesign(design), DutyBounds{});
  std::vector<Remedy> added;
  for (const Remedy& r : search.remedies)
    if (r.kind == RemedyKind::AddCedInverter) added.push_back(r);
  REQUIRE(added.size() == 2);
  CHECK(added[0].bus == busId(net, "2"));
  CHECK(added[1].bus == busId(net, "3"));
  CHECK(designConfiguration(applyRemedies(net, added), given).valid);
}

TEST_CASE("remedies: past max_bus_sets the passive ends of the shown key set are tried, marked not proven smallest",
          "[remedies]") {
  // passivePath with a third passive bus 5 (a leaf on 4 that carries nothing): the sets that
  // contain 2 and 3 (the ends of the forced line 2-3) are {2, 3}, {2, 3, 5}; max_bus_sets 0 stops
  // before the first.
  Network path = passivePath();
  std::vector<Bus> buses = path.buses();
  buses.push_back(networkBus("5", 0.0));
  std::vector<Line> lines = path.lines();
  lines.push_back(lineOf(4, 5, 4.0, 3.0));
  const Network net("passive path with a leaf", buses, lines);
  RemedyOptions options;
  options.max_bus_sets = 0;
  const RemedySearch search = addInverterRemedies(net, DesignOptions{}, options);
  CHECK_FALSE(search.complete);
  CHECK(search.bus_sets_tried == 0);
  INFO(search.note);
  REQUIRE(search.remedies.size() == 2);  // 2 and 3, the ends of the shown key line 2-3
  CHECK(search.remedies[0].bus == busId(net, "2"));
  CHECK(search.remedies[1].bus == busId(net, "3"));
  CHECK(search.note.find("not proven") != std::string::npos);
  CHECK(designConfiguration(applyRemedies(net, search.remedies), DesignOptions{}).valid);
}
