#include "core/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace preylab::core {

std::string number_text(double value) {
  if (std::isnan(value))
    return "NA";
  if (std::isinf(value))
    return value > 0 ? "Inf" : "-Inf";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("NA");
}

std::string rounded_text(double value, int digits) {
  if (!std::isfinite(value))
    return number_text(value);
  // snprintf rather than std::format: "%.*g" is the exact rule R's signif/format and the
  // reports' readers know, and GCC 12 (Debian 12) ships no <format>.
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string finite_text(double value, int digits) {
  return std::isfinite(value) ? rounded_text(value, digits) : "NA";
}

std::string people_number(double value, int digits) {
  if (std::isinf(value))
    return value > 0 ? "∞" : "−∞";
  if (std::abs(value) < 1e-7)
    value = 0.0;
  std::string text = rounded_text(value, digits);
  if (!text.empty() && text.front() == '-')
    text = "−" + text.substr(1);  // a real minus sign for people
  return text;
}

std::string p_value_text(double p) {
  if (std::isnan(p))
    return "NaN";
  if (p < 2.220446e-16)
    return "< 2.2e-16";
  return rounded_text(p, 4);
}

std::string count_of(std::size_t n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + ' ' + (n == 1 ? singular : (plural.empty() ? singular + "s" : plural));
}

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace preylab::core
