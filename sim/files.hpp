#pragma once
// The simulator's names for core's file helpers (core/files.hpp, their one home).
#include "core/files.hpp"

namespace preylab::sim {

using core::read_file;
using core::remove_leftover_temporaries;
using core::replace_file_atomically;
using core::write_file_atomically;

}  // namespace preylab::sim
