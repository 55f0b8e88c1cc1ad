#pragma once
// Operating points of the expected operating range (Definition 5.1) used to exercise a design:
// the per-line flow extremes and seeded random points. Every point is balanced: sum P_Ref =
// sum P0_L, or with an infinite bus the grid's share |sum P0_L - sum P_Ref| is at most
// gridLimit() — the grid can deliver that much without a line at it exceeding its pmax. Plain
// droop then settles at Delta omega = 0 with P_G = P_Ref inside the range.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/progress.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

struct RangePoint {
  std::string name;    // e.g. "max-flow 3-4", "sample 7"
  Injections inputs;
};

// Sum of pmax over the lines at the infinite bus (0 without one).
[[nodiscard]] double gridLimit(const Network& network);

// The point in the middle of every bus's box, rebalanced.
[[nodiscard]] Injections midRangePoint(const Network& network);

// For each line, the range points maximizing and minimizing its flow subject to Kirchhoff's
// current law, the box and |P| <= 2C (an LP each, warm-started). Lines whose extreme is
// unbounded (infinite bus) are skipped; LP failures are returned in `problems`. `stop` is looked
// at before each line's LPs; a stop leaves the points so far and `stopped`.
struct StressPoints {
  std::vector<RangePoint> points;
  std::vector<std::string> problems;
  bool stopped = false;
};
[[nodiscard]] StressPoints lineStressPoints(const Network& network, const Progress& stop = {});

// `count` random balanced points of the box, deterministic for a seed.
[[nodiscard]] std::vector<RangePoint> randomRangePoints(const Network& network, std::size_t count,
                                                        std::uint64_t seed);

// A scenario that starts at `from` and steps to `to` at `at` seconds.
[[nodiscard]] Scenario stepScenario(const std::string& name, const Injections& from, const Injections& to,
                                    double at, double duration);

}  // namespace cedplan
