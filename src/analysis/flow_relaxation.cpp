#include "cedplan/analysis/flow_relaxation.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <cmath>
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

const char* toString(LpStatus status) {
  switch (status) {
    case LpStatus::Optimal: return "optimal";
    case LpStatus::Unbounded: return "unbounded";
    case LpStatus::Infeasible: return "infeasible";
    case LpStatus::Failed: return "failed";
  }
  return "?";
}

// Columns: one net injection s_b = P_G - P_L per bus, then one flow f_l per line.
// Rows: s_b - sum_{l out of b} f_l + sum_{l into b} f_l = 0 (Kirchhoff's current law).
struct FlowRelaxation::Model {
  ClpSimplex simplex;
  int first_flow = 0;
  int last_objective = -1;
};

FlowRelaxation::FlowRelaxation(const Network& network, const KeyLineSet& key, FlowRelaxationOptions options)
    : network_(network), model_(std::make_unique<Model>()) {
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
  CoinPackedMatrix matrix(true, 0, 0);  // column ordered
  matrix.setDimensions(num_buses, 0);
  for (int b = 0; b < num_buses; ++b) {
    const int row = b;
    const double one = 1.0;
    matrix.appendCol(1, &row, &one);
  }
  for (int l = 0; l < num_lines; ++l) {
    const LineIndex line{static_cast<std::size_t>(l)};
    const Line& ln = network.line(line);
    const int rows[2] = {static_cast<int>(ln.from.value()), static_cast<int>(ln.to.value())};
    const double values[2] = {-1.0, 1.0};
    matrix.appendCol(2, rows, values);
    double limit = options.capacity_rows ? options.capacity_scale * network.capacity(line) : kInf;
    if (key.contains(line)) limit = std::min(limit, ln.pmax);
    col_lb[num_buses + l] = clpBound(-limit);
    col_ub[num_buses + l] = clpBound(limit);
  }
  const std::vector<double> row_bound(num_buses, 0.0);
  model_->simplex.setLogLevel(0);
  model_->simplex.loadProblem(matrix, col_lb.data(), col_ub.data(), objective.data(), row_bound.data(),
                              row_bound.data());
  model_->first_flow = num_buses;
}

FlowRelaxation::~FlowRelaxation() = default;

FlowExtreme FlowRelaxation::extremeFlow(LineIndex line, int sense) {
  ClpSimplex& lp = model_->simplex;
  const int column = model_->first_flow + static_cast<int>(line.value());
  if (model_->last_objective >= 0) lp.setObjectiveCoefficient(model_->last_objective, 0.0);
  lp.setObjectiveCoefficient(column, 1.0);
  model_->last_objective = column;
  lp.setOptimizationDirection(sense > 0 ? -1.0 : 1.0);  // CLP: 1 minimizes, -1 maximizes
  lp.primal();  // warm start from the previous basis

  FlowExtreme out;
  if (lp.isProvenOptimal()) {
    out.status = LpStatus::Optimal;
    out.value = lp.getColSolution()[column];
  } else if (lp.isProvenDualInfeasible()) {
    out.status = LpStatus::Unbounded;
    out.value = sense > 0 ? kInf : -kInf;
    out.message = "the flow of line " + network_.line(line).id + " is unbounded over the range";
    return out;
  } else if (lp.isProvenPrimalInfeasible()) {
    out.status = LpStatus::Infeasible;
    out.message = "no balanced operating point exists in the range (ClpSimplex::primal: primal infeasible)";
    return out;
  } else {
    out.status = LpStatus::Failed;
    out.message = "ClpSimplex::primal stopped with status " + std::to_string(lp.status()) +
                  (lp.isAbandoned() ? " (abandoned: numerical difficulties)" : "");
    return out;
  }
  const double* x = lp.getColSolution();
  const std::size_t n = network_.numBuses();
  out.point.pref.assign(n, 0.0);
  out.point.pload.assign(n, 0.0);
  for (std::size_t b = 0; b < n; ++b) {
    const auto [pg, pl] = splitInjection(network_.bus(BusIndex{b}), x[b]);
    out.point.pref[b] = pg;
    out.point.pload[b] = pl;
  }
  out.flows.assign(x + model_->first_flow, x + model_->first_flow + network_.numLines());
  return out;
}

}  // namespace cedplan
