// Times one paired permutation test of column 1 - column 2 of a headed two-column CSV, for the
// side-by-side with R coin and SciPy (compare_peers.sh). Usage: TABLE.csv B SEED
// (B = 0: exact). Prints "p_value method seconds" (wall time of the test only, not the read).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "stats/stats.hpp"

int main(int argc, char** argv) {
  using namespace preylab::stats;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s TABLE.csv B SEED\n", argv[0]);
    return 1;
  }
  std::ifstream in(argv[1]);
  const auto table = read_block_table(in);
  if (!table.ok || table.table.values.cols() < 2) {
    std::fprintf(stderr, "%s: %s\n", argv[1], table.error.c_str());
    return 2;
  }
  PermutationOptions options;
  const auto resamples = std::strtoull(argv[2], nullptr, 10);
  options.method = resamples == 0 ? PermutationMethod::exact : PermutationMethod::monte_carlo;
  options.resamples = resamples == 0 ? 1 : resamples;
  options.seed = std::strtoull(argv[3], nullptr, 10);
  options.max_exact_pairs = 50;
  const auto start = std::chrono::steady_clock::now();
  const auto r =
      paired_permutation_test(table.table.values.col(0), table.table.values.col(1), options);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::printf("%.10g %s %.6f\n", r.p_value, r.method.c_str(), elapsed.count());
  return r.status == Status::ok ? 0 : 2;
}
