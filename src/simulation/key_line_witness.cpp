#include "cedplan/simulation/key_line_witness.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/model/worker_pool.hpp"
#include "cedplan/simulation/equilibrium.hpp"

namespace cedplan {

namespace {

// A witness must beat the bound tests' own tolerance (1e-9 of pmax) by this much, p.u., and the
// other lines stay this share inside their limits, so that solver tolerances (Newton residual
// 1e-10, LP 1e-10) cannot make a claim.
constexpr double kExceedMargin = 1e-6;
constexpr double kWithinShare = 1e-9;
// The equilibrium of a balanced range point has a common frequency of 0 (lossless); beyond this
// the state's injections could leave the range box, and it proves nothing.
constexpr double kFrequencyTolerance = 1e-8;
constexpr double kResidualTolerance = 1e-8;
// Narrowing an overloaded other line: its limit times (pmax / |f|) and this share less.
constexpr double kNarrowExtra = 0.01;
// Trust region of the sequential LP, rad: the first radius and the smallest tried.
constexpr double kTrustRadius = 0.2;
constexpr double kMinTrustRadius = 1e-3;

KeyLineSet allBut(std::size_t num_lines, LineIndex line) {
  KeyLineSet key(num_lines);
  for (std::size_t l = 0; l < num_lines; ++l)
    if (l != line.value()) key.insert(LineIndex{l});
  return key;
}

// The angle law with each other line's angle within asin(limit / C) (cohesive states with the line
// within its limit), so that the relaxation's point is near a physical one.
FlowRelaxationOptions angleLaw(const Network& network, LineIndex line, const std::vector<double>& limits) {
  FlowRelaxationOptions options;
  options.angle_law = true;
  options.angle_domains.resize(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    if (l == line.value()) continue;
    const double a = std::asin(std::min(1.0, limits[l] / network.capacity(LineIndex{l})));
    options.angle_domains[l] = {-a, a};
  }
  return options;
}

std::vector<double> limitsOf(const Network& network) {
  std::vector<double> limits(network.numLines());
  for (std::size_t l = 0; l < limits.size(); ++l) limits[l] = network.line(LineIndex{l}).pmax;
  return limits;
}

// Line angles of an equilibrium, from -> to.
std::vector<double> lineAngles(const Network& network, const Equilibrium& eq) {
  std::vector<double> theta(network.numLines());
  for (std::size_t l = 0; l < theta.size(); ++l) {
    const Line& ln = network.line(LineIndex{l});
    theta[l] = eq.angles[ln.from.value()] - eq.angles[ln.to.value()];
  }
  return theta;
}

// The equilibrium `eq` at `point`, judged as a witness for `line`.
KeyLineWitness judge(const Network& network, LineIndex line, const Injections& point, const Equilibrium& eq,
                     const std::vector<double>& theta) {
  KeyLineWitness w;
  w.line = line;
  w.point = point;
  bool others_within = true;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& ln = network.line(LineIndex{l});
    const double f = network.capacity(LineIndex{l}) * std::sin(theta[l]);
    if (l == line.value()) {
      w.flow = f;
      w.loading = std::abs(f) / ln.pmax;
      continue;
    }
    const double loading = std::abs(f) / ln.pmax;
    if (loading > w.others_loading) {
      w.others_loading = loading;
      w.most_loaded_other = LineIndex{l};
    }
    others_within = others_within && std::abs(f) <= ln.pmax * (1.0 - kWithinShare);
  }
  const double pmax = network.line(line).pmax;
  w.proves_needed = others_within && std::abs(w.flow) > pmax + kExceedMargin &&
                    std::abs(eq.frequency) <= kFrequencyTolerance && eq.residual <= kResidualTolerance;
  return w;
}

// A better witness: one that proves (the larger loading), else the one whose worst other line is
// least overloaded while this line is past pmax, else the more loaded line.
bool better(const KeyLineWitness& a, const std::optional<KeyLineWitness>& b) {
  if (!b) return true;
  if (a.proves_needed != b->proves_needed) return a.proves_needed;
  if (a.proves_needed) return a.loading > b->loading;
  const bool a_past = a.loading > 1.0, b_past = b->loading > 1.0;
  if (a_past != b_past) return a_past;
  return a_past ? a.others_loading < b->others_loading : a.loading > b->loading;
}

// The trust region around a state: each line's angle within `radius` of theta, and within its
// limit's angle asin(limit / C) for the other lines (cohesive for `line`). Set on the model as
// angle domains (on a bridge, the flow limits they imply).
void setTrustRegion(const Network& network, LineIndex line, const std::vector<double>& limits,
                    const std::vector<double>& theta, double radius, FlowRelaxation& model) {
  const FlowRelaxationOptions limited = angleLaw(network, line, limits);
  for (std::size_t l = 0; l < theta.size(); ++l) {
    AngleDomain d = limited.angle_domains[l];
    const double lo = std::clamp(theta[l] - radius, d.lower, d.upper);
    const double hi = std::clamp(theta[l] + radius, d.lower, d.upper);
    // A state past the limit's angle: the band of width `radius` at that end of the domain.
    if (hi - lo < 1e-12) {
      d = theta[l] > d.upper ? AngleDomain{std::max(d.lower, d.upper - radius), d.upper}
                             : AngleDomain{d.lower, std::min(d.upper, d.lower + radius)};
    } else {
      d = {lo, hi};
    }
    model.setAngleDomain(LineIndex{l}, d);
  }
}

// Sequential linear programming: the relaxation's point that loads `line` most, the equilibrium
// there, then the relaxation again within a trust region around that equilibrium's angles (where
// the sine hull is nearly the sine itself), the other lines' limits narrowed where the state
// overloaded them, until a state proves the line needed or the iterations run out.
std::optional<KeyLineWitness> witnessFor(const Network& network, LineIndex line, std::span<const int> senses,
                                         const KeyLineWitnessOptions& options) {
  const double pmax = network.line(line).pmax;
  std::optional<KeyLineWitness> best;
  for (const int sense : senses) {
    // A model of its own per line and sense: the corner found never depends on what was solved
    // before (warm starts can end on another optimal vertex), so neither do the results.
    FlowRelaxation model(network, allBut(network.numLines(), line), angleLaw(network, line, limitsOf(network)));
    const FlowExtreme first = model.extremeFlow(line, sense);
    if (first.status != LpStatus::Optimal || sense * first.value <= pmax + kExceedMargin) continue;
    std::vector<double> limits = limitsOf(network);
    Injections point = first.point;
    std::optional<std::vector<double>> theta;  // angles of the last equilibrium found
    double radius = kTrustRadius;
    for (std::size_t iteration = 0; iteration < options.iterations; ++iteration) {
      const Equilibrium eq = findEquilibrium(network, {}, point);
      if (eq.converged()) {
        theta = lineAngles(network, eq);
        const KeyLineWitness w = judge(network, line, point, eq, *theta);
        if (better(w, best)) best = w;
        if (w.proves_needed) break;
        // Narrow the limits of the other lines this state overloads.
        for (std::size_t l = 0; l < limits.size(); ++l) {
          const double f = std::abs(network.capacity(LineIndex{l}) * std::sin((*theta)[l]));
          const double lim = network.line(LineIndex{l}).pmax;
          if (l != line.value() && f > lim * (1.0 - kWithinShare))
            limits[l] = std::min(limits[l], limits[l] * lim / f * (1.0 - kNarrowExtra));
        }
      } else {
        radius /= 2.0;  // no cohesive state at the last point: a smaller step from the last one
      }
      if (!theta) break;
      for (std::size_t l = 0; l < limits.size(); ++l)
        if (l != line.value()) model.narrowFlowLimit(LineIndex{l}, limits[l]);
      setTrustRegion(network, line, limits, *theta, radius, model);
      const FlowExtreme next = model.extremeFlow(line, sense);
      if (next.status != LpStatus::Optimal || sense * next.value <= pmax + kExceedMargin) {
        radius /= 2.0;
        if (radius < kMinTrustRadius) break;
        continue;
      }
      point = next.point;
    }
    if (best && best->proves_needed) break;
  }
  return best;
}

}  // namespace

std::vector<std::optional<KeyLineWitness>> findKeyLineWitnesses(const Network& network, std::span<const LineIndex> lines,
                                                                const KeyLineWitnessOptions& options) {
  std::vector<std::optional<KeyLineWitness>> out(lines.size());
  if (!network.isLossless() || network.numLines() == 0) return out;
  WorkerPool pool(std::max<std::size_t>(1, options.threads));
  // The screen: the senses in which the relaxation loads each line past pmax with the others
  // within theirs, in one warm-started model per worker (only the optimal values are used, and
  // they do not depend on the path). No witness exists for the others.
  std::vector<std::vector<int>> senses(lines.size());
  std::vector<std::unique_ptr<FlowRelaxation>> screens(pool.size());
  std::vector<std::optional<LineIndex>> cohesive_line(pool.size());  // the line each screen leaves unlimited
  const std::vector<double> limits = limitsOf(network);
  pool.run(lines.size(), [&](std::size_t i, std::size_t worker) {
    if (options.stop.stopRequested()) return;
    const LineIndex line = lines[i];
    if (!screens[worker]) {
      screens[worker] = std::make_unique<FlowRelaxation>(network, allBut(network.numLines(), line),
                                                         angleLaw(network, line, limits));
    } else {
      FlowRelaxation& screen = *screens[worker];
      const FlowRelaxationOptions domains = angleLaw(network, line, limits);
      if (cohesive_line[worker]) screen.setAngleDomain(*cohesive_line[worker], domains.angle_domains[cohesive_line[worker]->value()]);
      screen.setAngleDomain(line, AngleDomain{});
      screen.setKeyLines(allBut(network.numLines(), line));
    }
    cohesive_line[worker] = line;
    for (const int sense : {+1, -1}) {
      const FlowExtreme e = screens[worker]->extremeFlow(line, sense);
      if (e.status == LpStatus::Optimal && sense * e.value > network.line(line).pmax + kExceedMargin) senses[i].push_back(sense);
    }
  });
  pool.run(lines.size(), [&](std::size_t i, std::size_t) {
    if (!senses[i].empty() && !options.stop.stopRequested()) out[i] = witnessFor(network, lines[i], senses[i], options);
  });
  return out;
}

std::vector<std::optional<KeyLineWitness>> forceWitnessedLines(const Network& network, SearchOptions& search) {
  const bool rigorous = search.bounds.method == BoundMethod::Kvl || search.bounds.method == BoundMethod::Lp;
  if (search.mode == SearchMode::All || !rigorous || !network.isLossless()) return {};
  std::vector<LineIndex> all(network.numLines());
  for (std::size_t l = 0; l < all.size(); ++l) all[l] = LineIndex{l};
  KeyLineWitnessOptions options;
  options.threads = search.threads;
  options.stop = search.time_limit ? search.progress.withTimeLimit(*search.time_limit) : search.progress;
  std::vector<std::optional<KeyLineWitness>> witnesses = findKeyLineWitnesses(network, all, options);
  search.known_forced = witnessedNeededLines(witnesses);
  search.known_forced_network = &network;
  return witnesses;
}

std::vector<LineIndex> witnessedNeededLines(std::span<const std::optional<KeyLineWitness>> witnesses) {
  std::vector<LineIndex> out;
  for (const auto& w : witnesses)
    if (w && w->proves_needed) out.push_back(w->line);
  return out;
}

}  // namespace cedplan
