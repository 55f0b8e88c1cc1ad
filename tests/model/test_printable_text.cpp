#include <catch2/catch.hpp>
#include <string>

#include "cedplan/model/printable_text.hpp"

using namespace cedplan;

TEST_CASE("unprintable code points: C0, DEL, C1, bidi controls, separators; letters and symbols are fine",
          "[printable]") {
  for (const char32_t c : {0x00u, 0x09u, 0x0Au, 0x0Du, 0x1Bu, 0x7Fu, 0x85u, 0x9Fu, 0x061Cu, 0x200Eu, 0x200Fu,
                           0x202Au, 0x202Eu, 0x2066u, 0x2069u, 0x2028u, 0x2029u})
    CHECK(isUnprintable(c));
  for (const char32_t c : {0x20u, 0x41u, 0x7Eu, 0xA0u, 0x3B3u, 0x2212u, 0x20ACu, 0x1F600u}) CHECK_FALSE(isUnprintable(c));
}

TEST_CASE("firstUnprintable finds the byte offset; escapeUnprintable writes \\uXXXX and \\xHH", "[printable]") {
  CHECK_FALSE(firstUnprintable("γMax ±1 ΔωCOM").has_value());
  const auto at = firstUnprintable("ok\xE2\x80\xAEx");
  REQUIRE(at.has_value());
  CHECK(at->offset == 2);
  CHECK(at->code == 0x202E);
  CHECK(codePointName(at->code) == "U+202E");
  CHECK(escapeUnprintable("a\x1b[0mb") == "a\\u001b[0mb");
  CHECK(escapeUnprintable("line\r\nnext") == "line\\u000d\\u000anext");
  CHECK(escapeUnprintable("\xC3") == "\\xc3");  // truncated sequence
  CHECK(escapeUnprintable("Δω") == "Δω");
  CHECK(utf8SequenceLength("\xF0\x9F\x98\x80", 0) == 4);
  CHECK(utf8SequenceLength("\xC0\x80", 0) == 0);  // overlong NUL
}
