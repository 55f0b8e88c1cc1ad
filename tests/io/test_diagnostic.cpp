#include <catch2/catch.hpp>
#include <string>

#include "cedplan/io/diagnostic.hpp"

TEST_CASE("Diagnostic::format follows file:line:column: error: what (key 'k'): expected", "[io][diagnostic]") {
  const cedplan::Diagnostic d{"net.yaml", 12, 7, "unknown key 'Rr'", "buses[2].Rr", "expected one of id, kind"};
  CHECK(d.format() == "net.yaml:12:7: error: unknown key 'Rr' (key 'buses[2].Rr'): expected one of id, kind");
}

TEST_CASE("Diagnostic::format keeps its shape when the key holds quotes or control characters", "[io][diagnostic]") {
  const cedplan::Diagnostic d{"net.yaml", 1, 1, "unknown key", "it's\nodd", "remove it"};
  CHECK(d.format() == "net.yaml:1:1: error: unknown key (key 'it\\x27s\\u000aodd'): remove it");
}

TEST_CASE("InputError carries every diagnostic and lists them in what()", "[io][diagnostic]") {
  const cedplan::InputError error({{"a.yaml", 1, 2, "first", "k1", "rule 1"}, {"a.yaml", 3, 4, "second", "k2", "rule 2"}});
  REQUIRE(error.diagnostics().size() == 2);
  const std::string what = error.what();
  CHECK(what.find("a.yaml:1:2: error: first (key 'k1'): rule 1") != std::string::npos);
  CHECK(what.find("a.yaml:3:4: error: second (key 'k2'): rule 2") != std::string::npos);
}
