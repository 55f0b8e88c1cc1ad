// The DC worst case of each line over the balanced injection box (dc_worst_case.hpp), checked
// against a hand computation on a 3-bus mesh and against brute force over the vertices of the
// balanced box with DC flows from a dense Gaussian elimination written here.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "cedplan/analysis/dc_worst_case.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

Bus makeBus(const char* id, BusKind kind, double pg_min, double pg_max, double pl_max) {
  Bus b;
  b.id = id;
  b.kind = kind;
  b.droop_gain = kind == BusKind::Inverter ? std::numbers::pi / 10.0 : 0.0;
  b.load_damping = kind == BusKind::Network ? 0.01 : 0.001;
  b.pg_min = pg_min;
  b.pg_max = pg_max;
  b.pl_max = pl_max;
  if (kind == BusKind::Infinite) {
    b.pg_min = -std::numeric_limits<double>::infinity();
    b.pg_max = std::numeric_limits<double>::infinity();
  }
  return b;
}

Line makeLine(std::size_t from, std::size_t to, double b, double pmax) {
  Line l;
  l.id = std::to_string(from + 1) + "-" + std::to_string(to + 1);
  l.from = BusIndex{from};
  l.to = BusIndex{to};
  l.susceptance = b;
  l.pmax = pmax;
  return l;
}

// The 3-bus mesh of the hand computation: a triangle of unit lines; bus 1 a source in [0, 2],
// bus 2 a load up to 1, bus 3 a source in [0, 1].
Network triangle() {
  return Network("triangle", {makeBus("1", BusKind::Inverter, 0, 2, 0), makeBus("2", BusKind::Network, 0, 0, 1),
                              makeBus("3", BusKind::Inverter, 0, 1, 0)},
                 {makeLine(0, 1, 1.0, 0.9), makeLine(1, 2, 1.0, 0.9), makeLine(0, 2, 1.0, 0.9)});
}

// DC flows for balanced injections s (slack: the infinite bus, else bus 0), by Gaussian
// elimination with partial pivoting on the dense reduced Laplacian: shares no code with Eigen.
std::vector<double> denseDcFlows(const Network& net, const std::vector<double>& s) {
  const std::size_t n = net.numBuses();
  std::size_t slack = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (net.bus(BusIndex{k}).kind == BusKind::Infinite) slack = k;
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    const double c = net.capacity(LineIndex{l});
    const std::size_t i = line.from.value(), j = line.to.value();
    a[i][i] += c, a[j][j] += c, a[i][j] -= c, a[j][i] -= c;
  }
  for (std::size_t k = 0; k < n; ++k) a[k][n] = s[k];
  // Fix the slack's angle at 0: replace its row by delta_slack = 0.
  for (std::size_t j = 0; j <= n; ++j) a[slack][j] = 0.0;
  a[slack][slack] = 1.0;
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t piv = col;
    for (std::size_t r = col + 1; r < n; ++r)
      if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
    std::swap(a[col], a[piv]);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (std::size_t j = col; j <= n; ++j) a[r][j] -= f * a[col][j];
    }
  }
  std::vector<double> delta(n);
  for (std::size_t k = 0; k < n; ++k) delta[k] = a[k][n] / a[k][k];
  std::vector<double> f(net.numLines());
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    f[l] = net.capacity(LineIndex{l}) * (delta[line.from.value()] - delta[line.to.value()]);
  }
  return f;
}

// Max and min of each line's DC flow over the vertices of the balanced box: every vertex of
// {box, sum s = 0} has all buses but at most one at a bound (with an infinite bus: the box's
// own vertices, the grid taking the rest).
void bruteForce(const Network& net, std::vector<double>& hi, std::vector<double>& lo) {
  const std::size_t n = net.numBuses();
  hi.assign(net.numLines(), -std::numeric_limits<double>::infinity());
  lo.assign(net.numLines(), std::numeric_limits<double>::infinity());
  std::optional<std::size_t> grid;
  for (std::size_t k = 0; k < n; ++k)
    if (net.bus(BusIndex{k}).kind == BusKind::Infinite) grid = k;
  for (std::size_t free = 0; free < n; ++free) {
    if (grid && free != *grid) continue;
    for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
      if ((mask >> free) & 1U) continue;
      std::vector<double> s(n, 0.0);
      double sum = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (k == free) continue;
        const Bus& b = net.bus(BusIndex{k});
        s[k] = ((mask >> k) & 1U) ? b.pg_max : b.pg_min - b.pl_max;
        sum += s[k];
      }
      s[free] = -sum;
      if (!grid) {
        const Bus& b = net.bus(BusIndex{free});
        if (s[free] < b.pg_min - b.pl_max - 1e-12 || s[free] > b.pg_max + 1e-12) continue;
      }
      const std::vector<double> f = denseDcFlows(net, s);
      for (std::size_t l = 0; l < f.size(); ++l) hi[l] = std::max(hi[l], f[l]), lo[l] = std::min(lo[l], f[l]);
    }
  }
}

}  // namespace

TEST_CASE("DC worst case of a 3-bus mesh by hand", "[analysis][dc]") {
  const Network net = triangle();
  const std::optional<Ptdf> ptdf = computePtdf(net);
  REQUIRE(ptdf);
  // Slack bus 1: 1 p.u. into bus 2 goes 2/3 straight to bus 1 and 1/3 round through bus 3.
  CHECK(ptdf->at(0, 1) == Approx(-2.0 / 3.0));
  CHECK(ptdf->at(0, 2) == Approx(-1.0 / 3.0));
  CHECK(ptdf->at(0, 0) == 0.0);
  const DcWorstCase dc = dcWorstCase(net, *ptdf);
  REQUIRE(dc.feasible);
  // f(1-2) = -2/3 s2 - 1/3 s3 with s1 = -s2 - s3 in [0, 2]: max 2/3 (bus 2 at full load fed by
  // bus 1), min 0 (bus 3 cannot export without a load: s2 + s3 <= 0).
  CHECK(dc.lines[0].max_flow == Approx(2.0 / 3.0));
  CHECK(dc.lines[0].min_flow == Approx(0.0).margin(1e-12));
  double sum = 0.0;
  for (const double v : dc.lines[0].max_injections) sum += v;
  CHECK(sum == Approx(0.0).margin(1e-12));
  // The point is a range point with these injections.
  const Injections x = inputsForInjections(net, dc.lines[0].max_injections);
  for (std::size_t k = 0; k < 3; ++k) {
    const Bus& b = net.bus(BusIndex{k});
    CHECK(x.pref[k] >= b.pg_min);
    CHECK(x.pref[k] <= b.pg_max);
    CHECK(x.pload[k] >= 0.0);
    CHECK(x.pload[k] <= b.pl_max);
    CHECK(x.pref[k] - x.pload[k] == Approx(dc.lines[0].max_injections[k]));
  }
}

TEST_CASE("DC worst case equals brute force over the balanced box's vertices", "[analysis][dc]") {
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    GeneratorOptions g;
    g.num_buses = 3 + seed % 6;
    g.extra_lines = seed % 4;
    g.with_infinite_bus = seed % 5 == 0;
    const Network net = randomNetwork(g, seed);
    const DcWorstCase dc = dcWorstCase(net);
    if (!dc.feasible) continue;
    std::vector<double> hi, lo;
    bruteForce(net, hi, lo);
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      INFO("seed " << seed << " line " << net.line(LineIndex{l}).id);
      CHECK(dc.lines[l].max_flow == Approx(hi[l]).margin(1e-9));
      CHECK(dc.lines[l].min_flow == Approx(lo[l]).margin(1e-9));
      // The reported maximizer gives the maximum.
      CHECK(denseDcFlows(net, dc.lines[l].max_injections)[l] == Approx(hi[l]).margin(1e-9));
    }
    ++checked;
  }
  CHECK(checked > 30);
}

TEST_CASE("no DC model on a disconnected network", "[analysis][dc]") {
  const Network net("split", {makeBus("1", BusKind::Inverter, 0, 1, 0), makeBus("2", BusKind::Inverter, 0, 1, 1),
                              makeBus("3", BusKind::Inverter, 0, 1, 1)},
                    {makeLine(0, 1, 1.0, 0.5)});
  CHECK_FALSE(computePtdf(net).has_value());
  CHECK_FALSE(dcWorstCase(net).feasible);
}
