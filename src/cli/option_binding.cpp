#include "option_binding.hpp"

#include <algorithm>

#include "cli_support.hpp"

namespace cedplan::cli {

std::string flagOf(const std::string& option, bool negated) {
  std::string flag = (negated ? "--no-" : "--") + option;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

void throwOnProblems(const std::vector<OptionProblem>& problems) {
  if (problems.empty()) return;
  const OptionProblem& p = problems.front();
  std::string option = p.option;
  const std::size_t bracket = option.find('[');
  throw UsageError(flagOf(option.substr(0, bracket)) + (bracket == std::string::npos ? "" : option.substr(bracket)) +
                   " = " + p.value + ": must satisfy " + p.rule);
}

}  // namespace cedplan::cli
