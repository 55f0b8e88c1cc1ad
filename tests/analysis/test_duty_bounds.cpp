// Worst-case duties (analysis/duty_bounds.hpp) against a second method: the steady states of the
// nonlinear model (simulation/equilibrium.hpp, Newton on the angles with the sine flows) at every
// vertex of the balanced range, and at the point the bound says attains it.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <sstream>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/duty_bounds.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;

namespace {

// Steady P_G of every bus at `inputs` under `control`; empty when there is no steady state.
std::vector<double> steadyGeneration(const Network& net, const ControlConfiguration& control, const Injections& inputs) {
  const Equilibrium eq = findEquilibrium(net, control, inputs);
  if (!eq.converged()) return {};
  DroopDynamics dynamics(net, control);
  dynamics.setInputs(inputs);
  std::vector<double> state(dynamics.numStates());
  for (std::size_t s = 0; s < state.size(); ++s) state[s] = eq.angles[dynamics.busOf(s).value()];
  std::vector<double> pg(net.numBuses(), 0.0);
  for (std::size_t b = 0; b < net.numBuses(); ++b)
    if (net.bus(BusIndex{b}).kind == BusKind::Inverter) pg[b] = dynamics.generation(BusIndex{b}, state, eq.frequency);
  return pg;
}

// Every vertex of {x in the box : sum(P_Ref - P0_L) = 0} (no infinite bus): all coordinates at a
// bound but at most one, which balances the sum.
void forEachBalancedVertex(const Network& net, const std::function<void(const Injections&)>& visit) {
  struct Coordinate {
    std::size_t bus;
    bool is_load;
    double lo, hi, sign;
  };
  std::vector<Coordinate> coords;
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    if (bus.kind == BusKind::Inverter && bus.pg_max > bus.pg_min) coords.push_back({b, false, bus.pg_min, bus.pg_max, 1.0});
    if (bus.pl_max > 0.0) coords.push_back({b, true, 0.0, bus.pl_max, -1.0});
  }
  Injections base{std::vector<double>(net.numBuses(), 0.0), std::vector<double>(net.numBuses(), 0.0)};
  for (std::size_t b = 0; b < net.numBuses(); ++b) base.pref[b] = net.bus(BusIndex{b}).pg_min;  // fixed ones
  const std::size_t m = coords.size();
  for (std::size_t free = 0; free < m; ++free) {
    for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << (m - 1)); ++mask) {
      Injections x = base;
      double sum = 0.0;
      std::size_t bit = 0;
      for (std::size_t i = 0; i < m; ++i) {
        if (i == free) continue;
        const Coordinate& c = coords[i];
        const double v = (mask >> bit++) & 1 ? c.hi : c.lo;
        (c.is_load ? x.pload : x.pref)[c.bus] = v;
      }
      for (std::size_t b = 0; b < net.numBuses(); ++b) sum += x.pref[b] - x.pload[b];
      const Coordinate& f = coords[free];
      const double v = (f.is_load ? x.pload : x.pref)[f.bus] - sum / f.sign;  // its own term balances the rest
      if (v < f.lo - 1e-12 || v > f.hi + 1e-12) continue;
      (f.is_load ? x.pload : x.pref)[f.bus] = std::clamp(v, f.lo, f.hi);
      visit(x);
    }
  }
}

struct Comparison {
  std::size_t vertices = 0, solved = 0;
  double worst_excess = -1e300;  // max over vertices and inverters of (vertex P_G - bound), both ends
  double worst_attain_gap = 0.0;  // max |P_G at the attaining point - bound| over proven extremes
  std::string worst_where;        // the vertex and inverter of worst_excess
  double worst_proof_gap = 0.0;   // max |bound - attained| over proven extremes
  std::size_t max_lps = 0;
};

Comparison compare(const Network& net, const ControlConfiguration& control, const DutyBounds& duties) {
  Comparison out;
  forEachBalancedVertex(net, [&](const Injections& x) {
    ++out.vertices;
    const std::vector<double> pg = steadyGeneration(net, control, x);
    if (pg.empty()) return;
    ++out.solved;
    for (const InverterDuty& d : duties.inverters) {
      const double e = std::max(pg[d.bus.value()] - d.supply.bound, d.sink.bound - pg[d.bus.value()]);
      if (e > out.worst_excess) {
        out.worst_excess = e;
        std::ostringstream s;
        s << "bus " << net.bus(d.bus).id << " pg " << pg[d.bus.value()] << " in [" << d.sink.bound << ", " << d.supply.bound << "] at pref";
        for (double v : x.pref) s << " " << v;
        s << " pload";
        for (double v : x.pload) s << " " << v;
        out.worst_where = s.str();
      }
    }
  });
  for (const InverterDuty& d : duties.inverters)
    for (const DutyExtreme* e : {&d.supply, &d.sink}) {
      if (!e->proven) continue;
      const std::vector<double> pg = steadyGeneration(net, control, e->point);
      REQUIRE_FALSE(pg.empty());
      out.worst_attain_gap = std::max(out.worst_attain_gap, std::abs(pg[d.bus.value()] - e->attained));
      out.worst_proof_gap = std::max(out.worst_proof_gap, std::abs(e->bound - e->attained));
      out.max_lps = std::max(out.max_lps, e->lps);
    }
  return out;
}

}  // namespace

TEST_CASE("duty bounds: the residue of eq. (138) is 0 up to (1 - eps) pmax and (gamma_max - 1) pmax at pmax",
          "[duty]") {
  const CedControl ced{BusIndex{0}, LineIndex{0}, 5.5, 0.2};
  CHECK(gainResidue(ced, 2.0, 1.6) == 0.0);
  CHECK(gainResidue(ced, 2.0, 2.0) == Approx(4.5 * 2.0).epsilon(1e-15));
  CHECK(gainResidue(ced, 2.0, -2.0) == Approx(-9.0).epsilon(1e-15));
  // Mid-ramp: gamma = 1 + 4.5 * 0.5 = 3.25 at |P| = 1.8, residue 2.25 * 1.8.
  CHECK(gainResidue(ced, 2.0, 1.8) == Approx(2.25 * 1.8).epsilon(1e-14));
}

TEST_CASE("duty bounds: plain droop on a balanced range gives every inverter exactly its set-point box", "[duty]") {
  // dw = sum(P_Ref - P0_L) / sum(D) = 0 on the balanced range, so P_G = P_Ref (eq. (4)).
  const Network net = cedplan::testing::sixBusRadial();
  const DutyBounds duties = boundInverterDuties(net, {});
  REQUIRE(duties.status == DutyBoundsStatus::Ok);
  for (const InverterDuty& d : duties.inverters) {
    const Bus& bus = net.bus(d.bus);
    CHECK(d.supply.bound == Approx(bus.pg_max).margin(1e-9));
    CHECK(d.sink.bound == Approx(bus.pg_min).margin(1e-9));
    CHECK(d.supply.proven);
    CHECK(d.sink.proven);
  }
}

TEST_CASE("duty bounds: six-bus radial, the design's CED inverters need an upper duty of about 3.0 (issue 11)",
          "[duty]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE(design.valid);
  const ControlConfiguration control = controlFromDesign(design);
  REQUIRE(control.ced.size() == 2);  // symmetric on 3-4
  const DutyBounds duties = boundInverterDuties(net, control);
  REQUIRE(duties.status == DutyBoundsStatus::Ok);
  for (const CedControl& c : control.ced) {
    const InverterDuty* d = duties.find(c.bus);
    REQUIRE(d != nullptr);
    INFO("bus " << net.bus(c.bus).id << ": [" << d->sink.bound << ", " << d->supply.bound << "]");
    CHECK(d->supply.proven);
    CHECK(d->supply.bound > 2.9);
    CHECK(d->supply.bound < 3.2);
    // The point the issue found by hand (all P_Ref = 1, loads 1, 1, 4, 0, 0, 0) stays below it.
    const Injections by_hand{{1, 1, 1, 1, 1, 1}, {1, 1, 4, 0, 0, 0}};
    const std::vector<double> pg = steadyGeneration(net, control, by_hand);
    REQUIRE_FALSE(pg.empty());
    CHECK(pg[c.bus.value()] <= d->supply.bound + 1e-9);
  }
  const Comparison cmp = compare(net, control, duties);
  INFO(cmp.solved << " of " << cmp.vertices << " vertices solved; worst " << cmp.worst_where);
  CHECK(cmp.solved > 0);
  CHECK(cmp.worst_excess <= 1e-8);        // no vertex beyond the bound
  CHECK(cmp.worst_attain_gap <= 1e-6);    // and the bound is a real steady state (radial: tight)
}

TEST_CASE("duty bounds: on 30 random radial networks no vertex of the range exceeds the bound, and each proven "
          "bound is attained by a steady state of the nonlinear model",
          "[duty][property]") {
  std::size_t tested = 0, with_ced = 0, asymmetric = 0;
  for (std::uint64_t seed = 1; seed < 400 && tested < 30; ++seed) {
    cedplan::testing::GeneratorOptions g;
    g.num_buses = 5;
    const Network net = cedplan::testing::randomNetwork(g, seed);
    DesignOptions options;
    if (seed % 2 == 0) options.placement = PlacementPolicy::Asymmetric;  // the Lemma 6.4 frequency shift
    const Design design = designConfiguration(net, options);
    if (!design.valid || design.ced.empty()) continue;
    const ControlConfiguration control = controlFromDesign(design);
    const DutyBounds duties = boundInverterDuties(net, control);
    REQUIRE(duties.status == DutyBoundsStatus::Ok);
    const Comparison cmp = compare(net, control, duties);
    INFO("seed " << seed << ": " << cmp.solved << " of " << cmp.vertices << " vertices solved, LPs " << cmp.max_lps
                 << ", proof gap " << cmp.worst_proof_gap << "; worst " << cmp.worst_where);
    CHECK(cmp.worst_excess <= 1e-8);
    CHECK(cmp.worst_attain_gap <= 1e-6);
    std::size_t proven = 0, extremes = 0;
    std::ostringstream unproven;
    for (const InverterDuty& d : duties.inverters) {
      extremes += 2;
      proven += (d.supply.proven ? 1 : 0) + (d.sink.proven ? 1 : 0);
      for (const DutyExtreme* e : {&d.supply, &d.sink})
        if (!e->proven)
          unproven << " bus " << net.bus(d.bus).id << (e == &d.supply ? " supply " : " sink ") << e->bound << " vs "
                   << e->attained << " after " << e->lps << " LPs;";
    }
    INFO("unproven:" << unproven.str());
    CHECK(proven == extremes);  // small trees: the branch and bound closes every gap
    ++tested;
    ++with_ced;
    if (std::any_of(design.ced.begin(), design.ced.end(),
                    [](const CedDesign& d) { return d.assignment.placement == Placement::Asymmetric; }))
      ++asymmetric;
  }
  CHECK(tested == 30);
  CHECK(asymmetric >= 5);
}
