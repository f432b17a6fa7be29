#pragma once
// The analysis' names for core's number texts and CSV quoter (core/table.hpp).
#include "core/table.hpp"

namespace preylab::analysis {

using core::csv_field;
using core::number_text;
using core::people_number;

}  // namespace preylab::analysis
