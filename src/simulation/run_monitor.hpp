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

// y(t) for t inside the last internal step.
using Interpolant = std::function<void(double, std::span<double>)>;

class RunMonitor {
 public:
  RunMonitor(const DroopDynamics& dynamics, const ControlConfiguration& control, double duration,
             std::size_t max_samples);

  // A segment of constant inputs (already set in the dynamics) starts at t from y.
  void beginSegment(double t, std::span<const double> y);
  // An internal step ended at t with state y; `interpolant` covers [previous t, t].
  void step(double t, std::span<const double> y, const Interpolant& interpolant);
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
  struct LineWatch {
    double max_abs = 0.0;
    double time_of_max = 0.0;
    double trend = 0.0;          // d max(|P|) / dt at the previous point of this segment
    bool trend_valid = false;
    double outside_since = -1.0; // start of the current stay outside the principal region
    bool slipped = false;
    double slip_time = 0.0;
  };

  // Observes one point (t, y); `rate` must be derivative(y).
  void observe(double t, std::span<const double> y, std::span<const double> rate, bool segment_start,
               const Interpolant* interpolant);
  void refinePeak(std::size_t line, double t0, double t1, const Interpolant& interpolant);
  [[nodiscard]] double peakMeasure(std::size_t line, std::span<const double> y) const;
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
  // Scratch.
  std::vector<double> scratch_y_, scratch_rate_, step_rate_;
};

}  // namespace cedplan::detail
