// svg_writer: escaping, locale-independent numbers, element nesting. Expected strings by hand.
#include <catch2/catch.hpp>
#include <clocale>
#include <limits>

#include "cedplan/report/svg_writer.hpp"

using namespace cedplan;

TEST_CASE("escapeXml replaces the five markup characters and writes out control characters", "[report][svg]") {
  CHECK(escapeXml("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  CHECK(escapeXml("Δω γMax ±pmax") == "Δω γMax ±pmax");  // UTF-8 passes through
  // A hand-edited report (cedplan report) may hold ESC, NUL or a bidi override: written out.
  CHECK(escapeXml("bus\x1b[2J") == "bus\\u001b[2J");
  CHECK(escapeXml(std::string("a\0b", 3)) == "a\\u0000b");
  CHECK(escapeXml("id\xE2\x80\xAE" "evil") == "id\\u202eevil");
  CHECK(escapeXml("\xFF") == "\\xff");  // an ill-formed byte
  CHECK(escapeXml("") == "");
  CHECK(escapeXml("&amp;") == "&amp;amp;");  // already escaped text is escaped again, not trusted
}

TEST_CASE("formatNumber: fixed decimals, trailing zeros and negative zero dropped", "[report][svg]") {
  CHECK(formatNumber(1.5, 2) == "1.5");
  CHECK(formatNumber(2.0, 1) == "2");
  CHECK(formatNumber(1234.5678, 2) == "1234.57");
  CHECK(formatNumber(-0.0001, 2) == "0");  // rounds to -0.00 -> "0"
  CHECK(formatNumber(-3.26, 1) == "-3.3");
  CHECK(formatNumber(0.1 + 0.2, 3) == "0.3");
  CHECK(formatNumber(7.0, 0) == "7");
  CHECK(formatNumber(std::numeric_limits<double>::infinity(), 2) == "inf");
  CHECK(formatNumber(-std::numeric_limits<double>::infinity(), 2) == "-inf");
  CHECK(formatNumber(std::numeric_limits<double>::quiet_NaN(), 2) == "nan");
  CHECK(formatNumber(1e300, 1).size() == 301);  // no truncation of large values
}

TEST_CASE("formatSignificant: fixed in [1e-4, 1e6), scientific outside", "[report][svg]") {
  CHECK(formatSignificant(3.14159, 4) == "3.142");
  CHECK(formatSignificant(5.5, 4) == "5.5");
  CHECK(formatSignificant(-3.140606003115072, 4) == "-3.141");
  CHECK(formatSignificant(0.000123456, 3) == "0.000123");
  CHECK(formatSignificant(2.5e-7, 3) == "2.5e-07");
  CHECK(formatSignificant(1e6, 3) == "1e+06");
  CHECK(formatSignificant(0.0, 4) == "0");
  CHECK(formatSignificant(61.0, 4) == "61");
}

TEST_CASE("numbers do not follow the C locale", "[report][svg]") {
  // A German locale writes 1,5 with printf; the report must not. Skipped if the locale is absent.
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr) {
    CHECK(formatNumber(1.5, 2) == "1.5");
    CHECK(formatSignificant(2.5e-7, 3) == "2.5e-07");
  }
  std::setlocale(LC_NUMERIC, saved.c_str());
}

TEST_CASE("SvgWriter nests elements, escapes attributes and text, closes what is open", "[report][svg]") {
  SvgWriter svg(100, 50.26, "chart", "a <b>");
  svg.open("g", {{"class", "x"}});
  svg.element("line", {coordinate("x1", 1.04), coordinate("y1", 2.06)});
  svg.element("text", {{"data-id", "3\"4"}}, "P < pmax & γ");
  svg.title("tip");
  const std::string text = svg.finish();  // closes <g> and <svg>
  CHECK(text ==
        "<svg width=\"100\" height=\"50.3\" viewBox=\"0 0 100 50.3\" class=\"chart\" role=\"img\" "
        "aria-label=\"a &lt;b&gt;\">\n"
        "<g class=\"x\">\n"
        "<line x1=\"1\" y1=\"2.1\"/>\n"
        "<text data-id=\"3&quot;4\">P &lt; pmax &amp; γ</text>\n"
        "<title>tip</title>\n"
        "</g>\n"
        "</svg>\n");
  CHECK(text.find("xmlns") == std::string::npos);  // inline SVG: no namespace URL in the page
}

TEST_CASE("svgPoints writes x,y pairs with one decimal", "[report][svg]") {
  CHECK(svgPoints({{66, 218}, {304.04, 30.06}, {541.99, -0.01}}) == "66,218 304,30.1 542,0");
  CHECK(svgPoints({}) == "");
}
