#pragma once
// Pairwise paired permutation tests over all treatment pairs of a block matrix, adjusted for
// multiplicity (Holm by default), as the thesis ran them after a significant Friedman test.
#include <string>
#include <vector>

#include "stats/adjust.hpp"
#include "stats/permutation.hpp"

namespace preylab::stats {

struct PosthocOptions {
  PermutationOptions permutation;  // alternative, method, resamples, seed (same seed every pair)
  AdjustMethod adjust = AdjustMethod::holm;
};

struct PosthocComparison {
  int a = 0;  // column index; the difference is column a - column b
  int b = 0;
  PermutationResult test;
  double p_adjusted = 0.0;
};

struct PosthocResult {
  Status status = Status::ok;
  std::string message;
  AdjustMethod adjust = AdjustMethod::holm;
  int n_blocks = 0;   // complete blocks used (the same blocks as friedman_test)
  int n_dropped = 0;  // blocks with a missing cell
  std::vector<PosthocComparison> comparisons;  // pairs (0,1), (0,2), ..., (k-2,k-1)
};

// Pairs in column order (a < b); the alternative applies to column a - column b.
[[nodiscard]] PosthocResult pairwise_permutation_tests(const BlockMatrix& blocks,
                                                       const PosthocOptions& options = {});

}  // namespace preylab::stats
