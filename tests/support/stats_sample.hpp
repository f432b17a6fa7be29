#pragma once
// A stats::Sample from a list of values, for tests that write their data inline.
#include <vector>

#include "stats/common.hpp"

namespace preylab::test_support {

inline stats::Sample sample(const std::vector<double>& values) {
  stats::Sample s(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    s(static_cast<Eigen::Index>(i)) = values[i];
  return s;
}

}  // namespace preylab::test_support
