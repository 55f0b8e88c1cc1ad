#include "cedplan/report/outcome_text.hpp"

#include <sstream>

namespace cedplan {

// At most kListedLines ids, then how many more: a sentence stays readable on 20,000 lines (the
// JSON lists every line).
std::string joinLineIds(const Network& network, const std::vector<LineIndex>& lines) {
  std::string out;
  for (std::size_t i = 0; i < lines.size() && i < kListedLines; ++i)
    out += (out.empty() ? "" : ", ") + network.line(lines[i]).id;
  if (lines.size() > kListedLines)
    out += ", ... (" + std::to_string(lines.size() - kListedLines) + " more, " + std::to_string(lines.size()) + " lines)";
  return out;
}

std::string significant(double x) {
  std::ostringstream s;
  s.precision(7);
  s << x;
  return s.str();
}

std::string fixed4(double x) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << x;
  return s.str();
}

namespace {

std::string exhaustiveNote(const SearchOptions& options, const SearchResult& result) {
  std::string note =
      options.bounds.method == BoundMethod::Faithful
          ? "the faithful Theorem 5.1 test is not monotone: subsets of a non-satisficing set were not explored "
            "(Lemma 5.2.B pruning), so satisficing sets below a failing set may be missing"
          : std::string("the ") + toString(options.bounds.method) +
                " Theorem 5.1 test is monotone (a key line only adds a constraint), so the Lemma 5.2.B pruning "
                "loses no satisficing set: every satisficing set is listed";
  if (!result.complete())
    note += "; stopped by " + stopText(result.summary.stopped_by, options) + " after " +
            std::to_string(result.tested()) +
            " tests: the lists are partial, and only sets whose one-smaller subsets were all tested are "
            "classified irreducible";
  return note;
}

std::string irreducibleNote(const SearchOptions& options, const SearchResult& result) {
  std::string note = std::string("irreducible with respect to the ") + toString(options.bounds.method) +
                     " Theorem 5.1 test";
  note += options.bounds.method == BoundMethod::Faithful
              ? " (not monotone: the proof shows that no single line can be removed; forced lines and the lower "
                "bound come from the tightened test, which every faithful-satisficing set passes)"
              : " (monotone: no proper subset is satisficing)";
  if (result.summary.everything_fails) return note + "; E itself fails, so no key line set is satisficing";
  if (result.summary.undeployable > 0)
    note += "; " + std::to_string(result.summary.undeployable) + " irreducible set(s) found were not deployable";
  if (!result.complete()) note += "; stopped by " + stopText(result.summary.stopped_by, options) + " before a descent finished";
  return note;
}

std::string minimalNote(const SearchOptions& options, const SearchResult& result) {
  std::string note = std::string("minimal with respect to the ") + toString(options.bounds.method) +
                     " Theorem 5.1 test";
  if (options.deployable) note += " among deployable key sets (Definition 6.6, auto placement)";
  note += ", over all subsets of the lines (not only those Procedure 5.2's top-down walk reaches)";
  if (options.bounds.method == BoundMethod::Faithful)
    note += "; the faithful test is not monotone: pruning and forced lines come from the tightened test, which "
            "every faithful-satisficing set passes";
  if (result.summary.everything_fails) return note + "; E itself fails, so no key line set is satisficing";
  if (!result.summary.needed_crowded.empty())
    return note + "; no deployable key line set is satisficing: every satisficing set contains " +
           std::to_string(result.summary.needed_crowded.size()) +
           " line(s) whose ends both carry other lines every satisficing set contains (needed_crowded); a CED "
           "inverter enforces exactly one line, so no key set can deploy them and no added inverter helps";
  if (!result.summary.needed_undeployable.empty())
    return note + "; no deployable key line set is satisficing: every satisficing set contains " +
           std::to_string(result.summary.needed_undeployable.size()) +
           " line(s) with a network-bus end (needed_undeployable), which no key set can deploy; a CED-capable "
           "inverter at such an end would make them deployable";
  if (result.summary.placeable_fail)
    return note + "; no deployable key line set is satisficing: even keying every line without a network-bus end "
                  "is not (the test is monotone)";
  if (result.minimal().empty() && result.proven())
    note += options.deployable ? "; no deployable key line set is satisficing" : "; no key line set is satisficing";
  note += "; " + std::to_string(result.summary.cores) + " cores, " + std::to_string(result.summary.nodes) +
          " hitting-set nodes";
  if (!result.complete())
    note += "; stopped by " + stopText(result.summary.stopped_by, options) +
            ": the set returned is the best found, lower_bound is proven";
  return note;
}

}  // namespace

std::string stopText(SearchStop stop, const SearchOptions& options) {
  switch (stop) {
    case SearchStop::None: return "nothing";
    case SearchStop::TimeLimit: return "the time limit";
    case SearchStop::WorkBudget: return "the work budget";
    case SearchStop::MemoryCap:
      return "the memory cap (" + std::to_string(options.memory_cap_bytes) + " bytes of " +
             (options.mode == SearchMode::All ? "tested sets" : "cores") + ")";
    case SearchStop::Interrupted: return "an interrupt";
  }
  return "?";
}

std::string searchNote(const SearchOptions& options, const SearchResult& result) {
  if (std::holds_alternative<IrreducibleSearch>(result.detail)) return irreducibleNote(options, result);
  if (std::holds_alternative<MinimalSearch>(result.detail)) return minimalNote(options, result);
  return exhaustiveNote(options, result);
}

std::string checkDetail(const Network& network, const Design& design, const DesignCheck& check) {
  switch (check.id) {
    case DesignCheckId::Theorem51:
      if (design.bounds.status == BoundsStatus::UnboundedCycle)
        return "Procedure 5.1 fails: the cycle " + joinLineIds(network, check.lines) + " has no key line";
      if (design.bounds.status == BoundsStatus::Stopped)
        return "stopped (time limit or interrupt) while bounding the key set's line flows (" + design.bounds.message +
               "): nothing is claimed";
      return check.lines.empty() ? "every line's Procedure 5.1 bounds lie within [-pmax, pmax]"
                                 : "bounds exceed pmax on " + joinLineIds(network, check.lines);
    case DesignCheckId::Definition66:
      return check.pass ? std::to_string(design.ced.size()) + " CED inverter(s), each enforcing one key line"
                        : check.placement_problem;
    case DesignCheckId::Definition67: {
      if (check.pass) return "every gamma_max >= its eq. (157) bound (margin " + significant(design.gamma_margin) + ")";
      if (check.gain_problem == GainProblem::NoEnforcingInverter || check.ced >= design.ced.size())
        return "not every key line has an enforcing CED inverter";
      const CedDesign& d = design.ced[check.ced];
      const std::string line = "line " + network.line(d.assignment.line).id;
      const std::string where = line + " (CED at bus " + network.bus(d.assignment.bus).id + ")";
      switch (check.gain_problem) {
        case GainProblem::LooserThanEq144: return line + ": tension bounds looser than eq. (144)";
        case GainProblem::InfiniteTension: return where + ": no finite gamma_max enforces it (tension bound is infinite)";
        case GainProblem::BelowRequired:
          return where + ": gamma_max " + significant(d.gamma_max) + " < required " + significant(check.required_gamma);
        case GainProblem::Overflow:
          return where + ": gamma_max = required " + significant(check.required_gamma) + " x gamma_margin " +
                 significant(design.gamma_margin) + " is not a finite number (give a smaller --gamma-margin)";
        default: return "not every key line has an enforcing CED inverter";
      }
    }
    case DesignCheckId::PmaxBelowCapacity:
      return check.pass ? "0 < pmax < B*V*V on every line" : "violated on " + joinLineIds(network, check.lines);
    case DesignCheckId::KeyLinesDeployable:
      return check.pass ? "every key line admits a Definition 6.6 placement" : check.placement_problem;
  }
  return "";
}

std::string designReason(const Network& network, const Design& design) {
  if (design.valid) return "";
  std::string reason;
  switch (design.selection) {
    case KeySelectionOutcome::NoneSatisficing: reason = "no constraint-satisficing key line set was found"; break;
    case KeySelectionOutcome::NoneDeployable:
      reason = "no constraint-satisficing key line set admits a Definition 6.6 placement (the smallest satisficing set, {" +
               joinLineIds(network, design.key.lines()) + "}, is shown)";
      break;
    case KeySelectionOutcome::Given:
    case KeySelectionOutcome::Chosen:
      if (const DesignCheck* failed = design.firstFailedCheck())
        return std::string(toString(failed->id)) + ": " + checkDetail(network, design, *failed);
      return "";
  }
  if (design.search && !design.search->complete()) {
    const SearchStop stop = design.search->summary.stopped_by;
    reason += stop == SearchStop::Interrupted ? " (the search was interrupted)"
                                              : " (the search stopped at its " +
                                                    std::string(stop == SearchStop::WorkBudget  ? "work budget"
                                                                : stop == SearchStop::MemoryCap ? "memory cap"
                                                                                                : "time limit") +
                                                    ")";
  }
  return reason;
}

std::string designSearchNote(const DesignOptions& options, const Design& design) {
  if (design.no_deployable_proof)
    return "no deployable key line set exists: even keying all " + std::to_string(design.no_deployable_proof->capable_lines) +
           " lines without a network-bus end is not constraint-satisficing (" +
           toString(design.no_deployable_proof->method) + " test, monotone)";
  return design.search ? searchNote(options.search, *design.search) : "";
}

std::string outsideRangeNote(const Verification& verification) {
  const std::size_t n = verification.outside_range;
  if (n == 0) return {};
  std::size_t held = 0;
  std::string names;
  std::size_t named = 0;
  for (const ScenarioVerification& sv : verification.scenarios) {
    if (!sv.outsideRange()) continue;
    held += sv.cedHolds() ? 1 : 0;
    if (named++ < kListedLines) names += (names.empty() ? "'" : ", '") + sv.scenario.name + "'";
  }
  if (named > kListedLines) names += ", ...";
  const bool one = n == 1;
  return std::to_string(n) + (one ? " scenario" : " scenarios") + " of the file (" + names + ") " +
         (one ? "sets" : "set") +
         " inputs outside the declared range (--allow-outside-range): run and reported " +
         "(outside_range; the configuration held in " + std::to_string(held) + " of " + std::to_string(n) +
         "), but not judged: the design guarantees nothing outside the range, so " +
         (one ? "it counts" : "they count") + " neither in the verdict nor against a CED rating";
}

std::vector<std::string> verdictReasons(const Network& network, const MainJob& job) {
  std::vector<std::string> out;
  const Verification& v = job.verification;
  for (const VerdictReason& r : job.reasons) {
    const std::string scenario =
        r.scenario < v.scenarios.size() ? "scenario '" + v.scenarios[r.scenario].scenario.name + "' under CED" : "";
    switch (r.kind) {
      case VerdictReasonKind::Interrupted:
        out.push_back(std::string(job.stopped_by == StopCause::TimeLimit ? "stopped by the time limit"
                                                                         : "interrupted") +
                      " after " + std::to_string(v.scenarios.size()) + " of " + std::to_string(v.planned) +
                      " scenarios: the verdict is not known");
        break;
      case VerdictReasonKind::DesignInvalid: out.push_back("design: " + designReason(network, job.design)); break;
      case VerdictReasonKind::CedRunFailed: {
        const SimulationResult& ced = v.scenarios[r.scenario].ced;
        out.push_back(scenario + ": " + toString(ced.status) + ": " + ced.message);
        break;
      }
      case VerdictReasonKind::CedNotSynchronized: out.push_back(scenario + " did not synchronize"); break;
      case VerdictReasonKind::CedInconclusive: {
        const ScenarioVerification& sv = v.scenarios[r.scenario];
        const SimulationResult& ced = sv.ced;
        const double last_step = sv.scenario.steps.empty() ? 0.0 : sv.scenario.steps.back().at;
        if (ced.extension.outcome == ExtensionOutcome::CapReached) {
          out.push_back(scenario + ": inconclusive: still converging (frequency spread " +
                        significant(ced.final_frequency_spread) + " rad/s, band " + significant(ced.spread_band) +
                        ") when its extension reached the cap of " + significant(ced.extension.cap) +
                        " s; give a longer --duration");
        } else {
          out.push_back(scenario + ": inconclusive: the network's slowest mode has a time constant of " +
                        significant(ced.slowest_time_constant.value_or(0.0)) + " s, and the run lasted " +
                        significant(ced.end_time - last_step) + " s after its last step (at least 5 time constants are needed" +
                        (ced.extension.outcome == ExtensionOutcome::BeyondCap
                             ? ", more than its extension cap of " + significant(ced.extension.cap) + " s allows"
                             : std::string()) +
                        "); give a longer --duration");
        }
        break;
      }
      case VerdictReasonKind::CedLineExceeded:
        out.push_back(scenario + ": line " + network.line(r.line).id + " exceeded pmax (max |P| = " +
                      fixed4(v.scenarios[r.scenario].ced.lines[r.line.value()].max_abs_flow) + " > " +
                      fixed4(network.line(r.line).pmax) + ")");
        break;
      case VerdictReasonKind::VerificationProblem: out.push_back(v.problems[r.problem]); break;
      case VerdictReasonKind::CedUnderRated: {
        const CedRatingChoice& c = job.rating.choices[r.choice];
        const Bus& bus = network.bus(c.bus);
        const InverterDuty* d = job.duties.find(c.bus);
        const bool proven = d != nullptr && d->supply.proven && d->sink.proven;
        const bool all_incident = r.choice < job.rating.control.ced.size() &&
                                  job.rating.control.ced[r.choice].law == CedLaw::AllIncident;
        if (all_incident) {  // run --config: rated from the simulations (no duty bound for eq. (51))
          out.push_back("CED inverter at bus " + bus.id + " (every incident line, eq. (51)) needs at least [" +
                        fixed4(c.rating_min) + ", " + fixed4(c.rating_max) + "] p.u. instead of [" + fixed4(bus.pg_min) +
                        ", " + fixed4(bus.pg_max) + "]: its steady P_G in the verified scenarios (sampled, not a "
                        "worst-case bound)");
          break;
        }
        out.push_back("CED inverter at bus " + bus.id + " (line " + network.line(c.line).id + ") " +
                      (proven ? "needs" : "may need") + " a rating of [" + fixed4(c.rating_min) + ", " +
                      fixed4(c.rating_max) + "] p.u. instead of [" + fixed4(bus.pg_min) + ", " + fixed4(bus.pg_max) +
                      "]: " +
                      (proven ? "the worst case over the whole range (a bound, attained at the 'max/min duty bus " +
                                    bus.id + "' scenarios)"
                              : std::string("a safe bound over the whole range, not shown to be attained (on a meshed "
                                            "network loop flows are free in it)")) +
                      " with epsilon = " + fixed4(c.epsilon) + " (see configuration[].epsilon_reason)");
        break;
      }
      case VerdictReasonKind::DroopOverRated: {
        const InverterDuty& d = job.duties.inverters[r.inverter];
        const Bus& bus = network.bus(d.bus);
        const bool proven = d.supply.proven && d.sink.proven;
        out.push_back("droop inverter at bus " + bus.id + (proven ? " is driven to [" : " may be driven to [") +
                      fixed4(d.sink.bound) + ", " +
                      fixed4(d.supply.bound) + "] p.u., outside its rating [" + fixed4(bus.pg_min) + ", " +
                      fixed4(bus.pg_max) + "] (the frequency shift of an asymmetric placement, Lemma 6.4): "
                      "Lemma 6.2's assumption fails, so no guarantee holds");
        break;
      }
      case VerdictReasonKind::DutyBoundFailed:
        out.push_back("the worst-case duty bound failed (" + std::string(toString(job.duties.status)) + ": " +
                      job.duties.message + "): the rating is not known");
        break;
    }
  }
  return out;
}

}  // namespace cedplan
