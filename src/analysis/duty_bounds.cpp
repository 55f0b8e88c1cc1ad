// Worst-case duties (include/cedplan/analysis/duty_bounds.hpp): the LP relaxation of the steady
// states over the range, with each CED residue r = g(P) relaxed to the hull of g on an interval
// of P, and a best-first branch and bound on those intervals.
#include "cedplan/analysis/duty_bounds.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>

#include "cedplan/analysis/range_points.hpp"
#include "cedplan/model/bounded_gain.hpp"

namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// CLP tolerances: well below DutyBoundOptions::tolerance.
constexpr double kLpTolerance = 1e-10;
// A relaxation point "satisfies the gain law" when every residue is within this of g(P).
constexpr double kLawTolerance = 1e-8;
// Hull rows per CED entry: a chord and three tangents, or three rows per side of a mixed interval.
constexpr int kHullRows = 6;
// Every hull row is loosened by this (relative to the residue's scale) so that rounding in
// its slope and offset never cuts off a point of the graph.
constexpr double kHullSlack = 1e-12;

double clpBound(double x) {
  if (x == kInf) return COIN_DBL_MAX;
  if (x == -kInf) return -COIN_DBL_MAX;
  return x;
}

// The residue g(P) = (gamma(|P|) - 1) P of one CED entry (eq. (138)) over the principal region
// |P| <= C: 0 on [-p0, p0] with p0 = (1 - epsilon) pmax; a (|P| - p0) P up to pmax, a =
// (gamma_max - 1) / (epsilon pmax); (gamma_max - 1) P beyond. Odd and increasing; convex on
// [0, pmax], concave on [-pmax, 0], linear beyond +-pmax (a steady state may put a key line
// beyond pmax where its CED inverter leaves its rating: Lemma 6.2's assumption fails there).
struct Residue {
  double pmax = 1.0;
  double p0 = 0.8;
  double a = 0.0;
  double capacity = 2.0;

  Residue(const CedControl& ced, double line_pmax, double line_capacity)
      : pmax(line_pmax),
        p0((1.0 - ced.epsilon) * line_pmax),
        a((ced.gamma_max - 1.0) / (ced.epsilon * line_pmax)),
        capacity(line_capacity) {}

  [[nodiscard]] double value(double p) const {
    const double q = std::abs(p);
    if (q <= p0) return 0.0;
    if (q <= pmax) return a * (q - p0) * p;
    return a * (pmax - p0) * p;  // (gamma_max - 1) P
  }
  // The slope just right of P (left of P with `left`).
  [[nodiscard]] double slope(double p, bool left = false) const {
    const double q = std::abs(p);
    const bool outward = (p > 0) != left;  // moving away from 0
    if (q < p0 || (q == p0 && !outward)) return 0.0;
    if (q > pmax || (q == pmax && outward)) return a * (pmax - p0);
    return a * (2.0 * q - p0);
  }
  [[nodiscard]] double scale() const { return 1.0 + a * (pmax - p0) * capacity; }
  // Where the pieces meet.
  [[nodiscard]] std::array<double, 5> breakpoints() const { return {-pmax, -p0, 0.0, p0, pmax}; }
};

// r <= slope * P + offset (upper) or r >= slope * P + offset.
struct HalfPlane {
  double slope = 0.0;
  double offset = 0.0;
  bool upper = true;
};

// Does `h` hold at every point of g's graph over [u, v]? The gap h - g is linear on the flat and
// linear pieces and quadratic on the ramps, so its extremes are at the piece ends or at a
// quadratic's vertex: those points are checked.
bool holdsOnGraph(const Residue& g, const HalfPlane& h, double u, double v) {
  std::vector<double> points{u, v};
  for (const double b : g.breakpoints())
    if (b > u && b < v) points.push_back(b);
  if (g.a > 0.0) {
    // Ramp P in (p0, pmax): g = a P^2 - a p0 P; ramp P in (-pmax, -p0): g = -a P^2 - a p0 P.
    for (const double vertex : {(h.slope + g.a * g.p0) / (2.0 * g.a), -(h.slope + g.a * g.p0) / (2.0 * g.a)})
      if (vertex > u && vertex < v) points.push_back(vertex);
  }
  const double slack = 1e-13 * g.scale();
  for (const double p : points) {
    const double gap = h.slope * p + h.offset - g.value(p);
    if (h.upper ? gap < -slack : gap > slack) return false;
  }
  return true;
}

// How far `h` lies from the graph on average (smaller: a tighter row).
double looseness(const Residue& g, const HalfPlane& h, double u, double v) {
  double sum = 0.0;
  constexpr int kSamples = 16;
  for (int i = 0; i <= kSamples; ++i) {
    const double p = u + (v - u) * i / kSamples;
    sum += std::abs(h.slope * p + h.offset - g.value(p));
  }
  return sum;
}

// Rows of a polyhedral outer approximation of g's graph over [u, v] (at most kHullRows): the
// valid ones among the chords and tangents at the ends, the breakpoints inside and the middle of
// each piece, the tightest first. Exact hull on a single piece of one curvature.
std::vector<HalfPlane> hullRows(const Residue& g, double u, double v) {
  std::vector<HalfPlane> rows;
  if (v - u <= 1e-14 * g.pmax) {
    rows.push_back({0.0, g.value(u) + kHullSlack * g.scale(), true});
    rows.push_back({0.0, g.value(u) - kHullSlack * g.scale(), false});
    return rows;
  }
  std::vector<double> knots{u};
  for (const double b : g.breakpoints())
    if (b > u && b < v) knots.push_back(b);
  knots.push_back(v);
  std::vector<double> points = knots;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) points.push_back(0.5 * (knots[i] + knots[i + 1]));
  std::vector<HalfPlane> candidates;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t k = i + 1; k < points.size(); ++k) {
      const double p = points[i], q = points[k];
      if (q == p) continue;
      const double s = (g.value(q) - g.value(p)) / (q - p);
      candidates.push_back({s, g.value(p) - s * p, true});
      candidates.push_back({s, g.value(p) - s * p, false});
    }
    for (const bool left : {false, true}) {
      const double s = g.slope(points[i], left);
      candidates.push_back({s, g.value(points[i]) - s * points[i], true});
      candidates.push_back({s, g.value(points[i]) - s * points[i], false});
    }
  }
  for (const bool upper : {true, false}) {
    std::vector<std::pair<double, HalfPlane>> valid;
    for (const HalfPlane& h : candidates)
      if (h.upper == upper && holdsOnGraph(g, h, u, v)) valid.push_back({looseness(g, h, u, v), h});
    std::sort(valid.begin(), valid.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < valid.size() && i < static_cast<std::size_t>(kHullRows / 2); ++i)
      rows.push_back(valid[i].second);
  }
  const double slack = kHullSlack * g.scale();
  for (HalfPlane& h : rows) h.offset += h.upper ? slack : -slack;
  return rows;
}

// The relaxation of one network under one configuration (columns and rows in the .hpp's words).
class DutyRelaxation {
 public:
  DutyRelaxation(const Network& network, const ControlConfiguration& control)
      : network_(network), control_(control), nb_(network.numBuses()), nl_(network.numLines()) {
    for (const CedControl& c : control.ced)
      residues_.emplace_back(c, cedFlowLimit(network, c.line, c.bus), network.capacity(c.line));  // lossy: own-end limit
    // A symmetric pair with equal gains has r_m = g(P_m,k) = -g(P_k,m) = -r_k exactly: one row
    // r_k + r_m = 0 keeps it so (their sum, and so dw, is then what Lemma 6.4 says: unshifted).
    for (std::size_t j = 0; j < control.ced.size(); ++j)
      for (std::size_t i = 0; i < j; ++i) {
        const CedControl& a = control.ced[i];
        const CedControl& b = control.ced[j];
        if (a.line == b.line && a.bus != b.bus && a.gamma_max == b.gamma_max && a.epsilon == b.epsilon)
          mirrors_.push_back({i, j});
      }
    build();
  }

  [[nodiscard]] std::size_t numEntries() const { return control_.ced.size(); }
  [[nodiscard]] const Residue& residue(std::size_t j) const { return residues_[j]; }
  // +1 when entry j's line runs from its CED bus, -1 when it runs towards it.
  [[nodiscard]] double orientation(std::size_t j) const {
    return network_.line(control_.ced[j].line).from == control_.ced[j].bus ? 1.0 : -1.0;
  }
  [[nodiscard]] double capacityOf(std::size_t j) const { return residues_[j].capacity; }

  // Entry j's flow (seen from its CED bus) restricted to [u, v]; the hull rows follow.
  void restrict(std::size_t j, double u, double v) {
    const double o = orientation(j);
    const int flow = flowColumn(control_.ced[j].line);
    // Two entries may share a line (symmetric): the flow column takes the last interval set,
    // which both entries derive from the same line interval.
    const double f_lo = o > 0 ? u : -v;
    const double f_hi = o > 0 ? v : -u;
    lp_.setColumnBounds(flow, f_lo, f_hi);
    const Residue& g = residues_[j];
    lp_.setColumnBounds(residueColumn(j), g.value(u) - kHullSlack * g.scale(), g.value(v) + kHullSlack * g.scale());
    const std::vector<HalfPlane> rows = hullRows(g, u, v);
    for (int k = 0; k < kHullRows; ++k) {
      const int row = hullRow(j, k);
      if (k < static_cast<int>(rows.size())) {
        const HalfPlane& h = rows[k];
        // r - slope * o * f  <=  offset  (or >=)
        lp_.modifyCoefficient(row, flow, -h.slope * o, true);
        lp_.setRowBounds(row, h.upper ? -COIN_DBL_MAX : h.offset, h.upper ? h.offset : COIN_DBL_MAX);
      } else {
        lp_.setRowBounds(row, -COIN_DBL_MAX, COIN_DBL_MAX);
      }
    }
  }

  // Every entry's flow fixed at `flows` (seen from its CED bus; entries on one line agree) and
  // its residue at g(flow): a point of the relaxation that satisfies the gain law exactly, if the
  // rest of the LP can balance it. restrict() undoes it.
  void fixOnLaw(const std::vector<double>& flows) {
    for (std::size_t j = 0; j < control_.ced.size(); ++j) {
      const double f = orientation(j) * flows[j];
      lp_.setColumnBounds(flowColumn(control_.ced[j].line), f, f);
      const double r = residues_[j].value(flows[j]);
      lp_.setColumnBounds(residueColumn(j), r, r);
    }
  }

  // P_G of `bus` as the objective, maximized (sense +1) or minimized.
  void setObjective(BusIndex bus, int sense) {
    for (int c = 0; c < lp_.numberColumns(); ++c) lp_.setObjectiveCoefficient(c, 0.0);
    const std::size_t b = bus.value();
    lp_.setObjectiveCoefficient(prefColumn(b), 1.0);
    const double r = network_.bus(bus).droop_gain;
    if (r > 0.0) lp_.setObjectiveCoefficient(dwColumn(), -1.0 / r);
    for (std::size_t j = 0; j < control_.ced.size(); ++j)
      if (control_.ced[j].bus == bus) lp_.setObjectiveCoefficient(residueColumn(j), -1.0);
    lp_.setOptimizationDirection(sense > 0 ? -1.0 : 1.0);  // CLP: 1 minimizes, -1 maximizes
  }

  enum class Outcome { Optimal, Infeasible, Failed };
  [[nodiscard]] Outcome solve() {
    lp_.dual();
    if (!lp_.isProvenOptimal() && !lp_.isProvenPrimalInfeasible()) {
      lp_.allSlackBasis(true);
      lp_.primal();
    }
    if (lp_.isProvenOptimal()) return Outcome::Optimal;
    return lp_.isProvenPrimalInfeasible() ? Outcome::Infeasible : Outcome::Failed;
  }
  // P_G of `bus` in the last solution: P_Ref - dw / R - its residues.
  [[nodiscard]] double dutyAt(BusIndex bus) const {
    const double* x = lp_.getColSolution();
    double pg = x[prefColumn(bus.value())];
    const double r = network_.bus(bus).droop_gain;
    if (r > 0.0) pg -= x[dwColumn()] / r;
    for (std::size_t j = 0; j < control_.ced.size(); ++j)
      if (control_.ced[j].bus == bus) pg -= x[residueColumn(j)];
    return pg + 0.0;
  }
  [[nodiscard]] std::string statusText() const {
    return "ClpSimplex stopped with status " + std::to_string(lp_.status()) +
           (lp_.isAbandoned() ? " (abandoned: numerical difficulties)" : "");
  }
  // Entry j's flow from its CED bus and its residue, in the last solution.
  [[nodiscard]] double entryFlow(std::size_t j) const {
    return orientation(j) * lp_.getColSolution()[flowColumn(control_.ced[j].line)];
  }
  [[nodiscard]] double entryResidue(std::size_t j) const { return lp_.getColSolution()[residueColumn(j)]; }
  [[nodiscard]] Injections point() const {
    const double* x = lp_.getColSolution();
    Injections p{std::vector<double>(nb_, 0.0), std::vector<double>(nb_, 0.0)};
    for (std::size_t b = 0; b < nb_; ++b) {
      if (network_.bus(BusIndex{b}).kind == BusKind::Infinite) continue;
      p.pref[b] = x[prefColumn(b)] + 0.0;
      p.pload[b] = x[ploadColumn(b)] + 0.0;
    }
    return p;
  }

 private:
  [[nodiscard]] int prefColumn(std::size_t b) const { return static_cast<int>(b); }
  [[nodiscard]] int ploadColumn(std::size_t b) const { return static_cast<int>(nb_ + b); }
  [[nodiscard]] int flowColumn(LineIndex l) const { return static_cast<int>(2 * nb_ + l.value()); }
  [[nodiscard]] int dwColumn() const { return static_cast<int>(2 * nb_ + nl_); }
  [[nodiscard]] int residueColumn(std::size_t j) const { return static_cast<int>(2 * nb_ + nl_ + 1 + j); }
  // Rows: KCL per bus (nb), the balance row, kHullRows per entry, one per symmetric pair.
  [[nodiscard]] int balanceRow() const { return static_cast<int>(nb_); }
  [[nodiscard]] int hullRow(std::size_t j, int k) const { return static_cast<int>(nb_ + 1 + kHullRows * j) + k; }
  [[nodiscard]] int mirrorRow(std::size_t p) const {
    return static_cast<int>(nb_ + 1 + kHullRows * control_.ced.size() + p);
  }

  void build() {
    const std::size_t ne = control_.ced.size();
    const int num_cols = static_cast<int>(2 * nb_ + nl_ + 1 + ne);
    const int num_rows = static_cast<int>(nb_ + 1 + kHullRows * ne + mirrors_.size());
    const bool grid = network_.infiniteBus().has_value();
    std::vector<double> col_lb(num_cols), col_ub(num_cols), row_lb(num_rows, 0.0), row_ub(num_rows, 0.0);
    // Column-major entries, appended column by column.
    std::vector<CoinBigIndex> starts;
    std::vector<int> rows;
    std::vector<double> values;
    const auto column = [&](int c, double lb, double ub, std::initializer_list<std::pair<int, double>> entries) {
      col_lb[c] = clpBound(lb);
      col_ub[c] = clpBound(ub);
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      for (const auto& [row, value] : entries) {
        rows.push_back(row);
        values.push_back(value);
      }
    };
    for (std::size_t b = 0; b < nb_; ++b) {  // P_Ref: +1 in its KCL row and in the balance row
      const Bus& bus = network_.bus(BusIndex{b});
      if (bus.kind == BusKind::Infinite) {
        column(prefColumn(b), -kInf, kInf, {{static_cast<int>(b), 1.0}});
      } else {
        column(prefColumn(b), bus.pg_min, bus.pg_max, {{static_cast<int>(b), 1.0}, {balanceRow(), 1.0}});
      }
    }
    for (std::size_t b = 0; b < nb_; ++b) {  // P0_L: -1 in both
      const Bus& bus = network_.bus(BusIndex{b});
      if (bus.kind == BusKind::Infinite) {
        column(ploadColumn(b), 0.0, 0.0, {});
      } else {
        column(ploadColumn(b), 0.0, bus.pl_max, {{static_cast<int>(b), -1.0}, {balanceRow(), -1.0}});
      }
    }
    // Which hull rows hold each line's flow: every entry on the line.
    std::vector<std::vector<std::size_t>> entries_of(nl_);
    for (std::size_t j = 0; j < ne; ++j) entries_of[control_.ced[j].line.value()].push_back(j);
    for (std::size_t l = 0; l < nl_; ++l) {  // flow: leaves `from`, enters `to`
      const Line& line = network_.line(LineIndex{l});
      const double limit = network_.capacity(LineIndex{l});  // the principal region, key lines too
      col_lb[flowColumn(LineIndex{l})] = -limit;
      col_ub[flowColumn(LineIndex{l})] = limit;
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      rows.push_back(static_cast<int>(line.from.value()));
      values.push_back(-1.0);
      rows.push_back(static_cast<int>(line.to.value()));
      values.push_back(1.0);
      for (const std::size_t j : entries_of[l])
        for (int k = 0; k < kHullRows; ++k) {
          rows.push_back(hullRow(j, k));
          values.push_back(0.0);  // set by restrict(); kept as a structural zero
        }
    }
    {  // dw: -D_k in every non-infinite bus's KCL row; fixed at 0 with an infinite bus
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      col_lb[dwColumn()] = grid ? 0.0 : -COIN_DBL_MAX;
      col_ub[dwColumn()] = grid ? 0.0 : COIN_DBL_MAX;
      for (std::size_t b = 0; b < nb_; ++b) {
        const Bus& bus = network_.bus(BusIndex{b});
        if (bus.kind == BusKind::Infinite) continue;
        rows.push_back(static_cast<int>(b));
        values.push_back(-damping(bus));
      }
    }
    for (std::size_t j = 0; j < ne; ++j) {  // residue: -1 in its bus's KCL row, +1 in its hull rows
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      rows.push_back(static_cast<int>(control_.ced[j].bus.value()));
      values.push_back(-1.0);
      for (int k = 0; k < kHullRows; ++k) {
        rows.push_back(hullRow(j, k));
        values.push_back(1.0);
      }
      for (std::size_t p = 0; p < mirrors_.size(); ++p)
        if (mirrors_[p].first == j || mirrors_[p].second == j) {
          rows.push_back(mirrorRow(p));
          values.push_back(1.0);
        }
      const double gmax = residues_[j].value(residues_[j].capacity);
      col_lb[residueColumn(j)] = -gmax;
      col_ub[residueColumn(j)] = gmax;
    }
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
    const double g = gridLimit(network_);
    row_lb[balanceRow()] = -g;
    row_ub[balanceRow()] = g;
    for (std::size_t j = 0; j < ne; ++j)
      for (int k = 0; k < kHullRows; ++k) {
        row_lb[hullRow(j, k)] = -COIN_DBL_MAX;
        row_ub[hullRow(j, k)] = COIN_DBL_MAX;
      }
    std::vector<int> lengths(num_cols);
    for (int c = 0; c < num_cols; ++c) lengths[c] = static_cast<int>(starts[c + 1] - starts[c]);
    const CoinPackedMatrix matrix(true, num_rows, num_cols, starts.back(), values.data(), rows.data(), starts.data(),
                                  lengths.data());
    const std::vector<double> objective(num_cols, 0.0);
    lp_.setLogLevel(0);
    lp_.loadProblem(matrix, col_lb.data(), col_ub.data(), objective.data(), row_lb.data(), row_ub.data());
    lp_.setPrimalTolerance(kLpTolerance);
    lp_.setDualTolerance(kLpTolerance);
  }

  const Network& network_;
  const ControlConfiguration& control_;
  std::size_t nb_, nl_;
  std::vector<Residue> residues_;
  std::vector<std::pair<std::size_t, std::size_t>> mirrors_;  // entries (k, m) of symmetric pairs
  ClpSimplex lp_;
};

// One node of the branch and bound: an interval of the flow (from its CED end) per entry, and
// the bound its parent's LP gave.
struct Node {
  std::vector<std::pair<double, double>> intervals;
  double parent_bound = kInf;
};
struct NodeOrder {
  bool operator()(const Node& a, const Node& b) const { return a.parent_bound < b.parent_bound; }
};

// Entries on one line share its flow: the same interval, mirrored for an entry at the other end.
std::pair<double, double> intervalFor(const DutyRelaxation& lp, std::size_t j, std::size_t owner,
                                      std::pair<double, double> owner_interval) {
  if (lp.orientation(j) == lp.orientation(owner)) return owner_interval;
  return {-owner_interval.second, -owner_interval.first};
}

struct ExtremeSearch {
  DutyExtreme extreme;
  DutyBoundsStatus status = DutyBoundsStatus::Ok;
  std::string message;
};

// max (sense +1) or min of P_G at `bus` by best-first branch and bound; values are in the
// direction of `sense` internally (maximization of sense * P_G).
ExtremeSearch searchExtreme(DutyRelaxation& lp, const ControlConfiguration& control, BusIndex bus, int sense,
                            const DutyBoundOptions& options) {
  const std::size_t ne = lp.numEntries();
  // The first entry of each line owns its interval; the others follow it.
  std::vector<std::size_t> owner(ne);
  for (std::size_t j = 0; j < ne; ++j) {
    owner[j] = j;
    for (std::size_t i = 0; i < j; ++i)
      if (control.ced[i].line == control.ced[j].line) {
        owner[j] = i;
        break;
      }
  }
  lp.setObjective(bus, sense);
  std::priority_queue<Node, std::vector<Node>, NodeOrder> open;
  Node root;
  for (std::size_t j = 0; j < ne; ++j) root.intervals.push_back({-lp.capacityOf(j), lp.capacityOf(j)});
  open.push(root);
  ExtremeSearch out;
  double incumbent = -kInf;  // best value of a point satisfying the gain law (sense-adjusted)
  double open_bound = -kInf;  // best bound among nodes left open when the search ends
  double closed_bound = -kInf;  // best bound among nodes closed within tolerance of the incumbent
  // Nodes close at half the tolerance, so that the bound they leave is proven at the tolerance.
  const auto gap_closed = [&](double bound) {
    return bound - incumbent <= 0.5 * options.tolerance * (1.0 + std::abs(bound));
  };
  while (!open.empty()) {
    Node node = open.top();
    if (incumbent > -kInf && gap_closed(node.parent_bound)) break;  // nothing open can do better
    open.pop();
    if (out.extreme.lps >= options.max_nodes) {
      open_bound = std::max(open_bound, node.parent_bound);
      continue;
    }
    if (options.stop.stopRequested()) {
      out.status = DutyBoundsStatus::Stopped;
      return out;
    }
    for (std::size_t j = 0; j < ne; ++j) {
      const auto [u, v] = intervalFor(lp, j, owner[j], node.intervals[owner[j]]);
      lp.restrict(j, u, v);
    }
    ++out.extreme.lps;
    const DutyRelaxation::Outcome outcome = lp.solve();
    if (outcome == DutyRelaxation::Outcome::Infeasible) continue;
    if (outcome == DutyRelaxation::Outcome::Failed) {
      out.status = DutyBoundsStatus::Failed;
      out.message = lp.statusText();
      return out;
    }
    const double value = sense * lp.dutyAt(bus);
    // The entry whose residue is farthest from the gain law decides the split.
    double worst = kLawTolerance;
    std::optional<std::size_t> split;
    for (std::size_t j = 0; j < ne; ++j) {
      const double off = std::abs(lp.entryResidue(j) - lp.residue(j).value(lp.entryFlow(j)));
      if (off > worst * lp.residue(j).scale()) {
        worst = off / lp.residue(j).scale();
        split = owner[j];
      }
    }
    if (!split) {  // the LP's point satisfies the gain law: the node's bound is attained
      if (value > incumbent) {
        incumbent = value;
        out.extreme.attained = sense * value;
        out.extreme.point = lp.point();
      }
      continue;
    }
    // A point on the law near this one: the key flows of the LP's point with their own residues,
    // the rest re-optimized. Its value is attained, so it closes the gap where the residue barely
    // moves the objective (every node would otherwise look alike).
    std::vector<double> flows(ne);
    for (std::size_t i = 0; i < ne; ++i) flows[i] = lp.entryFlow(owner[i]) * lp.orientation(owner[i]) * lp.orientation(i);
    lp.fixOnLaw(flows);
    ++out.extreme.lps;
    if (lp.solve() == DutyRelaxation::Outcome::Optimal) {
      const double on_law = sense * lp.dutyAt(bus);
      if (on_law > incumbent) {
        incumbent = on_law;
        out.extreme.attained = sense * on_law;
        out.extreme.point = lp.point();
      }
    }
    if (gap_closed(value)) {  // the node's bound is within tolerance of a point found
      closed_bound = std::max(closed_bound, value);
      continue;
    }
    const std::size_t j = *split;
    const auto [u, v] = node.intervals[j];
    const double p = lp.entryFlow(j);  // j owns the interval: the same orientation
    // A curvature change inside (0 or +-pmax) first, the one nearest the LP's flow; then the flow.
    std::optional<double> at;
    for (const double b : {0.0, lp.residue(j).pmax, -lp.residue(j).pmax})
      if (b > u && b < v && (!at || std::abs(b - p) < std::abs(*at - p))) at = b;
    if (!at) at = std::clamp(p, u + 0.1 * (v - u), v - 0.1 * (v - u));
    if (!(*at > u && *at < v)) at = 0.5 * (u + v);
    for (const auto& [lo, hi] : {std::pair{u, *at}, std::pair{*at, v}}) {
      Node child = node;
      child.intervals[j] = {lo, hi};
      child.parent_bound = value;
      open.push(std::move(child));
    }
  }
  while (!open.empty()) {
    open_bound = std::max(open_bound, open.top().parent_bound);
    open.pop();
  }
  if (incumbent == -kInf && open_bound == -kInf) {
    out.status = DutyBoundsStatus::Infeasible;
    out.message = "no balanced point of the range satisfies KCL with the key line limits";
    return out;
  }
  const double bound = std::max({incumbent, open_bound, closed_bound});
  out.extreme.bound = sense * bound + 0.0;
  out.extreme.proven = incumbent > -kInf && bound - incumbent <= options.tolerance * (1.0 + std::abs(bound));
  if (incumbent == -kInf) out.extreme.attained = out.extreme.bound;  // no point found within the budget
  return out;
}

}  // namespace

namespace {
// Excess beyond `limit` that is more than the bound's own tolerance.
double beyond(double excess, double limit) {
  return excess > std::max(kDutyBoundSlack, kDutyBoundTolerance * (1.0 + std::abs(limit))) ? excess : 0.0;
}
}  // namespace

double InverterDuty::supplyExcess(const Bus& bus) const { return beyond(supply.bound - bus.pg_max, bus.pg_max); }
double InverterDuty::sinkExcess(const Bus& bus) const { return beyond(bus.pg_min - sink.bound, bus.pg_min); }

const InverterDuty* DutyBounds::find(BusIndex bus) const {
  for (const InverterDuty& d : inverters)
    if (d.bus == bus) return &d;
  return nullptr;
}

double gainResidue(const CedControl& ced, double pmax, double flow) {
  return (boundedGain(std::abs(flow), pmax, ced.gamma_max, ced.epsilon) - 1.0) * flow;
}

// Lemma 6.2's assumption, eqs. (4) and (137)-(139) at a steady state, over the range
DutyBounds boundInverterDuties(const Network& network, const ControlConfiguration& control,
                               const DutyBoundOptions& options) {
  DutyBounds out;
  DutyRelaxation lp(network, control);
  DutyBoundOptions effective = options;
  const bool meshed = network.numLines() >= network.numBuses();
  if (meshed) effective.max_nodes = std::min(options.max_nodes, options.max_nodes_meshed);
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const BusIndex bus{b};
    if (network.bus(bus).kind != BusKind::Inverter) continue;
    if (!options.buses.empty() && std::find(options.buses.begin(), options.buses.end(), bus) == options.buses.end())
      continue;
    InverterDuty duty;
    duty.bus = bus;
    for (const CedControl& c : control.ced)
      if (c.bus == bus) duty.ced_line = c.line;
    for (const int sense : {+1, -1}) {
      ExtremeSearch search = searchExtreme(lp, control, bus, sense, effective);
      if (search.status != DutyBoundsStatus::Ok) {
        out.status = search.status;
        out.message = std::move(search.message);
        return out;
      }
      // On a meshed network the attaining point is one of the relaxation, whose loop flows need
      // not obey the angle law: not a steady state, so nothing is proven attained.
      if (meshed) search.extreme.proven = false;
      (sense > 0 ? duty.supply : duty.sink) = std::move(search.extreme);
    }
    out.inverters.push_back(std::move(duty));
  }
  return out;
}

}  // namespace cedplan
