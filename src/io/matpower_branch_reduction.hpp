#pragma once
// The two reductions that make a MATPOWER branch list a cedplan line list (at most one line
// per bus pair, B > 0): series combination of x <= 0 branches through a passive degree-2 bus,
// then merging of parallel branches. Throws InputError when an x <= 0 branch cannot be combined.
#include <cstddef>
#include <string>
#include <vector>

#include "io/matpower_case.hpp"

namespace cedplan::io::detail {

// A branch during reduction; `members` are positions in PowerCase::branches, in file order.
struct WorkBranch {
  std::size_t from = 0;  // positions in PowerCase::buses
  std::size_t to = 0;
  double x_pu = 0.0;       // effective series reactance, tap folded in
  double rating_pu = 0.0;  // 0 = unrated
  std::vector<std::size_t> members;
  std::string series_note;  // set when made by a series combination
};

struct SeriesReduction {
  std::vector<WorkBranch> branches;        // the remaining ones, in order of first member
  std::vector<std::size_t> eliminated;     // bus positions removed
  std::vector<std::string> notes;
};

// `passive[b]`: bus b has no in-service generator, no load and is not the reference bus.
[[nodiscard]] SeriesReduction combineNonPositiveReactances(std::vector<WorkBranch> branches,
                                                           const std::vector<bool>& passive,
                                                           const PowerCase& power_case);

// A line made of one or more parallel branches.
struct MergedLine {
  std::size_t from = 0;
  std::size_t to = 0;
  double susceptance = 0.0;  // sum of B_i
  double pmax = 0.0;         // B * min_i(pmax_i / B_i)
  std::vector<std::size_t> parts;  // indices into the branch list given to mergeParallel
};

// Each branch's own pmax must already be below its capacity; merging keeps that.
[[nodiscard]] std::vector<MergedLine> mergeParallel(const std::vector<WorkBranch>& branches,
                                                    const std::vector<double>& pmax);

}  // namespace cedplan::io::detail
