#include "cedplan/simulation/main_job.hpp"

#include "cedplan/simulation/key_line_witness.hpp"

#include <algorithm>
#include <sstream>

#include "cedplan/model/scenario_range.hpp"

namespace cedplan {

namespace {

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
    if (!sv.ced_ran) continue;        // a droop-only audit: no CED run to judge (the design is invalid)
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
  const bool duties_expected = !job.configuration_given || !job.duties.inverters.empty();
  if (job.design.valid && duties_expected && job.duties.status != DutyBoundsStatus::Ok && !job.interrupted) {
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

// The rating choices of the chosen design: its epsilon and gamma_max per CED inverter and why
// (rateByBound fills in the rating each needs).
RatingResult ratingOf(const RatedDesign& rated, bool fixed_epsilon) {
  RatingResult rating;
  rating.control = rated.control;
  const bool within = rated.rating.status == RatingStatus::WithinRating;
  for (const CedControl& c : rated.control.ced) {
    CedRatingChoice choice;
    choice.bus = c.bus;
    choice.line = c.line;
    choice.epsilon = c.epsilon;
    choice.gamma_max = c.gamma_max;
    choice.reason = fixed_epsilon ? "epsilon fixed by --epsilon"
                    : within      ? "the largest candidate epsilon whose worst-case duty bound stays within rating"
                                  : "no candidate epsilon keeps the worst-case duty within rating: the one with the "
                                    "least rating excess";
    rating.choices.push_back(std::move(choice));
  }
  return rating;
}

// `run --config`: the given configuration, verified against plain droop like a designed one.
MainJob runGivenConfiguration(const Network& network, const MainJobOptions& options, const Progress& progress) {
  MainJob job;
  job.configuration_given = true;
  const ControlConfiguration& control = *options.configuration;
  job.design.valid = true;
  job.design.key = KeyLineSet(network.numLines());
  std::vector<bool> ced_bus(network.numBuses(), false);
  bool single_line_only = true;
  for (const CedControl& c : control.ced) {
    ced_bus[c.bus.value()] = true;
    single_line_only = single_line_only && c.law == CedLaw::SingleLine;
    for (const LineIndex l : enforcedLines(network, c)) job.design.key.insert(l);
  }
  for (std::size_t b = 0; b < network.numBuses(); ++b)
    if (network.bus(BusIndex{b}).kind == BusKind::Inverter && !ced_bus[b]) job.design.droop_buses.push_back(BusIndex{b});
  job.rating.control = control;
  for (const CedControl& c : control.ced) {
    CedRatingChoice choice;
    choice.bus = c.bus;
    choice.line = c.line;
    choice.epsilon = c.epsilon;
    choice.gamma_max = c.gamma_max;
    choice.rating_min = network.bus(c.bus).pg_min;
    choice.rating_max = network.bus(c.bus).pg_max;
    choice.reason = single_line_only ? "given by --config" : "given by --config (not bounded: with an all-incident-line inverter, eq. (51), the rating needed is the steady P_G seen in the verified scenarios, not a worst-case bound)";
    job.rating.choices.push_back(std::move(choice));
  }
  VerificationOptions verification_options = options.verification;
  verification_options.progress = progress;
  VerificationPoints generated = verificationPoints(network, verification_options);
  if (single_line_only && !control.ced.empty()) {
    job.duties = boundInverterDuties(network, control);
    rateByBound(network, job);
    for (RangePoint& p : dutyCorners(network, job.duties)) generated.stress.push_back(std::move(p));
  }
  if (progress.stopRequested()) {
    job.interrupted = true;
    job.verification.planned = network.scenarios().size() + generated.stress.size() + generated.samples.size();
  } else {
    job.verification = verifyConfiguration(network, control, verification_options, generated);
    job.interrupted = job.verification.interrupted;
  }
  if (job.interrupted) job.stopped_by = progress.interruptRequested() ? StopCause::Interrupted : StopCause::TimeLimit;
  if (!single_line_only) {
    // No duty bound: each inverter's rating from the simulations, its steady P_G over every
    // scenario inside the range that ran (sampled evidence, not a bound; the reason says so).
    for (std::size_t i = 0; i < job.rating.choices.size(); ++i) {
      CedRatingChoice& choice = job.rating.choices[i];
      for (const ScenarioVerification& sv : job.verification.scenarios) {
        if (sv.outsideRange() || sv.ced.status != SimulationStatus::Ok || sv.ced.buses.empty()) continue;
        const double pg = sv.ced.buses[choice.bus.value()].final_pg;
        choice.rating_min = std::min(choice.rating_min, pg);
        choice.rating_max = std::max(choice.rating_max, pg);
        if (std::find(sv.under_rated.begin(), sv.under_rated.end(), i) != sv.under_rated.end()) choice.within_rating = false;
      }
    }
    job.rating.all_within_rating = std::all_of(job.rating.choices.begin(), job.rating.choices.end(),
                                               [](const CedRatingChoice& c) { return c.within_rating; });
  }
  judge(network, job);
  return job;
}

}  // namespace

MainJob runMainJob(const Network& network, const MainJobOptions& options) {
  if (options.configuration) {
    const Progress progress = options.design.search.time_limit
                                  ? options.progress.withTimeLimit(*options.design.search.time_limit)
                                  : options.progress;
    return runGivenConfiguration(network, options, progress);
  }
  MainJob job;
  // --time-limit bounds the whole job: every stage stops at its deadline (the search at half of it).
  const Progress progress = options.design.search.time_limit
                                ? options.progress.withTimeLimit(*options.design.search.time_limit)
                                : options.progress;
  DesignOptions design_options = options.design;
  design_options.search.progress = progress;
  if (options.epsilon) design_options.epsilon = *options.epsilon;  // fixed: the design starts there too
  // The lines a nonlinear witness proves needed are forced without a test (lp-method.md §6).
  if (!design_options.key) static_cast<void>(forceWitnessedLines(network, design_options.search));
  // The design chosen by its worst-case duties (key set, placement, epsilon); the bound decides
  // the rating, and its corners are simulated too.
  RatedDesignOptions rated_options;
  rated_options.fixed_epsilon = options.epsilon.has_value();
  RatedDesign rated = designByWorstCase(network, design_options, rated_options);
  VerificationOptions verification_options = options.verification;
  verification_options.progress = progress;
  VerificationPoints generated = verificationPoints(network, verification_options);
  const auto interrupted = [&] {
    return progress.stopRequested() || rated.stopped || (rated.design.search && rated.design.search->interrupted());
  };
  job.design = std::move(rated.design);
  job.rating = ratingOf(rated, options.epsilon.has_value());
  if (!job.design.valid) job.rating = RatingResult{};  // nothing to deploy: the run audits plain droop
  job.alternatives = std::move(rated.alternatives);
  job.chosen_alternative = rated.chosen;
  if (job.design.valid) {
    job.duties = std::move(rated.duties);
    rateByBound(network, job);
    for (RangePoint& p : dutyCorners(network, job.duties)) generated.stress.push_back(std::move(p));
  }
  if (interrupted()) {
    job.interrupted = true;
    job.verification.planned = network.scenarios().size() + generated.stress.size() + generated.samples.size();
  } else if (job.design.valid) {
    job.verification = verifyConfiguration(network, job.rating.control, verification_options, generated);
    job.interrupted = job.verification.interrupted;
  } else {
    // No valid design: there is no configuration to verify, so plain droop alone is audited.
    job.verification = verifyDroopOnly(network, verification_options, generated);
    job.interrupted = job.verification.interrupted;
  }
  if (job.interrupted) job.stopped_by = progress.interruptRequested() ? StopCause::Interrupted : StopCause::TimeLimit;
  // What to change, with numbers: for a design that is not valid, or duties outside a rating.
  if (!job.interrupted && (!job.design.valid || job.rating_excess > 0.0)) {
    RemedyOptions remedy_options;
    remedy_options.progress = progress;
    job.remedies = designRemedies(network, design_options, job.design, job.rating.control, job.duties, remedy_options);
  }
  judge(network, job);
  return job;
}

}  // namespace cedplan
