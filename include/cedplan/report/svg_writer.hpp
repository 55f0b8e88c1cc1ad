#pragma once
// A small writer of inline SVG (and HTML) text: escaping, locale-independent number formatting
// and elements with attributes. Output depends only on the calls made, so the same drawing is
// the same bytes every time (no ids from addresses, no clocks).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cedplan {

// Text for an element body or an attribute value: & < > " ' become entities.
[[nodiscard]] std::string escapeXml(std::string_view text);

// Fixed notation with at most `max_decimals` decimals, trailing zeros dropped ("1.50" -> "1.5",
// "-0.0" -> "0"). Independent of the C++ and C locales. Non-finite values give "inf", "-inf", "nan".
[[nodiscard]] std::string formatNumber(double value, int max_decimals);

// A number for people: `significant` significant digits, fixed notation for 1e-4 <= |x| < 1e6,
// otherwise scientific ("2.5e-07"); the same locale independence and non-finite words.
[[nodiscard]] std::string formatSignificant(double value, int significant);

struct SvgAttribute {
  std::string name;
  std::string value;  // raw; escaped when written
};
using SvgAttributes = std::vector<SvgAttribute>;

// A coordinate or length attribute: one decimal is a tenth of a pixel, enough on screen and print.
[[nodiscard]] SvgAttribute coordinate(std::string name, double value);

// Builds an element tree as text. open()/close() nest; element() writes a leaf.
class SvgWriter {
 public:
  // <svg width height viewBox role="img" aria-label> with the given class; no xmlns (inline SVG
  // in HTML gets the SVG namespace from the parser, and the document then holds no URL at all).
  SvgWriter(double width, double height, std::string_view css_class, std::string_view label);

  void open(std::string_view tag, const SvgAttributes& attributes = {});
  void close();
  // <tag attrs>text</tag>, or <tag attrs/> when text is empty.
  void element(std::string_view tag, const SvgAttributes& attributes, std::string_view text = {});
  // <title>: the tooltip of the enclosing element.
  void title(std::string_view text);

  // The finished <svg>…</svg>; closes every open element.
  [[nodiscard]] std::string finish();

 private:
  std::string text_;
  std::vector<std::string> open_tags_;
};

// "x1,y1 x2,y2 …" for a polyline's points attribute, one decimal each.
[[nodiscard]] std::string svgPoints(const std::vector<std::pair<double, double>>& points);

}  // namespace cedplan
