#pragma once
// Locale-independent number text and CSV quoting for tables and results.
#include <string>

namespace preylab::analysis {

// Shortest round-trip text of a double ("0.05", "1e-07"); "NA" for NaN/inf (R's missing value).
[[nodiscard]] std::string number_text(double value);
// RFC 4180 field: quoted (with doubled quotes) when it holds a comma, quote or line break.
[[nodiscard]] std::string csv_field(const std::string& text);

}  // namespace preylab::analysis
