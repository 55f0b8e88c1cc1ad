// The three tutorials, followed as a newcomer would: scripts/check-tutorials.sh runs every ```sh
// block of docs/tutorial-*.md in order from a scratch repository root with build/cedplan linked
// to the binary under test, and checks each block's exit code (0, or the `# exit N` it states).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "support/json_schema.hpp"

namespace {

using cedplan::testing::sourcePath;

struct ScriptRun {
  int exit_code = -1;
  std::string output;
};

ScriptRun checkTutorial(const std::string& tutorial) {
  const std::string log =
      (std::filesystem::temp_directory_path() / ("cedplan-tutorial-" + std::to_string(::getpid()) + ".log")).string();
  const std::string command = "bash '" + sourcePath("scripts/check-tutorials.sh") + "' '" + CEDPLAN_BINARY + "' '" +
                              sourcePath("docs/" + tutorial) + "' > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  ScriptRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  run.output = text.str();
  std::filesystem::remove(log);
  return run;
}

void requireFollowed(const std::string& tutorial) {
  const ScriptRun run = checkTutorial(tutorial);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  // "ok" with the blocks counted. scripts/setup.sh installs jq and python3, so a skip for a
  // missing tool means the set-up is broken: a failure here, not a warning.
  REQUIRE(run.output.rfind("ok   " + tutorial, 0) == 0);
}

}  // namespace

TEST_CASE("tutorial: design a new microgrid, followed end to end", "[cli][docs][tutorial]") {
  requireFollowed("tutorial-design.md");
}

TEST_CASE("tutorial: audit a network imported from MATPOWER, followed end to end", "[cli][docs][tutorial]") {
  requireFollowed("tutorial-audit-matpower.md");
}

TEST_CASE("tutorial: sweep candidate topologies in batch, followed end to end", "[cli][docs][tutorial]") {
  requireFollowed("tutorial-batch.md");
}

TEST_CASE("the tutorial checker fails a block that fails", "[cli][docs][tutorial]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("cedplan-tutorial-selftest-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path page = dir / "tutorial-broken.md";
  std::ofstream(page) << "# broken\n\n```sh\nbuild/cedplan validate does-not-exist.yaml\n```\n";
  const std::string command = "bash '" + sourcePath("scripts/check-tutorials.sh") + "' '" + CEDPLAN_BINARY + "' '" +
                              page.string() + "' > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  std::filesystem::remove_all(dir);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
}
