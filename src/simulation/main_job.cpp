#include "cedplan/simulation/main_job.hpp"

#include <algorithm>
#include <sstream>

#include "cedplan/model/scenario_range.hpp"

namespace cedplan {

namespace {

std::string fixed(double x) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << x;
  return s.str();
}

// Every point the configuration must serve: the generated ones and each piece of each scenario
// inside the range (one outside it is not the design's to serve: --allow-outside-range).
std::vector<RangePoint> ratingPoints(const Network& network, const VerificationPoints& generated) {
  std::vector<RangePoint> points = generated.stress;
  points.insert(points.end(), generated.samples.begin(), generated.samples.end());
  for (const Scenario& s : network.scenarios()) {
    if (!inputsOutsideRange(network, s).empty()) continue;
    points.push_back({s.name + " initial", initialInputs(s, network.numBuses())});
    for (const ScenarioStep& step : s.steps)
      points.push_back({s.name + " at " + fixed(step.at), inputsAt(s, network.numBuses(), step.at)});
  }
  return points;
}

// Rating from the worst-case bound: each CED choice's rating_min/max and within_rating, and the
// total excess over all inverters.
void rateByBound(const Network& network, MainJob& job) {
  job.rating_excess = 0.0;
  for (const InverterDuty& d : job.duties.inverters) {
    const Bus& bus = network.bus(d.bus);
    job.rating_excess += d.supplyExcess(bus) + d.sinkExcess(bus);
  }
  for (CedRatingChoice& c : job.rating.choices) {
    const InverterDuty* d = job.duties.find(c.bus);
    if (d == nullptr) continue;
    const Bus& bus = network.bus(c.bus);
    c.rating_min = std::min(bus.pg_min, d->sink.bound);
    c.rating_max = std::max(bus.pg_max, d->supply.bound);
    c.within_rating =
        d->supplyExcess(bus) <= rating_tolerance::kDutySlack && d->sinkExcess(bus) <= rating_tolerance::kDutySlack;
  }
  job.rating.all_within_rating = std::all_of(job.rating.choices.begin(), job.rating.choices.end(),
                                             [](const CedRatingChoice& c) { return c.within_rating; });
}

// The range points where some inverter's duty bound leaves its rating (for a CED inverter, its
// extremes in any case): stress scenarios, so that the simulation confirms the bound.
std::vector<RangePoint> dutyCorners(const Network& network, const DutyBounds& duties) {
  std::vector<RangePoint> out;
  for (const InverterDuty& d : duties.inverters) {
    const Bus& bus = network.bus(d.bus);
    const bool ced = d.ced_line.has_value();
    if ((ced || d.supplyExcess(bus) > rating_tolerance::kDutySlack) && !d.supply.point.pref.empty())
      out.push_back({"max duty bus " + bus.id, d.supply.point});
    if ((ced || d.sinkExcess(bus) > rating_tolerance::kDutySlack) && !d.sink.point.pref.empty())
      out.push_back({"min duty bus " + bus.id, d.sink.point});
  }
  return out;
}

void judge(const Network& network, MainJob& job) {
  const Verification& v = job.verification;
  const auto reason = [&](VerdictReasonKind kind) -> VerdictReason& {
    job.reasons.push_back({kind, 0, LineIndex{0}, 0, 0});
    return job.reasons.back();
  };
  if (job.interrupted) reason(VerdictReasonKind::Interrupted);
  if (!job.design.valid) reason(VerdictReasonKind::DesignInvalid);
  bool failed = !job.design.valid;
  for (std::size_t i = 0; i < v.scenarios.size(); ++i) {
    const ScenarioVerification& sv = v.scenarios[i];
    if (sv.outsideRange()) continue;  // outside what the design guarantees: reported, not judged
    if (sv.ced.status != SimulationStatus::Ok) {
      reason(VerdictReasonKind::CedRunFailed).scenario = i;
      failed = true;
    } else if (sv.ced.synchronization == Synchronization::Inconclusive) {
      reason(VerdictReasonKind::CedInconclusive).scenario = i;
      failed = true;  // not shown to hold: no valid verdict on it
    } else if (!sv.ced.synchronized) {
      reason(VerdictReasonKind::CedNotSynchronized).scenario = i;
      failed = true;
    }
    for (const LineIndex l : sv.ced_violations) {
      VerdictReason& r = reason(VerdictReasonKind::CedLineExceeded);
      r.scenario = i;
      r.line = l;
      failed = true;
    }
  }
  for (std::size_t p = 0; p < v.problems.size(); ++p) {
    reason(VerdictReasonKind::VerificationProblem).problem = p;
    failed = true;
  }
  bool under_rated = false;
  for (std::size_t c = 0; c < job.rating.choices.size(); ++c) {
    if (job.rating.choices[c].within_rating) continue;
    under_rated = true;
    reason(VerdictReasonKind::CedUnderRated).choice = c;
  }
  if (job.design.valid && job.duties.status != DutyBoundsStatus::Ok && !job.interrupted) {
    reason(VerdictReasonKind::DutyBoundFailed);
    failed = true;
  }
  // A droop inverter driven outside its range breaks Lemma 6.2's assumption: no guarantee.
  for (std::size_t i = 0; i < job.duties.inverters.size(); ++i) {
    const InverterDuty& d = job.duties.inverters[i];
    if (d.ced_line) continue;
    const Bus& bus = network.bus(d.bus);
    if (d.supplyExcess(bus) <= rating_tolerance::kDutySlack && d.sinkExcess(bus) <= rating_tolerance::kDutySlack) continue;
    reason(VerdictReasonKind::DroopOverRated).inverter = i;
    failed = true;
  }
  job.verdict = job.interrupted ? Verdict::Interrupted
                : failed        ? Verdict::Invalid
                : under_rated   ? Verdict::NeedsLargerCedRating
                                : Verdict::Valid;
}

}  // namespace

MainJob runMainJob(const Network& network, const MainJobOptions& options) {
  MainJob job;
  // --time-limit bounds the whole job: every stage stops at its deadline (the search at half of it).
  const Progress progress = options.design.search.time_limit
                                ? options.progress.withTimeLimit(*options.design.search.time_limit)
                                : options.progress;
  DesignOptions design_options = options.design;
  design_options.search.progress = progress;
  if (options.epsilon) design_options.epsilon = *options.epsilon;  // fixed: the design starts there too
  job.design = designConfiguration(network, design_options);
  RatingOptions rating_options;
  if (options.epsilon) rating_options.epsilons = {*options.epsilon};
  rating_options.progress = progress;
  VerificationOptions verification_options = options.verification;
  verification_options.progress = progress;
  VerificationPoints generated = verificationPoints(network, verification_options);
  // Each stage ends early on a stop request; the later ones are then skipped.
  const auto interrupted = [&] {
    return progress.stopRequested() || (job.design.search && job.design.search->interrupted());
  };
  if (job.design.valid && !interrupted()) {
    job.rating = rateCedInverters(network, job.design, ratingPoints(network, generated), rating_options);
  } else {
    job.rating.control = controlFromDesign(job.design);
  }
  // The worst case over the whole range decides the rating; its corners are simulated too.
  if (job.design.valid && !interrupted()) {
    DutyBoundOptions duty_options;
    duty_options.stop = progress;
    job.duties = boundInverterDuties(network, job.rating.control, duty_options);
    rateByBound(network, job);
    for (RangePoint& p : dutyCorners(network, job.duties)) generated.stress.push_back(std::move(p));
  }
  if (interrupted()) {
    job.interrupted = true;
    job.verification.planned = network.scenarios().size() + generated.stress.size() + generated.samples.size();
  } else {
    job.verification = verifyConfiguration(network, job.rating.control, verification_options, generated);
    job.interrupted = job.verification.interrupted;
  }
  if (job.interrupted) job.stopped_by = progress.interruptRequested() ? StopCause::Interrupted : StopCause::TimeLimit;
  judge(network, job);
  return job;
}

}  // namespace cedplan
