#include "run_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "cedplan/simulation/tolerances.hpp"

namespace cedplan::detail {

namespace tol = simulation_tolerance;

RunMonitor::RunMonitor(const DroopDynamics& dynamics, const ControlConfiguration& control, double duration,
                       std::size_t max_samples)
    : dynamics_(dynamics),
      control_(control),
      has_infinite_bus_(dynamics.network().infiniteBus().has_value()),
      lines_(dynamics.network().numLines()),
      pg_min_(control.ced.size(), std::numeric_limits<double>::infinity()),
      pg_max_(control.ced.size(), -std::numeric_limits<double>::infinity()),
      duration_(duration),
      horizon_(duration),
      max_samples_(max_samples),
      scratch_y_(dynamics.numStates()),
      scratch_rate_(dynamics.numStates()),
      step_rate_(dynamics.numStates()) {
  for (std::size_t s = 0; s < dynamics.numStates(); ++s) total_damping_ += dynamics.dampingOf(s);
  for (std::size_t l = 0; l < lines_.size(); ++l) lines_[l].lossy = dynamics.network().lines()[l].conductance != 0.0;
  if (max_samples_ >= 2) sample_interval_ = duration / static_cast<double>(max_samples_ - 1);
  for (std::size_t b = 0; b < dynamics.network().numBuses(); ++b)
    if (dynamics.network().bus(BusIndex{b}).kind == BusKind::Inverter) series_.inverters.push_back(BusIndex{b});
}

double StepPolynomial::component(std::size_t s, double t) const {
  if (s == DroopDynamics::kNoState) return 0.0;
  const double dt = t - t_end;
  double value = coefficients[order * size + s];
  for (std::size_t k = order; k-- > 0;) value = value * dt + coefficients[k * size + s];
  return value;
}

void StepPolynomial::state(double t, std::span<double> y) const {
  const double dt = t - t_end;
  const std::span<const double> c(coefficients);
  std::copy_n(c.begin() + static_cast<std::ptrdiff_t>(order * size), size, y.begin());
  for (std::size_t k = order; k-- > 0;)
    for (std::size_t s = 0; s < size; ++s) y[s] = y[s] * dt + c[k * size + s];
}

double RunMonitor::spread(std::span<const double> rate) const {
  double lo = has_infinite_bus_ ? 0.0 : std::numeric_limits<double>::infinity();
  double hi = has_infinite_bus_ ? 0.0 : -std::numeric_limits<double>::infinity();
  for (const double w : rate) {
    lo = std::min(lo, w);
    hi = std::max(hi, w);
  }
  return rate.empty() && !has_infinite_bus_ ? 0.0 : hi - lo;
}

// Lemma 3.1, eq. (14): the centre-of-mass frequency the inputs in force imply.
double RunMonitor::predictedCom() const {
  if (has_infinite_bus_) return 0.0;
  double imbalance = 0.0;
  for (std::size_t s = 0; s < dynamics_.numStates(); ++s) {
    const std::size_t b = dynamics_.busOf(s).value();
    imbalance += dynamics_.inputs().pref[b] - dynamics_.inputs().pload[b];
  }
  return imbalance / total_damping_;
}

double RunMonitor::simulatedCom(std::span<const double> rate) const {
  double weighted = 0.0;
  for (std::size_t s = 0; s < rate.size(); ++s) weighted += dynamics_.dampingOf(s) * rate[s];
  return total_damping_ > 0.0 ? weighted / total_damping_ : 0.0;
}

void RunMonitor::beginSegment(double t, std::span<const double> y) {
  for (LineWatch& w : lines_) {  // d/dt jumps with the inputs
    w.judged.trend_valid = false;
    w.from.trend_valid = false;
    w.to.trend_valid = false;
  }
  std::vector<double>& rate = step_rate_;
  dynamics_.derivative(y, rate);
  if (t == 0.0 && max_samples_ >= 2 && next_sample_ == 0) {
    sample(0.0, y);
    next_sample_ = 1;
  }
  observe(t, y, rate, true);
}

namespace {

// Keeps the even rows among the first `grid_rows` of every block of `s`, and every row after them.
void thinSeries(TimeSeries& s, std::size_t grid_rows) {
  const std::size_t rows = s.time.size();
  const auto thin = [&](std::vector<double>& block) {
    if (rows == 0) return;
    const std::size_t width = block.size() / rows;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < rows; ++i) {
      if (i < grid_rows && i % 2 != 0) continue;
      std::copy_n(block.begin() + static_cast<std::ptrdiff_t>(i * width), width,
                  block.begin() + static_cast<std::ptrdiff_t>(kept * width));
      ++kept;
    }
    block.resize(kept * width);
  };
  thin(s.delta_omega);
  thin(s.flow);
  thin(s.flow_to);
  thin(s.pg);
  thin(s.gamma);
  thin(s.time);
}

}  // namespace

void RunMonitor::extendTo(double horizon) { horizon_ = std::max(horizon_, horizon); }

const StepPolynomial& RunMonitor::stepPolynomial() {
  if (!polynomial_ready_) {
    (*polynomial_source_)(polynomial_);
    polynomial_ready_ = true;
  }
  return polynomial_;
}

void RunMonitor::step(double t, std::span<const double> y, const StepPolynomialSource& polynomial) {
  polynomial_source_ = &polynomial;
  polynomial_ready_ = false;
  // Samples inside (previous point, t], taken from the interpolant. Within the duration the last
  // one is at the duration itself; past it (an extension) the budget is kept by thinning.
  while (max_samples_ >= 2) {
    if (next_sample_ >= max_samples_) {
      if (!(horizon_ > duration_)) break;
      thinSeries(series_, series_.time.size());
      sample_interval_ *= 2.0;
      next_sample_ = series_.time.size();
    }
    // The grid point at the duration is the duration exactly (k x interval may round off it).
    const double grid = static_cast<double>(next_sample_) * sample_interval_;
    const double ts = std::abs(grid - duration_) <= 1e-12 * duration_ ? duration_ : grid;
    if (ts > t * (1.0 + 1e-14)) break;
    stepPolynomial().state(std::min(ts, t), scratch_y_);
    sample(ts, scratch_y_);
    ++next_sample_;
  }
  std::vector<double>& rate = step_rate_;
  dynamics_.derivative(y, rate);
  observe(t, y, rate, false);
}

namespace {

// The value of a measure from a line's two ends.
double measured(RunMonitor::Measure measure, LimitAt limit_at, const LineFlow& f) {
  switch (measure) {
    case RunMonitor::Measure::From: return std::abs(f.from_end);
    case RunMonitor::Measure::To: return std::abs(f.to_end);
    case RunMonitor::Measure::Judged: break;
  }
  return judgedFlow(limit_at, std::abs(f.from_end), std::abs(f.to_end));
}

// d measure / d theta: the slope of the end that gives the measure, signed by its flow.
double measuredSlope(RunMonitor::Measure measure, LimitAt limit_at, const LineFlow& f, const LineFlow& slope) {
  bool from = measure == RunMonitor::Measure::From;
  if (measure == RunMonitor::Measure::Judged)
    from = limit_at == LimitAt::From || (limit_at == LimitAt::Both && std::abs(f.from_end) >= std::abs(f.to_end));
  const double p = from ? f.from_end : f.to_end;
  return (p >= 0.0 ? 1.0 : -1.0) * (from ? slope.from_end : slope.to_end);
}

}  // namespace

void RunMonitor::refinePeak(std::size_t line, Measure measure, PeakWatch& watch, double t0, double t1) {
  // Golden-section search for the maximum of the measure on [t0, t1], where its slope changes sign,
  // on the step's polynomial of the line angle alone (the difference of its two end states).
  const StepPolynomial& poly = stepPolynomial();
  const Line& ends = dynamics_.network().line(LineIndex{line});
  const std::size_t sf = dynamics_.stateOf(ends.from);
  const std::size_t st = dynamics_.stateOf(ends.to);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = t0, b = t1;
  const auto value = [&](double t) {
    return measured(measure, ends.limit_at,
                    dynamics_.flowAt(LineIndex{line}, poly.component(sf, t) - poly.component(st, t)));
  };
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = value(c), fd = value(d);
  for (int i = 0; i < tol::kPeakRefinementIterations; ++i) {
    if (fc > fd) {
      b = d; d = c; fd = fc;
      c = b - ratio * (b - a); fc = value(c);
    } else {
      a = c; c = d; fc = fd;
      d = a + ratio * (b - a); fd = value(d);
    }
  }
  const double t_peak = fc > fd ? c : d;
  const double peak = std::max(fc, fd);
  if (peak > watch.max_abs) {
    watch.max_abs = peak;
    watch.time_of_max = t_peak;
  }
}

void RunMonitor::watchPeak(std::size_t line, Measure measure, PeakWatch& watch, const LineFlow& flow,
                           const LineFlow& slope, double theta_rate, double t, bool segment_start) {
  const LimitAt limit_at = dynamics_.network().line(LineIndex{line}).limit_at;
  const double value = measured(measure, limit_at, flow);
  const double trend = measuredSlope(measure, limit_at, flow, slope) * theta_rate;
  if (value > watch.max_abs) {
    watch.max_abs = value;
    watch.time_of_max = t;
  }
  if (!segment_start && watch.trend_valid && watch.trend > 0.0 && trend < 0.0)
    refinePeak(line, measure, watch, previous_t_, t);
  watch.trend = trend;
  watch.trend_valid = true;
}

double RunMonitor::crossingTime(std::size_t line, double level, double centre, double t0, double t1) {
  // Bisection on the step's polynomial of the line angle: |theta - centre| is below `level` at t0
  // and at or above it at t1.
  const StepPolynomial& poly = stepPolynomial();
  const Line& ends = dynamics_.network().line(LineIndex{line});
  const std::size_t sf = dynamics_.stateOf(ends.from);
  const std::size_t st = dynamics_.stateOf(ends.to);
  double a = t0, b = t1;
  for (int i = 0; i < tol::kPeakRefinementIterations; ++i) {
    const double m = 0.5 * (a + b);
    (std::abs(poly.component(sf, m) - poly.component(st, m) - centre) >= level ? b : a) = m;
  }
  return b;
}

void RunMonitor::observe(double t, std::span<const double> y, std::span<const double> rate, bool segment_start) {
  const Network& net = dynamics_.network();
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    LineWatch& w = lines_[l];
    const LineIndex line{l};
    const LineFlow f = dynamics_.flow(line, y);
    const LineFlow slope = dynamics_.flowSlope(line, y);
    const std::size_t sf = dynamics_.stateOf(net.line(line).from);
    const std::size_t st = dynamics_.stateOf(net.line(line).to);
    const double theta_rate = (sf == DroopDynamics::kNoState ? 0.0 : rate[sf]) -
                              (st == DroopDynamics::kNoState ? 0.0 : rate[st]);
    watchPeak(l, Measure::Judged, w.judged, f, slope, theta_rate, t, segment_start);
    if (w.lossy) {
      watchPeak(l, Measure::From, w.from, f, slope, theta_rate, t, segment_start);
      watchPeak(l, Measure::To, w.to, f, slope, theta_rate, t, segment_start);
    }

    // Phase slip: crossing +-pi from the branch it started on, or a sustained stay outside the
    // principal region after having been inside (tolerances.hpp).
    const double angle = dynamics_.lineAngle(line, y);
    const long branch = std::lround(angle / kTwoPi);
    if (!w.started) {
      w.started = true;
      w.start_branch = branch;
      w.branch = branch;
    }
    const double centre = kTwoPi * static_cast<double>(w.start_branch);
    const double theta = std::abs(angle - centre);
    if (theta > tol::kPrincipalAngle) {
      if (w.outside_since < 0.0 && w.been_inside)
        w.outside_since = segment_start ? t : crossingTime(l, tol::kPrincipalAngle, centre, previous_t_, t);
    } else {
      w.been_inside = true;
      w.outside_since = -1.0;
    }
    const bool crossed = branch != w.branch;
    w.branch = branch;
    const bool dwelt = w.outside_since >= 0.0 && t - w.outside_since >= tol::kSlipDwellTime;
    if (!w.slipped && (theta >= tol::kSlipAngle || dwelt)) {
      // When the rule first held: the crossing of pi inside the step, or the end of the dwell.
      double when = t;
      if (theta >= tol::kSlipAngle && !segment_start) when = crossingTime(l, tol::kSlipAngle, centre, previous_t_, t);
      if (dwelt) when = std::min(when, w.outside_since + tol::kSlipDwellTime);
      w.slipped = true;
      w.slip_time = when;
      w.last_slip_time = when;
    }
    if (w.slipped && crossed) w.last_slip_time = t;
  }

  for (std::size_t i = 0; i < control_.ced.size(); ++i) {
    const BusIndex bus = control_.ced[i].bus;
    const double pg = dynamics_.generation(bus, y, rate[dynamics_.stateOf(bus)]);
    pg_min_[i] = std::min(pg_min_[i], pg);
    pg_max_[i] = std::max(pg_max_[i], pg);
  }

  com_max_deviation_ = std::max(com_max_deviation_, std::abs(simulatedCom(rate) - predictedCom()));

  // Settling time: where the spread last fell back below the band (linear between points).
  const double s = spread(rate);
  if (s > tol::kSettleBand) {
    settling_time_ = t;
  } else if (previous_spread_ > tol::kSettleBand && t > previous_t_) {
    settling_time_ = previous_t_ + (previous_spread_ - tol::kSettleBand) / (previous_spread_ - s) * (t - previous_t_);
  }
  previous_spread_ = s;
  previous_t_ = t;
  last_t_ = t;
  last_y_.assign(y.begin(), y.end());
  last_rate_.assign(rate.begin(), rate.end());
}

void RunMonitor::sample(double t, std::span<const double> y) { appendSample(series_, t, y, scratch_rate_); }

void RunMonitor::appendSample(TimeSeries& out, double t, std::span<const double> y, std::vector<double>& rate) const {
  const Network& net = dynamics_.network();
  dynamics_.derivative(y, rate);
  out.time.push_back(t);
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const std::size_t s = dynamics_.stateOf(BusIndex{b});
    out.delta_omega.push_back(s == DroopDynamics::kNoState ? 0.0 : rate[s]);
  }
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const LineFlow f = dynamics_.flow(LineIndex{l}, y);
    out.flow.push_back(f.from_end);
    out.flow_to.push_back(f.to_end);
  }
  for (const BusIndex bus : out.inverters) out.pg.push_back(dynamics_.generation(bus, y, rate[dynamics_.stateOf(bus)]));
  for (std::size_t i = 0; i < control_.ced.size(); ++i) out.gamma.push_back(dynamics_.gain(i, y));
}

double RunMonitor::spreadBand() const {
  return tol::kSynchronizedSpread * std::max(1.0, std::abs(predictedCom()));
}

bool RunMonitor::slipDetected() const {
  return std::any_of(lines_.begin(), lines_.end(), [](const LineWatch& w) { return w.slipped; });
}

void RunMonitor::finish(SimulationResult& result) const {
  const Network& net = dynamics_.network();
  const std::span<const double> y = last_y_;
  result.end_time = last_t_;

  result.lines.resize(net.numLines());
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    LineResult& out = result.lines[l];
    const LineWatch& w = lines_[l];
    out.max_abs_flow = w.judged.max_abs;
    out.time_of_max = w.judged.time_of_max;
    out.max_abs_flow_from = w.lossy ? w.from.max_abs : w.judged.max_abs;
    out.max_abs_flow_to = w.lossy ? w.to.max_abs : w.judged.max_abs;
    const LineFlow f = dynamics_.flow(LineIndex{l}, y);
    out.final_flow = f.from_end;
    out.final_flow_to = f.to_end;
    out.final_angle = dynamics_.lineAngle(LineIndex{l}, y);
    out.turns = static_cast<int>(
        std::lround((out.final_angle - 2.0 * std::numbers::pi * static_cast<double>(w.start_branch)) /
                    (2.0 * std::numbers::pi)));
    out.slipped = lines_[l].slipped;
    out.slip_time = lines_[l].slip_time;
  }
  result.buses.resize(net.numBuses());
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const std::size_t s = dynamics_.stateOf(BusIndex{b});
    BusResult& out = result.buses[b];
    out.final_delta_omega = s == DroopDynamics::kNoState ? 0.0 : last_rate_[s];
    out.final_angle = dynamics_.angle(BusIndex{b}, y);
    out.final_pg = dynamics_.generation(BusIndex{b}, y, out.final_delta_omega);
  }
  result.ced.clear();
  for (std::size_t i = 0; i < control_.ced.size(); ++i) {
    const CedControl& c = control_.ced[i];
    // gamma is nondecreasing in |P|, so its peak is gamma at the peak flow of its own end (eq. 1:
    // the CED inverter measures P at its bus); all_incident: the line with the highest peak is named.
    LineIndex peak_line = c.line;
    double gamma_peak = 1.0;
    for (const LineIndex l : enforcedLines(net, c)) {
      const LineResult& own = result.lines[l.value()];
      const double own_peak = net.line(l).from == c.bus ? own.max_abs_flow_from : own.max_abs_flow_to;
      const double g = cedGain(c, own_peak, dynamics_.enforcedLimit(i, l));
      // A barrier law's gain is infinite only at its limit, which a finite run never reaches.
      if (g > gamma_peak && std::isfinite(g)) {
        gamma_peak = g;
        peak_line = l;
      }
    }
    result.ced.push_back({c.bus, peak_line, gamma_peak,
                          pg_min_[i], pg_max_[i],
                          pg_min_[i] >= net.bus(c.bus).pg_min - tol::kRatingSlack &&
                              pg_max_[i] <= net.bus(c.bus).pg_max + tol::kRatingSlack});
  }

  // Phase slip and the groups that separated (union-find over the lines that held).
  std::vector<std::size_t> parent(net.numBuses());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](std::size_t b) {
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    return b;
  };
  result.slip = {};
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    if (lines_[l].slipped) {
      if (!result.slip.detected || lines_[l].slip_time < result.slip.first_time) result.slip.first_time = lines_[l].slip_time;
      result.slip.last_time = std::max(result.slip.last_time, lines_[l].last_slip_time);
      result.slip.detected = true;
      result.slip.lines.push_back(LineIndex{l});
    } else {
      parent[root(line.from.value())] = root(line.to.value());
    }
  }
  if (result.slip.detected) {
    std::vector<std::size_t> group_of_root(net.numBuses(), DroopDynamics::kNoState);
    for (std::size_t b = 0; b < net.numBuses(); ++b) {
      std::size_t& g = group_of_root[root(b)];
      if (g == DroopDynamics::kNoState) {
        g = result.slip.groups.size();
        result.slip.groups.emplace_back();
      }
      result.slip.groups[g].push_back(BusIndex{b});
    }
  }

  result.final_frequency_spread = spread(last_rate_);
  result.settling_time = result.final_frequency_spread > tol::kSettleBand ? last_t_ : settling_time_;
  result.com.predicted = predictedCom();
  result.com.simulated = simulatedCom(last_rate_);
  result.com.max_deviation = com_max_deviation_;
  result.series = series_;
  // An extension's last point closes the series (off the thinned grid), within the budget.
  if (horizon_ > duration_ && max_samples_ >= 2 && !series_.time.empty() && series_.time.back() < last_t_) {
    std::vector<double> rate(dynamics_.numStates());
    const std::size_t grid_rows = result.series.time.size();
    appendSample(result.series, last_t_, y, rate);
    if (result.series.time.size() > max_samples_) thinSeries(result.series, grid_rows);
  }
  result.spread_band = spreadBand();
}

}  // namespace cedplan::detail
