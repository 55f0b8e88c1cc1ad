#include "cedplan/analysis/flow_relaxation.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "analysis/cycle_lines.hpp"
#include "analysis/sine_hull.hpp"

namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double clpBound(double x) {
  if (x == kInf) return COIN_DBL_MAX;
  if (x == -kInf) return -COIN_DBL_MAX;
  return x;
}

// Split a net injection s = P_G - P_L into a point of the box (P_G in [a, b], P_L in [0, c]).
std::pair<double, double> splitInjection(const Bus& bus, double s) {
  if (bus.kind == BusKind::Infinite) return {s, 0.0};
  const double pg = std::clamp(s, bus.pg_min, bus.pg_max);
  return {pg, std::max(0.0, pg - s)};
}

}  // namespace

// Columns: one net injection s_b = P_G - P_L per bus, then one flow f_l per line.
// Rows: s_b - sum_{l out of b} f_l + sum_{l into b} f_l = 0 (Kirchhoff's current law).
// With the angle law, then one angle δ_b per bus and one θ_e per line on a cycle; rows
// θ_e − δ_from + δ_to = 0 and, per such line, kSineHullSlopes ranged slab rows
// C lo_k ≤ f_e − C a_k θ_e ≤ C hi_k over the line's domain (sine_hull.hpp).
struct FlowRelaxation::Model {
  ClpSimplex simplex;
  int first_flow = 0;
  int first_angle = 0;                 // δ columns (angle law)
  std::vector<int> theta_column;       // per line: its θ column, -1 without an angle row
  std::vector<int> first_cut_row;      // per line: its first cut row, -1 without an angle row
  std::vector<double> flow_limit;      // per line: min(capacity row, key pmax), +inf if none
  std::vector<AngleDomain> domain;     // per line (angle law)
  std::vector<detail::SineHullSlabs> slabs;  // per line: the slabs applied now
  std::vector<int> objective_columns;  // columns with a nonzero objective coefficient now
  std::vector<double> accumulated;     // per column, scratch for optimize()
  std::vector<int> touched;            // scratch: columns of the new objective
  std::vector<std::uint8_t> is_touched;
};

namespace {
// CLP's default feasibility and optimality tolerances are 1e-7; bounds are compared with
// pmax at kSatisficingTolerance (1e-9), so the LP must be solved more tightly than that.
constexpr double kLpTolerance = 1e-10;
// ClpSimplex::primal startFinishOptions: keep work areas and factorization between solves
// (1), reuse the old factorization (2).
constexpr int kKeepFactorization = 1 | 2;
}  // namespace

FlowRelaxation::FlowRelaxation(const Network& network, const KeyLineSet& key, FlowRelaxationOptions options)
    : network_(network), options_(options), model_(std::make_unique<Model>()) {
  const int num_buses = static_cast<int>(network.numBuses());
  const int num_lines = static_cast<int>(network.numLines());
  const int num_cols = num_buses + num_lines;
  std::vector<double> col_lb(num_cols), col_ub(num_cols), objective(num_cols, 0.0);
  for (int b = 0; b < num_buses; ++b) {
    const Bus& bus = network.bus(BusIndex{static_cast<std::size_t>(b)});
    col_lb[b] = clpBound(bus.pg_min - bus.pl_max);
    col_ub[b] = clpBound(bus.pg_max);
    if (bus.kind == BusKind::Infinite && options.grid_limit) {
      col_lb[b] = -*options.grid_limit;
      col_ub[b] = *options.grid_limit;
    }
  }
  // Column-ordered arrays built in one pass (appending columns one by one to a CoinPackedMatrix
  // reallocates it each time: quadratic, minutes at 20,000 lines).
  Model& m = *model_;
  const std::vector<bool> on_cycle = options.angle_law ? detail::linesOnCycles(network) : std::vector<bool>(num_lines, false);
  m.theta_column.assign(num_lines, -1);
  m.first_cut_row.assign(num_lines, -1);
  const int cuts = static_cast<int>(detail::kSineHullSlopes);
  int num_cyclic = 0;
  for (int l = 0; l < num_lines; ++l) num_cyclic += on_cycle[l] ? 1 : 0;
  const int num_angle_cols = options.angle_law ? num_buses + num_cyclic : 0;
  const int total_cols = num_cols + num_angle_cols;
  const int num_rows = num_buses + num_cyclic * (1 + cuts);
  std::vector<int> angle_row(num_lines, -1);
  for (int l = 0, j = 0; l < num_lines; ++l) {
    if (!on_cycle[l]) continue;
    angle_row[l] = num_buses + j;
    m.first_cut_row[l] = num_buses + num_cyclic + j * cuts;
    m.theta_column[l] = num_cols + num_buses + j;
    ++j;
  }
  col_lb.resize(total_cols, -COIN_DBL_MAX);
  col_ub.resize(total_cols, COIN_DBL_MAX);
  objective.resize(total_cols, 0.0);
  if (options.angle_law && num_buses > 0) col_lb[num_cols] = col_ub[num_cols] = 0.0;  // δ of bus 0: the reference
  std::vector<CoinBigIndex> starts;
  std::vector<int> rows;
  std::vector<double> values;
  starts.reserve(total_cols + 1);
  rows.reserve(num_buses + 2 * num_lines + num_cyclic * (3 + 2 * cuts));
  values.reserve(rows.capacity());
  const auto entry = [&](int row, double value) {
    rows.push_back(row);
    values.push_back(value);
  };
  for (int b = 0; b < num_buses; ++b) {  // injection columns: +1 in their bus's KCL row
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
    entry(b, 1.0);
  }
  for (int l = 0; l < num_lines; ++l) {  // flow columns: leave `from`, enter `to`; +1 in the cuts
    const Line& ln = network.line(LineIndex{static_cast<std::size_t>(l)});
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
    entry(static_cast<int>(ln.from.value()), -1.0);
    entry(static_cast<int>(ln.to.value()), 1.0);
    for (int k = 0; m.first_cut_row[l] >= 0 && k < cuts; ++k) entry(m.first_cut_row[l] + k, 1.0);
  }
  if (options.angle_law) {
    for (int b = 0; b < num_buses; ++b) {  // δ columns: -1 in the rows of lines leaving b, +1 entering
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      for (const Incidence& inc : network.incident(BusIndex{static_cast<std::size_t>(b)})) {
        const int l = static_cast<int>(inc.line.value());
        if (angle_row[l] >= 0) entry(angle_row[l], network.line(inc.line).from.value() == static_cast<std::size_t>(b) ? -1.0 : 1.0);
      }
    }
    for (int l = 0; l < num_lines; ++l) {  // θ columns: +1 in the angle row, -C a_k in the slabs
      if (angle_row[l] < 0) continue;
      const double c = network.capacity(LineIndex{static_cast<std::size_t>(l)});
      starts.push_back(static_cast<CoinBigIndex>(rows.size()));
      entry(angle_row[l], 1.0);
      for (int k = 0; k < cuts; ++k) entry(m.first_cut_row[l] + k, -c * detail::sineHullSlope(static_cast<std::size_t>(k)));
    }
  }
  starts.push_back(static_cast<CoinBigIndex>(rows.size()));
  std::vector<int> lengths(total_cols);
  for (int c = 0; c < total_cols; ++c) lengths[c] = static_cast<int>(starts[c + 1] - starts[c]);
  const CoinPackedMatrix matrix(true, num_rows, total_cols, starts.back(), values.data(), rows.data(), starts.data(),
                                lengths.data());
  std::vector<double> row_lb(num_rows, 0.0), row_ub(num_rows, 0.0);
  for (int r = num_buses + num_cyclic; r < num_rows; ++r) {  // cuts: off until a domain says otherwise
    row_lb[r] = -COIN_DBL_MAX;
    row_ub[r] = COIN_DBL_MAX;
  }
  ClpSimplex& lp = m.simplex;
  lp.setLogLevel(0);
  lp.loadProblem(matrix, col_lb.data(), col_ub.data(), objective.data(), row_lb.data(), row_ub.data());
  lp.setPrimalTolerance(kLpTolerance);
  lp.setDualTolerance(kLpTolerance);
  // No scaling: without the angle law every entry is +-1. With it the cut rows carry C cos t, but
  // a scaled model kept between solves (startFinishOptions) solved with stale scaled bounds after
  // setRowBounds/setColumnBounds: measured, bounds that cut off real equilibria. Unscaled it is exact.
  lp.scaling(0);
  m.first_angle = num_cols;
  m.flow_limit.assign(num_lines, kInf);
  m.domain.assign(num_lines, AngleDomain{});
  if (options.angle_law && !options.angle_domains.empty()) m.domain = options.angle_domains;
  m.domain.resize(num_lines);
  m.slabs.resize(num_lines);
  for (int l = 0; l < num_lines; ++l) applyCuts(static_cast<std::size_t>(l));
  model_->first_flow = num_buses;
  model_->accumulated.assign(total_cols, 0.0);
  model_->is_touched.assign(total_cols, 0);
  setKeyLines(key);
}

FlowRelaxation::~FlowRelaxation() = default;

void FlowRelaxation::setKeyLines(const KeyLineSet& key) {
  for (std::size_t l = 0; l < network_.numLines(); ++l) {
    const LineIndex line{l};
    double limit = options_.capacity_rows ? options_.capacity_scale * network_.capacity(line) : kInf;
    if (key.contains(line)) limit = std::min(limit, network_.line(line).pmax);
    model_->flow_limit[l] = limit;
    applyFlowBounds(l);
  }
}

void FlowRelaxation::narrowFlowLimit(LineIndex line, double limit) {
  double& current = model_->flow_limit[line.value()];
  if (limit >= current) return;
  current = limit;
  applyFlowBounds(line.value());
}

// |f| <= the line's limit and, with an angle row, C sin of the domain's ends (sin is monotone
// on the cohesive region, so the domain bounds the flow too).
void FlowRelaxation::applyFlowBounds(std::size_t line) {
  Model& m = *model_;
  double lower = -m.flow_limit[line], upper = m.flow_limit[line];
  if (m.theta_column[line] >= 0) {
    const double c = network_.capacity(LineIndex{line});
    lower = std::max(lower, c * std::sin(m.domain[line].lower));
    upper = std::min(upper, c * std::sin(m.domain[line].upper));
  }
  m.simplex.setColumnBounds(m.first_flow + static_cast<int>(line), clpBound(lower), clpBound(upper));
}

// The θ column's bounds and the line's slabs over its domain.
void FlowRelaxation::applyCuts(std::size_t line) {
  Model& m = *model_;
  if (m.theta_column[line] < 0) return;
  const AngleDomain d = m.domain[line];
  m.simplex.setColumnBounds(m.theta_column[line], d.lower, d.upper);
  const detail::SineHullSlabs& slabs = m.slabs[line] = detail::sineHullSlabs(d.lower, d.upper);
  const double c = network_.capacity(LineIndex{line});
  for (std::size_t k = 0; k < detail::kSineHullSlopes; ++k)
    m.simplex.setRowBounds(m.first_cut_row[line] + static_cast<int>(k), c * slabs[k].lower, c * slabs[k].upper);
}

void FlowRelaxation::setAngleDomain(LineIndex line, AngleDomain domain) {
  if (!options_.angle_law) return;
  model_->domain[line.value()] = domain;
  applyCuts(line.value());
  applyFlowBounds(line.value());
}

AngleDomain FlowRelaxation::angleDomain(LineIndex line) const { return model_->domain[line.value()]; }

std::vector<double> FlowRelaxation::angleLawState() const {
  const Model& m = *model_;
  const double* x = m.simplex.getColSolution();
  std::vector<double> state;
  for (std::size_t l = 0; l < network_.numLines(); ++l) {
    if (m.theta_column[l] < 0) continue;
    state.push_back(x[m.theta_column[l]]);
    state.push_back(x[m.first_flow + static_cast<int>(l)]);
  }
  return state;
}

bool FlowRelaxation::admits(std::span<const double> state, double tolerance) const {
  const Model& m = *model_;
  const double* col_lb = m.simplex.getColLower();
  const double* col_ub = m.simplex.getColUpper();
  std::size_t i = 0;
  for (std::size_t l = 0; l < network_.numLines(); ++l) {
    if (m.theta_column[l] < 0) continue;
    if (i + 1 >= state.size()) return false;
    const double theta = state[i], f = state[i + 1];
    i += 2;
    const double c = network_.capacity(LineIndex{l});
    const int fc = m.first_flow + static_cast<int>(l);
    if (theta < col_lb[m.theta_column[l]] - tolerance || theta > col_ub[m.theta_column[l]] + tolerance) return false;
    if (f < col_lb[fc] - tolerance * c || f > col_ub[fc] + tolerance * c) return false;
    for (std::size_t k = 0; k < detail::kSineHullSlopes; ++k) {
      const double row = f - c * detail::sineHullSlope(k) * theta;
      if (row > c * (m.slabs[l][k].upper + tolerance) || row < c * (m.slabs[l][k].lower - tolerance)) return false;
    }
  }
  return i == state.size();
}

bool FlowRelaxation::hasAngleRow(LineIndex line) const { return model_->theta_column[line.value()] >= 0; }

RelaxationOptimum FlowRelaxation::optimize(std::span<const RelaxationTerm> objective, int sense) {
  return solve(objective, sense, nullptr, WarmStart::Dual);
}

RelaxationOptimum FlowRelaxation::optimizeFrom(std::span<const RelaxationTerm> objective, int sense,
                                               std::vector<unsigned char>& basis, WarmStart start) {
  return solve(objective, sense, &basis, start);
}

RelaxationOptimum FlowRelaxation::solve(std::span<const RelaxationTerm> objective, int sense,
                                        std::vector<unsigned char>* basis, WarmStart start) {
  ClpSimplex& lp = model_->simplex;
  Model& m = *model_;
  for (const int c : m.objective_columns) lp.setObjectiveCoefficient(c, 0.0);
  m.objective_columns.clear();
  for (const RelaxationTerm& t : objective) {
    const int c = t.column == RelaxationTerm::Column::Injection ? static_cast<int>(t.index)
                                                                 : m.first_flow + static_cast<int>(t.index);
    if (!m.is_touched[c]) {
      m.is_touched[c] = 1;
      m.touched.push_back(c);
    }
    m.accumulated[c] += t.coefficient;
  }
  for (const int c : m.touched) {
    if (m.accumulated[c] != 0.0) {
      lp.setObjectiveCoefficient(c, m.accumulated[c]);
      m.objective_columns.push_back(c);
    }
  }
  lp.setOptimizationDirection(sense > 0 ? -1.0 : 1.0);  // CLP: 1 minimizes, -1 maximizes
  const auto proven = [&] { return lp.isProvenOptimal() || lp.isProvenDualInfeasible() || lp.isProvenPrimalInfeasible(); };
  const std::size_t status_size = static_cast<std::size_t>(lp.numberRows() + lp.numberColumns());
  if (basis && basis->size() == status_size && lp.statusArray()) {
    // Dual: the basis this objective ended on last time; with only bounds tightened since, it is
    // still dual feasible, so the dual simplex needs few pivots. Primal: a basis of another
    // objective, primal feasible up to the bounds tightened since.
    std::copy(basis->begin(), basis->end(), lp.statusArray());
    if (start == WarmStart::Dual)
      lp.dual(0, 1);
    else
      lp.primal(0, 1);
  } else {
    lp.primal(0, kKeepFactorization);  // warm start from the previous basis
  }
  if (!proven()) {
    // Numerical trouble (seen on infeasible ranges with free flow columns): from scratch, with
    // the dual simplex, which proves primal infeasibility directly, then the primal again.
    lp.allSlackBasis(true);
    lp.dual();
    if (!proven()) {
      lp.allSlackBasis(true);
      lp.primal();
    }
  }
  if (basis && lp.statusArray()) basis->assign(lp.statusArray(), lp.statusArray() + status_size);

  RelaxationOptimum out;
  if (lp.isProvenOptimal()) {
    out.status = LpStatus::Optimal;
    const double* x = lp.getColSolution();
    for (const int c : m.objective_columns) out.value += m.accumulated[c] * x[c];
  } else if (lp.isProvenDualInfeasible()) {
    out.status = LpStatus::Unbounded;
    out.value = sense > 0 ? kInf : -kInf;
    out.message = "the objective is unbounded over the range";
  } else if (lp.isProvenPrimalInfeasible()) {
    out.status = LpStatus::Infeasible;
    out.message = "no balanced operating point exists in the range (ClpSimplex::primal: primal infeasible)";
  } else {
    out.status = LpStatus::Failed;
    out.message = "ClpSimplex::primal stopped with status " + std::to_string(lp.status()) +
                  (lp.isAbandoned() ? " (abandoned: numerical difficulties)" : "");
  }
  for (const int c : m.touched) {
    m.accumulated[c] = 0.0;
    m.is_touched[c] = 0;
  }
  m.touched.clear();
  return out;
}

std::span<const double> FlowRelaxation::flows() const {
  const double* x = model_->simplex.getColSolution();
  return {x + model_->first_flow, network_.numLines()};
}

std::span<const double> FlowRelaxation::injections() const {
  return {model_->simplex.getColSolution(), network_.numBuses()};
}

FlowExtreme FlowRelaxation::extremeFlow(LineIndex line, int sense) {
  const RelaxationTerm term{RelaxationTerm::Column::Flow, line.value(), 1.0};
  const RelaxationOptimum optimum = optimize(std::span<const RelaxationTerm>(&term, 1), sense);
  FlowExtreme out;
  out.status = optimum.status;
  out.value = optimum.value;
  out.message = optimum.message;
  if (optimum.status == LpStatus::Unbounded)
    out.message = "the flow of line " + network_.line(line).id + " is unbounded over the range";
  if (optimum.status != LpStatus::Optimal) return out;
  out.value = flows()[line.value()];
  const std::span<const double> s = injections();
  const std::size_t n = network_.numBuses();
  out.point.pref.assign(n, 0.0);
  out.point.pload.assign(n, 0.0);
  for (std::size_t b = 0; b < n; ++b) {
    const auto [pg, pl] = splitInjection(network_.bus(BusIndex{b}), s[b]);
    out.point.pref[b] = pg;
    out.point.pload[b] = pl;
  }
  const std::span<const double> f = flows();
  out.flows.assign(f.begin(), f.end());
  return out;
}

}  // namespace cedplan
