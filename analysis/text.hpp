#pragma once
// The analysis' names for core's one number text and CSV quoter (core/table.hpp).
#include "core/table.hpp"

namespace preylab::analysis {

using core::csv_field;
using core::number_text;

}  // namespace preylab::analysis
