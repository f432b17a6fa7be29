#include "stats/posthoc.hpp"

#include <vector>

namespace preylab::stats {

PosthocResult pairwise_permutation_tests(const BlockMatrix& blocks, const PosthocOptions& options) {
  PosthocResult result;
  result.adjust = options.adjust;
  // The complete blocks, as friedman_test uses them, so both stages see the same data.
  std::vector<Eigen::Index> complete;
  for (Eigen::Index i = 0; i < blocks.rows(); ++i) {
    if (blocks.row(i).array().isNaN().any()) {
      ++result.n_dropped;
    } else {
      complete.push_back(i);
    }
  }
  result.n_blocks = static_cast<int>(complete.size());
  if (blocks.cols() < 2) {
    result.status = Status::invalid_input;
    result.message = "need at least 2 treatments (columns)";
    return result;
  }
  if (complete.empty()) {
    result.status = Status::invalid_input;
    result.message = "no complete block";
    return result;
  }
  const auto n = static_cast<Eigen::Index>(complete.size());
  std::vector<double> raw;
  for (Eigen::Index a = 0; a < blocks.cols(); ++a) {
    for (Eigen::Index b = a + 1; b < blocks.cols(); ++b) {
      Sample column_a(n);
      Sample column_b(n);
      for (Eigen::Index r = 0; r < n; ++r) {
        column_a(r) = blocks(complete[static_cast<std::size_t>(r)], a);
        column_b(r) = blocks(complete[static_cast<std::size_t>(r)], b);
      }
      PosthocComparison comparison;
      comparison.a = static_cast<int>(a);
      comparison.b = static_cast<int>(b);
      comparison.test = paired_permutation_test(column_a, column_b, options.permutation);
      if (comparison.test.status != Status::ok && result.status == Status::ok) {
        result.status = comparison.test.status;
        result.message = comparison.test.message;
      }
      raw.push_back(comparison.test.p_value);
      result.comparisons.push_back(std::move(comparison));
    }
  }
  const auto adjusted = adjust_p_values(raw, options.adjust);
  for (std::size_t i = 0; i < adjusted.size(); ++i)
    result.comparisons[i].p_adjusted = adjusted[i];
  if (result.status == Status::ok && result.n_dropped > 0) {
    result.message =
        std::to_string(result.n_dropped) +
        (result.n_dropped == 1 ? " incomplete block dropped" : " incomplete blocks dropped");
  }
  return result;
}

}  // namespace preylab::stats
