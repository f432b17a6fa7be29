// Times one paired permutation test of column 1 - column 2 of a headed two-column CSV, for the
// side-by-side with R coin and SciPy (compare_peers.sh). Usage: TABLE.csv B SEED
// (B = 0: exact). Prints "p_value method seconds" (wall time of the test only, not the read).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "core/csv.hpp"
#include "stats/stats.hpp"

int main(int argc, char** argv) {
  using namespace preylab::stats;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s TABLE.csv B SEED\n", argv[0]);
    return 1;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto table = preylab::core::parse_number_table(bytes, argv[1]);
  if (!table || table->columns.size() < 2) {
    std::fprintf(stderr, "%s\n",
                 table ? "need two columns" : table.errors().front().to_string().c_str());
    return 2;
  }
  Sample a(static_cast<Eigen::Index>(table->rows.size()));
  Sample b(a.size());
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    a(static_cast<Eigen::Index>(r)) = table->rows[r][0];
    b(static_cast<Eigen::Index>(r)) = table->rows[r][1];
  }
  PermutationOptions options;
  const auto resamples = std::strtoull(argv[2], nullptr, 10);
  options.method = resamples == 0 ? PermutationMethod::exact : PermutationMethod::monte_carlo;
  options.resamples = resamples == 0 ? 1 : resamples;
  options.seed = std::strtoull(argv[3], nullptr, 10);
  options.max_exact_pairs = 50;
  const auto start = std::chrono::steady_clock::now();
  const auto r = paired_permutation_test(a, b, options);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::printf("%.10g %s %.6f\n", r.p_value, r.method.c_str(), elapsed.count());
  return r.status == Status::ok ? 0 : 2;
}
