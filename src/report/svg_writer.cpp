#include "cedplan/report/svg_writer.hpp"

#include "cedplan/model/printable_text.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace cedplan {

namespace {

std::string nonFiniteWord(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

void appendAttributes(std::string& out, const SvgAttributes& attributes) {
  for (const SvgAttribute& a : attributes) {
    out += ' ';
    out += a.name;
    out += "=\"";
    out += escapeXml(a.value);
    out += '"';
  }
}

}  // namespace

std::string escapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : escapeUnprintable(text)) {  // no control character or bidi override reaches the page
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string formatNumber(double value, int max_decimals) {
  if (!std::isfinite(value)) return nonFiniteWord(value);
  std::array<char, 400> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::fixed,
                                    std::clamp(max_decimals, 0, 17));
  std::string text(buffer.data(), result.ptr);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

std::string formatSignificant(double value, int significant) {
  if (!std::isfinite(value)) return nonFiniteWord(value);
  if (value == 0.0) return "0";
  const double magnitude = std::fabs(value);
  if (magnitude >= 1e-4 && magnitude < 1e6) {
    const int digits_before = static_cast<int>(std::floor(std::log10(magnitude))) + 1;
    return formatNumber(value, std::max(0, significant - digits_before));
  }
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::scientific, std::max(0, significant - 1));
  std::string text(buffer.data(), result.ptr);
  // Trim the mantissa's trailing zeros: "2.50e-07" -> "2.5e-07".
  const std::size_t e = text.find('e');
  std::string mantissa = text.substr(0, e);
  if (mantissa.find('.') != std::string::npos) {
    while (mantissa.back() == '0') mantissa.pop_back();
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  return mantissa + text.substr(e);
}

SvgAttribute coordinate(std::string name, double value) { return {std::move(name), formatNumber(value, 1)}; }

SvgWriter::SvgWriter(double width, double height, std::string_view css_class, std::string_view label) {
  text_ = "<svg";
  appendAttributes(text_, {coordinate("width", width),
                           coordinate("height", height),
                           {"viewBox", "0 0 " + formatNumber(width, 1) + " " + formatNumber(height, 1)},
                           {"class", std::string(css_class)},
                           {"role", "img"},
                           {"aria-label", std::string(label)}});
  text_ += ">\n";
  open_tags_.push_back("svg");
}

void SvgWriter::open(std::string_view tag, const SvgAttributes& attributes) {
  text_ += '<';
  text_ += tag;
  appendAttributes(text_, attributes);
  text_ += ">\n";
  open_tags_.emplace_back(tag);
}

void SvgWriter::close() {
  if (open_tags_.empty()) return;
  text_ += "</" + open_tags_.back() + ">\n";
  open_tags_.pop_back();
}

void SvgWriter::element(std::string_view tag, const SvgAttributes& attributes, std::string_view text) {
  text_ += '<';
  text_ += tag;
  appendAttributes(text_, attributes);
  if (text.empty()) {
    text_ += "/>\n";
    return;
  }
  text_ += '>';
  text_ += escapeXml(text);
  text_ += "</";
  text_ += tag;
  text_ += ">\n";
}

void SvgWriter::title(std::string_view text) { element("title", {}, text); }

std::string SvgWriter::finish() {
  while (!open_tags_.empty()) close();
  return std::move(text_);
}

std::string svgPoints(const std::vector<std::pair<double, double>>& points) {
  std::string out;
  out.reserve(points.size() * 12);
  for (const auto& [x, y] : points) {
    if (!out.empty()) out += ' ';
    out += formatNumber(x, 1);
    out += ',';
    out += formatNumber(y, 1);
  }
  return out;
}

}  // namespace cedplan
