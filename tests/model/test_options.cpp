// Option records (model/options.hpp): the rules and the one message style.
#include <catch2/catch.hpp>
#include <limits>

#include "cedplan/analysis/design.hpp"
#include "cedplan/model/network_generator.hpp"
#include "cedplan/model/options.hpp"
#include "cedplan/simulation/main_job.hpp"

using namespace cedplan;

TEST_CASE("option rules accept and describe what they say", "[options]") {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const OptionRule positive = OptionRule::positive();
  CHECK(positive.accepts(1e-300));
  CHECK_FALSE(positive.accepts(0.0));
  CHECK_FALSE(positive.accepts(inf));
  CHECK_FALSE(positive.accepts(std::nan("")));
  CHECK(positive.describe("rtol") == "0 < rtol < inf");
  const OptionRule ramp = OptionRule::openInterval(0.0, 1.0);
  CHECK(ramp.accepts(0.5));
  CHECK_FALSE(ramp.accepts(0.0));
  CHECK_FALSE(ramp.accepts(1.0));
  CHECK(ramp.describe("epsilon") == "0 < epsilon < 1");
  CHECK(OptionRule::halfOpen(0.0, 1.0).describe("f") == "0 <= f < 1");
  CHECK(OptionRule::halfOpen(0.0, 1.0).accepts(0.0));
  CHECK(OptionRule::atLeast(1.0).describe("gamma_margin") == "1 <= gamma_margin < inf");
  CHECK(OptionRule::any().describe("x") == "x finite");
}

TEST_CASE("optionProblems names the option, the value and the rule; unset optionals pass", "[options]") {
  MainJobOptions job;
  CHECK(optionProblems(job).empty());
  job.epsilon = 1.5;
  job.design.gamma_margin = std::numeric_limits<double>::infinity();
  job.verification.simulation.series_samples = 1;
  job.verification.duration = -2.0;
  const std::vector<OptionProblem> problems = optionProblems(job);
  REQUIRE(problems.size() == 4);  // in declaration order: design, epsilon, verification
  CHECK(problems[0].message() == "gamma_margin = inf: must satisfy 1 <= gamma_margin < inf");
  CHECK(problems[1].message() == "epsilon = 1.5: must satisfy 0 < epsilon < 1");
  CHECK(problems[2].message() == "series_samples = 1: must satisfy 2 <= series_samples < inf");
  CHECK(problems[3].message() == "duration = -2: must satisfy 0 < duration < inf");
}

TEST_CASE("the design's options list each field once, with its name", "[options]") {
  DesignOptions options;
  std::vector<std::string> names;
  DesignOptions::forEachOption(options, [&](const OptionInfo& info, auto&) { names.push_back(info.name); });
  CHECK(names == std::vector<std::string>{"placement", "method", "capacity_rows", "search_mode", "threads", "time_limit",
                                          "search_budget", "force", "gamma_margin", "epsilon"});
  // run binds --epsilon to MainJobOptions::epsilon (a fixed ramp), not to the design's start value.
  MainJobOptions job;
  std::size_t epsilons = 0;
  MainJobOptions::forEachOption(job, [&](const OptionInfo& info, auto& value) {
    if (std::string(info.name) != "epsilon") return;
    ++epsilons;
    CHECK(static_cast<const void*>(&value) == static_cast<const void*>(&job.epsilon));
  });
  CHECK(epsilons == 1);
}

TEST_CASE("generator options: the rules between options are problems of the same kind", "[options]") {
  NetworkGeneratorOptions options;
  options.buses = 4;
  options.extra_lines = 4;  // K4 has 6 edges: 3 chords beyond a spanning tree
  const std::vector<OptionProblem> problems = generatorOptionProblems(options);
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].message() == "extra_lines = 4: must satisfy extra_lines <= 3 (a simple graph on 4 buses)");
}
