// Nonlinear witnesses of key lines (simulation/key_line_witness.hpp), checked against
//  - an independent dense Newton written here from SPEC §2 (lossless, Δω = 0 at a balanced point:
//    P_Ref,k − P0_L,k = Σ_m B_km V_k V_m sin(δ_k − δ_m)), and the range box of Definition 5.1;
//  - the rigorous bounds: a witness of line l is a state every relaxation with E \ {l} keyed
//    contains, so lp's and kvl's bound of l is at least its flow, and E \ {l} fails both tests.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/model/network_generator.hpp"
#include "cedplan/simulation/key_line_witness.hpp"

using namespace cedplan;

namespace {

// Flows (from -> to) of the cohesive solution of the lossless power balance at `point`, or
// nullopt (no convergence, or some |θ| >= π/2). Bus 0 is the reference.
std::optional<std::vector<double>> denseNewtonFlows(const Network& net, const Injections& point) {
  const std::size_t n = net.numBuses();
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  const auto mismatch = [&](const Eigen::VectorXd& d) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) r[static_cast<Eigen::Index>(k)] = point.pref[k] - point.pload[k];
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      const Line& ln = net.line(LineIndex{l});
      const auto i = static_cast<Eigen::Index>(ln.from.value()), j = static_cast<Eigen::Index>(ln.to.value());
      const double f = net.capacity(LineIndex{l}) * std::sin(d[i] - d[j]);
      r[i] -= f;
      r[j] += f;
    }
    return r;
  };
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd r = mismatch(delta);
    if (r.lpNorm<Eigen::Infinity>() < 1e-12) break;
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      const Line& ln = net.line(LineIndex{l});
      const auto i = static_cast<Eigen::Index>(ln.from.value()), j = static_cast<Eigen::Index>(ln.to.value());
      const double g = net.capacity(LineIndex{l}) * std::cos(delta[i] - delta[j]);
      jac(i, i) += g;
      jac(j, j) += g;
      jac(i, j) -= g;
      jac(j, i) -= g;
    }
    const Eigen::Index m = static_cast<Eigen::Index>(n) - 1;  // bus 0 fixed at 0
    const Eigen::VectorXd step = jac.bottomRightCorner(m, m).fullPivLu().solve(r.tail(m));
    double t = 1.0;
    Eigen::VectorXd next = delta;
    for (int halving = 0; halving < 30; ++halving, t /= 2) {
      next.tail(m) = delta.tail(m) + t * step;
      if (mismatch(next).lpNorm<Eigen::Infinity>() < r.lpNorm<Eigen::Infinity>()) break;
    }
    delta = next;
  }
  if (mismatch(delta).lpNorm<Eigen::Infinity>() > 1e-9) return std::nullopt;
  std::vector<double> flows(net.numLines());
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& ln = net.line(LineIndex{l});
    const double theta = delta[static_cast<Eigen::Index>(ln.from.value())] - delta[static_cast<Eigen::Index>(ln.to.value())];
    if (std::abs(theta) >= std::numbers::pi / 2) return std::nullopt;
    flows[l] = net.capacity(LineIndex{l}) * std::sin(theta);
  }
  return flows;
}

// A generated mesh whose range is `factor` times wider (generation and load), so that lines
// exceed their limits with no key line.
Network stressedMesh(std::uint64_t seed, double factor) {
  NetworkGeneratorOptions gen;
  gen.buses = 10;
  gen.extra_lines = 4;
  const Network base = generateNetwork(gen, seed);
  std::vector<Bus> buses = base.buses();
  for (Bus& b : buses) {
    b.pg_min *= factor;
    b.pg_max *= factor;
    b.pl_max *= factor;
  }
  return Network(base.name(), std::move(buses), base.lines());
}

KeyLineSet allBut(const Network& net, LineIndex line) {
  KeyLineSet key(net.numLines());
  for (std::size_t l = 0; l < net.numLines(); ++l)
    if (l != line.value()) key.insert(LineIndex{l});
  return key;
}

}  // namespace

TEST_CASE("a witness is a cohesive equilibrium of the range loading its line past pmax with the others within, "
          "and every rigorous bound contains it",
          "[witness]") {
  std::size_t witnesses = 0, lines_over = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const Network net = stressedMesh(seed, 12.0);
    std::vector<LineIndex> all(net.numLines());
    for (std::size_t l = 0; l < all.size(); ++l) all[l] = LineIndex{l};
    const std::vector<std::optional<KeyLineWitness>> found = findKeyLineWitnesses(net, all, {2});
    REQUIRE(found.size() == net.numLines());
    const FlowBounds alone = boundLineFlows(net, KeyLineSet(net.numLines()), BoundOptions{BoundMethod::Kvl});
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      INFO("seed " << seed << " line " << net.line(LineIndex{l}).id);
      lines_over += alone.lines[l].ok ? 0 : 1;
      const std::optional<KeyLineWitness>& w = found[l];
      if (!w || !w->proves_needed) continue;
      ++witnesses;
      CHECK(w->line.value() == l);
      // The point is in the range box (Definition 5.1) and balanced.
      double balance = 0.0;
      for (std::size_t k = 0; k < net.numBuses(); ++k) {
        const Bus& bus = net.bus(BusIndex{k});
        CHECK(w->point.pref[k] >= bus.pg_min - 1e-12);
        CHECK(w->point.pref[k] <= bus.pg_max + 1e-12);
        CHECK(w->point.pload[k] >= -1e-12);
        CHECK(w->point.pload[k] <= bus.pl_max + 1e-12);
        balance += w->point.pref[k] - w->point.pload[k];
      }
      CHECK(std::abs(balance) < 1e-9);
      // The independent equilibrium: the same flow, past pmax; every other line within.
      const std::optional<std::vector<double>> flows = denseNewtonFlows(net, w->point);
      REQUIRE(flows.has_value());
      CHECK((*flows)[l] == Approx(w->flow).margin(1e-8));
      CHECK(std::abs((*flows)[l]) > net.line(LineIndex{l}).pmax);
      for (std::size_t e = 0; e < net.numLines(); ++e)
        if (e != l) CHECK(std::abs((*flows)[e]) <= net.line(LineIndex{e}).pmax * (1 + 1e-9));
      // Inside every rigorous relaxation with the other lines keyed: the bound is at least the flow.
      for (const BoundMethod method : {BoundMethod::Lp, BoundMethod::Kvl}) {
        const FlowBounds b = boundLineFlows(net, allBut(net, LineIndex{l}), BoundOptions{method});
        REQUIRE(b.status == BoundsStatus::Ok);
        const double reach = w->flow > 0 ? b.lines[l].ub : -b.lines[l].lb;
        CHECK(reach >= std::abs(w->flow) - 1e-9);
        CHECK_FALSE(b.satisficing);
      }
    }
  }
  // Not vacuous: most lines over pmax in these networks get a witness (measured: 121 of 154).
  INFO(witnesses << " witnesses, " << lines_over << " lines over pmax with no key line");
  CHECK(witnesses >= 100);
  CHECK(witnesses <= lines_over);
}

TEST_CASE("no witness where the bounds prove a line within pmax, and none on lossy networks", "[witness]") {
  const Network net = stressedMesh(3, 12.0);
  std::vector<LineIndex> all(net.numLines());
  for (std::size_t l = 0; l < all.size(); ++l) all[l] = LineIndex{l};
  const std::vector<std::optional<KeyLineWitness>> found = findKeyLineWitnesses(net, all, {1});
  // A line whose kvl bound is within pmax with no key line has no state past pmax at all.
  const FlowBounds alone = boundLineFlows(net, KeyLineSet(net.numLines()), BoundOptions{BoundMethod::Kvl});
  for (std::size_t l = 0; l < net.numLines(); ++l)
    if (alone.lines[l].ok) CHECK_FALSE(found[l].has_value());
  // The same results on one thread and two.
  const std::vector<std::optional<KeyLineWitness>> two = findKeyLineWitnesses(net, all, {2});
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    REQUIRE(found[l].has_value() == two[l].has_value());
    if (found[l]) CHECK(found[l]->flow == two[l]->flow);
  }
  std::vector<Line> lossy_lines = net.lines();
  lossy_lines.front().conductance = 0.1 * lossy_lines.front().susceptance;
  const Network lossy(net.name(), net.buses(), lossy_lines);
  for (const auto& w : findKeyLineWitnesses(lossy, all, {1})) CHECK_FALSE(w.has_value());
}
