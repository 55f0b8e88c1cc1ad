#include "cedplan/simulation/main_job.hpp"

#include <sstream>

namespace cedplan {

namespace {

std::string fixed(double x) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << x;
  return s.str();
}

// Every point the configuration must serve: the generated ones and each piece of each scenario.
std::vector<RangePoint> ratingPoints(const Network& network, const VerificationPoints& generated) {
  std::vector<RangePoint> points = generated.stress;
  points.insert(points.end(), generated.samples.begin(), generated.samples.end());
  for (const Scenario& s : network.scenarios()) {
    points.push_back({s.name + " at 0", inputsAt(s, network.numBuses(), 0.0)});
    for (const ScenarioStep& step : s.steps)
      points.push_back({s.name + " at " + fixed(step.at), inputsAt(s, network.numBuses(), step.at)});
  }
  return points;
}

void judge(const Network& network, MainJob& job) {
  const Verification& v = job.verification;
  if (job.interrupted)
    job.reasons.push_back("interrupted after " + std::to_string(v.scenarios.size()) + " of " +
                          std::to_string(v.planned) + " scenarios: the verdict is not known");
  if (!job.design.valid) job.reasons.push_back("design: " + job.design.reason);
  bool failed = !job.design.valid;
  for (const ScenarioVerification& sv : v.scenarios) {
    if (sv.ced.status != SimulationStatus::Ok) {
      job.reasons.push_back("scenario '" + sv.scenario.name + "' under CED: " + toString(sv.ced.status) + ": " +
                            sv.ced.message);
      failed = true;
    } else if (!sv.ced.synchronized) {
      job.reasons.push_back("scenario '" + sv.scenario.name + "' under CED did not synchronize");
      failed = true;
    }
    for (const LineIndex l : sv.ced_violations) {
      job.reasons.push_back("scenario '" + sv.scenario.name + "' under CED: line " + network.line(l).id +
                            " exceeded pmax (max |P| = " + fixed(sv.ced.lines[l.value()].max_abs_flow) + " > " +
                            fixed(network.line(l).pmax) + ")");
      failed = true;
    }
  }
  for (const std::string& p : v.problems) {
    job.reasons.push_back(p);
    failed = true;
  }
  bool under_rated = false;
  for (const CedRatingChoice& c : job.rating.choices) {
    if (c.within_rating) continue;
    under_rated = true;
    const Bus& bus = network.bus(c.bus);
    job.reasons.push_back("CED inverter at bus " + bus.id + " (line " + network.line(c.line).id +
                          ") needs a rating of [" + fixed(c.rating_min) + ", " + fixed(c.rating_max) +
                          "] p.u. instead of [" + fixed(bus.pg_min) + ", " + fixed(bus.pg_max) +
                          "] (no epsilon candidate keeps it inside; epsilon = " + fixed(c.epsilon) +
                          " needs the least extra; see configuration[].epsilon_reason)");
  }
  job.verdict = job.interrupted ? Verdict::Interrupted
                : failed        ? Verdict::Invalid
                : under_rated   ? Verdict::NeedsLargerCedRating
                                : Verdict::Valid;
}

}  // namespace

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::Valid: return "valid";
    case Verdict::NeedsLargerCedRating: return "needs_larger_ced_rating";
    case Verdict::Invalid: return "invalid";
    case Verdict::Interrupted: return "interrupted";
  }
  return "?";
}

MainJob runMainJob(const Network& network, const MainJobOptions& options) {
  MainJob job;
  DesignOptions design_options = options.design;
  design_options.search.progress = options.progress;
  job.design = designConfiguration(network, design_options);
  RatingOptions rating_options;
  rating_options.gamma_margin = options.design.gamma_margin;
  rating_options.epsilons = options.fixed_epsilon ? std::vector<double>{*options.fixed_epsilon}
                                                  : RatingOptions{}.epsilons;
  rating_options.progress = options.progress;
  VerificationOptions verification_options = options.verification;
  verification_options.progress = options.progress;
  const VerificationPoints generated = verificationPoints(network, verification_options);
  // Each stage ends early on a stop request; the later ones are then skipped.
  const auto interrupted = [&] {
    return options.progress.stopRequested() || (job.design.search && job.design.search->interrupted);
  };
  if (job.design.valid && !interrupted()) {
    job.rating = rateCedInverters(network, job.design, ratingPoints(network, generated), rating_options);
  } else {
    job.rating.control = controlFromDesign(job.design);
  }
  if (interrupted()) {
    job.interrupted = true;
    job.verification.planned = network.scenarios().size() + generated.stress.size() + generated.samples.size();
  } else {
    job.verification = verifyConfiguration(network, job.rating.control, verification_options, generated);
    job.interrupted = job.verification.interrupted;
  }
  judge(network, job);
  return job;
}

}  // namespace cedplan
