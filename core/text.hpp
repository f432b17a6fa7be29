#pragma once
// The one home of the tool's number and word texts: data files, terminal output, HTML and
// figure labels all format numbers through these functions (docs/formats.md, "Tidy tables").
// A caller that needs another spelling of NaN or infinity (R's "NaN" in `stats`, "NA" in HTML
// tables) chooses it before calling rounded_text, never with a private printf.
#include <cstddef>
#include <string>
#include <string_view>

namespace preylab::core {

// Locale-independent shortest round-trip text of a double ("0.05", "1e-07"); "NA" for NaN and
// "Inf"/"-Inf" for infinities (R's read.csv and pandas.read_csv read all three). For data files.
[[nodiscard]] std::string number_text(double value);
// Text a person reads: `digits` significant digits, as C's "%.*g" ("7.672" for
// 7.672400669812757); NA / Inf as number_text. For terminal output and HTML, never for data files.
[[nodiscard]] std::string rounded_text(double value, int digits = 4);
// rounded_text for a finite value, "NA" for NaN and for infinities alike: the reports' tables
// and the validation's reasons, where no value is unbounded.
[[nodiscard]] std::string finite_text(double value, int digits = 4);
// rounded_text as a sentence shows it: a real minus sign (−), ∞ / −∞ for unbounded interval ends,
// "NA" for NaN, and 0 for |value| < 1e-7 (an interval end found by bisection next to 0). The
// one number text of verdict sentences, report captions and figure labels.
[[nodiscard]] std::string people_number(double value, int digits = 3);
// A p-value as R's format.pval prints it with 4 significant digits: "< 2.2e-16" below the
// double's machine epsilon, "NaN" for an undefined test, rounded_text otherwise.
[[nodiscard]] std::string p_value_text(double p);

// "1 warning", "2 warnings"; `plural` when it is not the singular plus "s". For messages,
// headings and summaries: never "warning(s)".
[[nodiscard]] std::string count_of(std::size_t n, const std::string& singular,
                                   const std::string& plural = "");

// Text for HTML and SVG, in element content and in attributes quoted either way.
[[nodiscard]] std::string html_escape(std::string_view text);

}  // namespace preylab::core
