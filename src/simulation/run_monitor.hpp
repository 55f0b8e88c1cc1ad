#pragma once
// Observes a run at every internal integrator step and accumulates the figures of
// SimulationResult: flow maxima (peaks inside a step located on the interpolant), phase slips,
// frequency spread and settling, centre-of-mass frequency, CED gains and ratings, samples.
#include <functional>
#include <span>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/simulation_result.hpp"

namespace cedplan::detail {

// The interpolating polynomial of the last internal step in Taylor form about its end t_end:
// y_s(t) = sum_{k=0..order} c_{k,s} (t - t_end)^k with c_k = y^(k)(t_end) / k!, on [t_end - h, t_end].
// It is the polynomial CVodeGetDky evaluates (CVODE's Nordsieck array z_k = h^k y^(k) / k!,
// divided by h^k), so one state costs O(order) where a whole-state interpolation costs O(n).
struct StepPolynomial {
  double t_end = 0.0;
  std::size_t order = 0;
  std::size_t size = 0;              // states
  std::vector<double> coefficients;  // c_{k,s} at [k * size + s], k = 0..order

  // y_s(t); s may be DroopDynamics::kNoState (an infinite bus: 0).
  [[nodiscard]] double component(std::size_t s, double t) const;
  void state(double t, std::span<double> y) const;
};

// Fills the polynomial of the step just taken: O(order x n), so the monitor asks for it only in
// the steps that need it (a sample, or a flow peak inside the step), at most once each.
using StepPolynomialSource = std::function<void(StepPolynomial&)>;

class RunMonitor {
 public:
  // The measures of a line's flow watched: the one judged against pmax (Line::limit_at) and, on a
  // lossy line, each end's |P| (on a lossless line both ends equal the judged one).
  enum class Measure { Judged, From, To };

  RunMonitor(const DroopDynamics& dynamics, const ControlConfiguration& control, double duration,
             std::size_t max_samples);

  // A segment of constant inputs (already set in the dynamics) starts at t from y.
  void beginSegment(double t, std::span<const double> y);
  // An internal step ended at t with state y; `polynomial` gives its interpolant on [previous t, t].
  void step(double t, std::span<const double> y, const StepPolynomialSource& polynomial);
  // Final values at the last observed state, the spread band, and everything accumulated (the
  // synchronization verdict is the simulator's, once any extension is over).
  void finish(SimulationResult& result) const;

  // The run goes on past its duration to `horizon` (an extension, RunExtension): samples continue
  // at their interval, thinned to every other one (the interval doubled) whenever they would
  // exceed the budget, and finish() adds the last point.
  void extendTo(double horizon);

  // What the extension's decisions look at, at the last observed point.
  [[nodiscard]] double lastTime() const { return last_t_; }
  [[nodiscard]] double lastSpread() const { return spread(last_rate_); }
  // kSynchronizedSpread x max(1 rad/s, |predicted COM frequency of the inputs in force|).
  [[nodiscard]] double spreadBand() const;
  [[nodiscard]] bool slipDetected() const;

 private:
  // The running maximum of one measure of a line's flow, with the peaks inside steps located.
  struct PeakWatch {
    double max_abs = 0.0;
    double time_of_max = 0.0;
    double trend = 0.0;          // d measure / dt at the previous point of this segment
    bool trend_valid = false;
  };
  struct LineWatch {
    PeakWatch judged, from, to;
    bool lossy = false;
    bool started = false;        // the branch below is set (first observation)
    long start_branch = 0;       // round(theta / 2 pi) at the start: slips are measured from it
    long branch = 0;             // round(theta / 2 pi) at the previous point
    bool been_inside = false;    // inside the principal region (of its start branch) at some point
    double outside_since = -1.0; // start of the current stay outside the principal region
    bool slipped = false;
    double slip_time = 0.0;
    double last_slip_time = 0.0; // the last crossing of +-pi (or the dwell slip)
  };

  // Observes one point (t, y); `rate` must be derivative(y).
  void observe(double t, std::span<const double> y, std::span<const double> rate, bool segment_start);
  // The step's polynomial, filled from step()'s source on first use in the step.
  [[nodiscard]] const StepPolynomial& stepPolynomial();
  void refinePeak(std::size_t line, Measure measure, PeakWatch& watch, double t0, double t1);
  // When |theta - centre| of `line` reached `level` inside the step [t0, t1] (on its polynomial).
  [[nodiscard]] double crossingTime(std::size_t line, double level, double centre, double t0, double t1);
  void watchPeak(std::size_t line, Measure measure, PeakWatch& watch, const LineFlow& flow, const LineFlow& slope,
                 double theta_rate, double t, bool segment_start);
  [[nodiscard]] double spread(std::span<const double> rate) const;
  [[nodiscard]] double predictedCom() const;
  [[nodiscard]] double simulatedCom(std::span<const double> rate) const;
  void sample(double t, std::span<const double> y);
  void appendSample(TimeSeries& out, double t, std::span<const double> y, std::vector<double>& rate) const;

  const DroopDynamics& dynamics_;
  const ControlConfiguration& control_;
  bool has_infinite_bus_;
  double total_damping_ = 0.0;
  std::vector<LineWatch> lines_;
  std::vector<double> pg_min_, pg_max_;  // per CED entry
  double com_max_deviation_ = 0.0;
  // Settling: last point above the band and the crossing back below it.
  double previous_t_ = 0.0;
  double previous_spread_ = 0.0;
  double settling_time_ = 0.0;
  // Samples: at k x sample_interval_ up to the horizon (the duration, or the end of an extension).
  double duration_;
  double horizon_;
  std::size_t max_samples_;
  double sample_interval_ = 0.0;
  std::size_t next_sample_ = 0;
  TimeSeries series_;
  // Last observed point.
  double last_t_ = 0.0;
  std::vector<double> last_y_, last_rate_;
  // The current step's polynomial and where it comes from (set by step()).
  const StepPolynomialSource* polynomial_source_ = nullptr;
  bool polynomial_ready_ = false;
  StepPolynomial polynomial_;
  // Scratch.
  std::vector<double> scratch_y_, scratch_rate_, step_rate_;
};

}  // namespace cedplan::detail
