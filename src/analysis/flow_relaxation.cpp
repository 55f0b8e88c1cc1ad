#include "cedplan/analysis/flow_relaxation.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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
struct FlowRelaxation::Model {
  ClpSimplex simplex;
  int first_flow = 0;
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
  std::vector<CoinBigIndex> starts;
  std::vector<int> rows;
  std::vector<double> values;
  starts.reserve(num_cols + 1);
  rows.reserve(num_buses + 2 * num_lines);
  values.reserve(num_buses + 2 * num_lines);
  for (int b = 0; b < num_buses; ++b) {  // injection columns: +1 in their bus's KCL row
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
    rows.push_back(b);
    values.push_back(1.0);
  }
  for (int l = 0; l < num_lines; ++l) {  // flow columns: leave `from`, enter `to`
    const Line& ln = network.line(LineIndex{static_cast<std::size_t>(l)});
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
    rows.push_back(static_cast<int>(ln.from.value()));
    values.push_back(-1.0);
    rows.push_back(static_cast<int>(ln.to.value()));
    values.push_back(1.0);
  }
  starts.push_back(static_cast<CoinBigIndex>(rows.size()));
  std::vector<int> lengths(num_cols);
  for (int c = 0; c < num_cols; ++c) lengths[c] = static_cast<int>(starts[c + 1] - starts[c]);
  const CoinPackedMatrix matrix(true, num_buses, num_cols, starts.back(), values.data(), rows.data(), starts.data(),
                                lengths.data());
  const std::vector<double> row_bound(num_buses, 0.0);
  ClpSimplex& lp = model_->simplex;
  lp.setLogLevel(0);
  lp.loadProblem(matrix, col_lb.data(), col_ub.data(), objective.data(), row_bound.data(), row_bound.data());
  lp.setPrimalTolerance(kLpTolerance);
  lp.setDualTolerance(kLpTolerance);
  lp.scaling(0);  // every matrix entry is +-1: nothing to scale, and no rescaling per solve
  model_->first_flow = num_buses;
  model_->accumulated.assign(num_cols, 0.0);
  model_->is_touched.assign(num_cols, 0);
  setKeyLines(key);
}

FlowRelaxation::~FlowRelaxation() = default;

void FlowRelaxation::setKeyLines(const KeyLineSet& key) {
  ClpSimplex& lp = model_->simplex;
  for (std::size_t l = 0; l < network_.numLines(); ++l) {
    const LineIndex line{l};
    double limit = options_.capacity_rows ? options_.capacity_scale * network_.capacity(line) : kInf;
    if (key.contains(line)) limit = std::min(limit, network_.line(line).pmax);
    lp.setColumnBounds(model_->first_flow + static_cast<int>(l), clpBound(-limit), clpBound(limit));
  }
}

RelaxationOptimum FlowRelaxation::optimize(std::span<const RelaxationTerm> objective, int sense) {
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
  lp.primal(0, kKeepFactorization);  // warm start from the previous basis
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
