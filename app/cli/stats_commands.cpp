// `preylab stats friedman | permutation | posthoc | adjust | floor`: the study's statistics
// (docs/method.md §7) on a block table. Text output follows GNU R's layout; --json gives the
// stable fields documented in docs/statistics.md. Results go to stdout, problems to stderr.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "core/sha256.hpp"
#include "core/table.hpp"
#include "core/version.hpp"
#include "stats/stats.hpp"

namespace preylab::app {
namespace {

using nlohmann::ordered_json;

using core::kJsonSchemaVersion;
using core::p_value_text;
using core::tool_version;

// R's print of a number: core::rounded_text with NaN spelled as R prints it.
std::string sig(double value, int digits) {
  return std::isnan(value) ? "NaN" : core::rounded_text(value, digits);
}

ordered_json number_json(double value) {
  if (!std::isfinite(value))
    return nullptr;
  return value;
}

// Long (tidy) form: one row per observation; --block names the block column(s), --treatment
// the treatment column and --value the measured one (as `export --table runs` writes them).
struct LongForm {
  std::vector<std::string> block;
  std::string treatment;
  std::string value;
  [[nodiscard]] bool given() const {
    return !block.empty() || !treatment.empty() || !value.empty();
  }
};

// A block table as the tests take it: treatment names, block ids and the blocks x treatments
// matrix (NaN = missing). Read here, at the caller: stats/ takes matrices, core/ reads CSV.
struct BlockTable {
  std::vector<std::string> treatments;
  std::vector<std::string> block_ids;
  stats::BlockMatrix values;
};

stats::BlockMatrix matrix_of(const std::vector<std::vector<double>>& rows, std::size_t columns) {
  stats::BlockMatrix values(static_cast<Eigen::Index>(rows.size()),
                            static_cast<Eigen::Index>(columns));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < columns; ++c)
      values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  }
  return values;
}

// An input error of the table: its diagnostic (file:line) and a hint, exit 2.
[[noreturn]] void reject(const core::Diagnostic& error, const std::string& hint = "") {
  throw CommandFailure(kExitInputRejected, error.to_string() + hint);
}

struct LoadedTable {
  std::string path;
  std::string sha256;
  LongForm form;
  BlockTable table;
};

std::size_t find_column(const std::vector<std::string>& header, const std::string& name,
                        const std::string& path, const char* option) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) {
    throw CommandFailure(kExitInputRejected, path + ":1: " + option + ": no column '" + name +
                                                 "' (columns: " + joined(header) + ")");
  }
  return static_cast<std::size_t>(it - header.begin());
}

BlockTable pivot_long_form(const std::string& bytes, const std::string& path,
                           const LongForm& form) {
  if (form.block.empty() || form.treatment.empty() || form.value.empty()) {
    throw CommandFailure(kExitUsage,
                         "long form needs all of --block, --treatment and --value (e.g. --block "
                         "instance_id --treatment strategy --value efficiency_prey_per_duty_h)");
  }
  const auto read = core::parse_csv(bytes, path);
  if (!read)
    reject(read.errors().front());
  const auto& header = read->header;
  std::vector<std::size_t> block_columns;
  for (const auto& b : form.block)
    block_columns.push_back(find_column(header, b, path, "--block"));
  const std::size_t treatment_column = find_column(header, form.treatment, path, "--treatment");
  const std::size_t value_column = find_column(header, form.value, path, "--value");
  std::vector<std::string> block_ids;
  std::map<std::string, std::size_t> block_index;
  std::set<std::string> treatment_names;
  for (const auto& row : read->rows)
    treatment_names.insert(row[treatment_column]);
  BlockTable table;
  table.treatments.assign(treatment_names.begin(), treatment_names.end());
  std::vector<std::vector<double>> values;
  std::vector<std::vector<int>> lines;  // where each cell came from, for duplicate errors
  for (std::size_t r = 0; r < read->rows.size(); ++r) {
    const auto& row = read->rows[r];
    const int line = read->lines[r];
    std::string key;
    for (std::size_t c : block_columns)
      key += (key.empty() ? "" : "|") + row[c];
    auto [it, added] = block_index.try_emplace(key, block_ids.size());
    if (added) {
      block_ids.push_back(key);
      values.emplace_back(table.treatments.size(), std::nan(""));
      lines.emplace_back(table.treatments.size(), 0);
    }
    const auto t = static_cast<std::size_t>(
        std::find(table.treatments.begin(), table.treatments.end(), row[treatment_column]) -
        table.treatments.begin());
    const std::string& text = row[value_column];
    const std::optional<double> value = core::number_field(text);
    if (!value) {
      reject({core::Severity::error,
              {path, line, 0},
              "bad-number",
              form.value + " '" + text + "' is not a number (empty or NA mean missing)"});
    }
    if (lines[it->second][t] != 0) {
      throw CommandFailure(
          kExitInputRejected,
          path + ":" + std::to_string(line) + ": block '" + key + "' has a second " +
              form.treatment + " '" + row[treatment_column] + "' (first on line " +
              std::to_string(lines[it->second][t]) +
              "); keep one source and setup (export --source/--setup) or add block columns "
              "(--block a,b)");
    }
    lines[it->second][t] = line;
    values[it->second][t] = *value;
  }
  if (values.empty())
    throw CommandFailure(kExitInputRejected, path + ":1: no rows after the header");
  table.block_ids = std::move(block_ids);
  table.values = matrix_of(values, table.treatments.size());
  return table;
}

// The block table from a file or stdin ("-"): wide (a column per treatment) or, with
// --block/--treatment/--value, long form.
LoadedTable load_table(const std::string& path, const LongForm& form) {
  const std::string bytes = read_input(path);
  LoadedTable loaded;
  loaded.path = is_stdout(path) ? "stdin" : path;
  loaded.sha256 = core::sha256_hex(bytes);
  loaded.form = form;
  if (form.given()) {
    loaded.table = pivot_long_form(bytes, loaded.path, form);
    return loaded;
  }
  auto parsed = core::parse_number_table(bytes, loaded.path);
  if (!parsed) {
    reject(parsed.errors().front(),
           " (a long table such as `export --table runs` needs --block, --treatment and --value)");
  }
  loaded.table.treatments = std::move(parsed->columns);
  loaded.table.block_ids = std::move(parsed->row_ids);
  loaded.table.values = matrix_of(parsed->rows, loaded.table.treatments.size());
  return loaded;
}

ordered_json provenance(const LoadedTable* table, ordered_json parameters) {
  ordered_json out{{"tool", tool_version()}};
  if (table != nullptr) {
    out["input"] = {{"path", table->path}, {"sha256", table->sha256}};
    // How a long table was read, so the result can be reproduced from the same file.
    if (table->form.given()) {
      out["input"]["block"] = table->form.block;
      out["input"]["treatment"] = table->form.treatment;
      out["input"]["value"] = table->form.value;
    }
  }
  out["parameters"] = std::move(parameters);
  return out;
}

void print_json(const ordered_json& document) {
  std::cout << document.dump(2) << '\n';
}

int column_index(const BlockTable& table, const std::string& name) {
  for (std::size_t i = 0; i < table.treatments.size(); ++i) {
    if (table.treatments[i] == name)
      return static_cast<int>(i);
  }
  std::string known;
  for (const auto& t : table.treatments)
    known += (known.empty() ? "" : ", ") + t;
  throw CommandFailure(kExitInputRejected, "no column '" + name + "' (columns: " + known + ")");
}

// Stops with exit code 2 for results that carry no usable answer; `undefined` results are
// printed (with their NaN statistic) and are not failures.
void check_status(stats::Status status, const std::string& message) {
  if (status == stats::Status::invalid_input || status == stats::Status::infeasible) {
    throw CommandFailure(kExitInputRejected, message);
  }
}

stats::Alternative parse_alternative(const std::string& text) {
  auto alternative = stats::alternative_from_string(text);
  if (!alternative)
    throw CommandFailure(kExitUsage, "unknown alternative '" + text + "'");
  return *alternative;
}

stats::AdjustMethod parse_adjust(const std::string& text) {
  auto method = stats::adjust_method_from_string(text);
  if (!method || *method == stats::AdjustMethod::holm_sidak) {
    throw CommandFailure(kExitUsage,
                         "unknown adjustment '" + text + "' (holm|hochberg|bonferroni)");
  }
  return *method;
}

std::string alternative_sentence(stats::Alternative alternative) {
  switch (alternative) {
    case stats::Alternative::greater:
      return "true mean difference is greater than 0";
    case stats::Alternative::less:
      return "true mean difference is less than 0";
    case stats::Alternative::two_sided:
      return "true mean difference is not equal to 0";
  }
  return "";
}

// ---- friedman -------------------------------------------------------------------------------

struct FriedmanCli {
  std::string table;
  LongForm form;
  bool exact = false;
  bool json = false;
  bool quiet = false;  // one vocabulary: the tests print no notes to silence
};

void run_friedman(const FriedmanCli& o) {
  const auto loaded = load_table(o.table, o.form);
  stats::FriedmanOptions options;
  options.method = o.exact ? stats::FriedmanMethod::exact : stats::FriedmanMethod::chi_square;
  const auto r = stats::friedman_test(loaded.table.values, options);
  check_status(r.status, r.message);
  const auto floor = stats::design_floor(r.n_blocks, r.k);
  if (o.json) {
    ordered_json rank_sums = ordered_json::object();
    for (int j = 0; j < r.k; ++j) {
      rank_sums[loaded.table.treatments[static_cast<std::size_t>(j)]] =
          number_json(r.rank_sums.size() > j ? r.rank_sums(j) : std::nan(""));
    }
    print_json(
        {{"schema_version", kJsonSchemaVersion},
         {"test", "friedman"},
         {"statistic", number_json(r.statistic)},
         {"df", r.df},
         {"p_value", number_json(r.p_value)},
         {"n_blocks", r.n_blocks},
         {"n_dropped", r.n_dropped},
         {"k", r.k},
         {"ties_corrected", r.ties_corrected},
         {"method", r.method},
         {"kendall_w", number_json(r.kendall_w)},
         {"status", std::string(stats::to_string(r.status))},
         {"message", r.message},
         {"p_chi_square", number_json(r.p_chi_square)},
         {"statistic_uncorrected", number_json(r.statistic_uncorrected)},
         {"rank_sums", rank_sums},
         {"iman_davenport",
          {{"f", number_json(r.iman_davenport_f)},
           {"df1", r.iman_davenport_df1},
           {"df2", r.iman_davenport_df2},
           {"p_value", number_json(r.iman_davenport_p)},
           {"from", "uncorrected chi-squared"}}},
         {"floor_p", number_json(o.exact ? floor.friedman_exact_floor : floor.friedman_floor)},
         {"provenance", provenance(&loaded, {{"exact", o.exact}})}});
    return;
  }
  std::cout << "\n\tFriedman rank sum test" << (o.exact ? " (exact conditional p-value)" : "")
            << "\n\ndata:  " << loaded.path << "\n";
  std::cout << "Friedman chi-squared = " << sig(r.statistic, 5) << ", df = " << sig(r.df, 5)
            << ", p-value = " << p_value_text(r.p_value) << "\n\n";
  if (r.status == stats::Status::undefined)
    std::cout << "note: " << r.message << "\n";
  std::cout << "blocks: " << r.n_blocks << " used, " << r.n_dropped
            << " dropped (incomplete); treatments: " << r.k << "\n";
  std::cout << "rank sums:";
  for (int j = 0; j < r.k && j < r.rank_sums.size(); ++j) {
    std::cout << ' ' << loaded.table.treatments[static_cast<std::size_t>(j)] << '='
              << sig(r.rank_sums(j), 6);
  }
  std::cout << "\nties corrected: " << (r.ties_corrected ? "yes" : "no (no ties)")
            << "; uncorrected chi-squared = " << sig(r.statistic_uncorrected, 5) << "\n";
  std::cout << "Kendall's W = " << sig(r.kendall_w, 4) << "\n";
  std::cout << "Iman-Davenport F (from the uncorrected chi-squared) = "
            << sig(r.iman_davenport_f, 5) << ", df = " << sig(r.iman_davenport_df1, 5) << ", "
            << sig(r.iman_davenport_df2, 5) << ", p-value = " << p_value_text(r.iman_davenport_p)
            << "\n";
  if (o.exact)
    std::cout << "asymptotic chi-squared p-value = " << p_value_text(r.p_chi_square) << "\n";
  const double floor_p = o.exact ? floor.friedman_exact_floor : floor.friedman_floor;
  std::cout << "smallest attainable p-value with this design = " << p_value_text(floor_p)
            << (floor_p > 0.05 ? " (cannot reach alpha = 0.05)" : "") << "\n";
}

// ---- permutation ----------------------------------------------------------------------------

struct PermutationCli {
  std::string table;
  LongForm form;
  std::string a;
  std::string b;
  std::string alternative = "greater";
  std::string adjust = "holm";
  bool exact = false;
  std::uint64_t resamples = 0;
  std::uint64_t seed = 1;  // every command's --seed defaults to 1 (README, Shared options)
  bool json = false;
  bool quiet = false;  // one vocabulary: the tests print no notes to silence
  CLI::Option* resamples_option = nullptr;
};

stats::PermutationOptions permutation_options(const PermutationCli& o) {
  stats::PermutationOptions options;
  options.alternative = parse_alternative(o.alternative);
  if (o.exact) {
    options.method = stats::PermutationMethod::exact;
  } else if (o.resamples_option != nullptr && o.resamples_option->count() > 0) {
    options.method = stats::PermutationMethod::monte_carlo;
    options.resamples = o.resamples;
  }
  options.seed = o.seed;
  return options;
}

ordered_json permutation_json(const stats::PermutationResult& r) {
  return {{"statistic", number_json(r.statistic)},
          {"p_value", number_json(r.p_value)},
          {"alternative", std::string(stats::to_string(r.alternative))},
          {"method", r.method},
          {"n_pairs", r.n_pairs},
          {"resamples", r.resamples},
          {"ci_low", number_json(r.ci_low)},
          {"ci_high", number_json(r.ci_high)},
          {"floor_p", number_json(r.floor_p)},
          {"algorithm", r.algorithm},
          {"seed", r.method == "monte-carlo" ? ordered_json(r.seed) : ordered_json(nullptr)},
          {"positive_sum", number_json(r.positive_sum)},
          {"n_zero", r.n_zero},
          {"count_extreme", r.count_extreme}};
}

void run_permutation(const PermutationCli& o) {
  const auto loaded = load_table(o.table, o.form);
  const int a = column_index(loaded.table, o.a);
  const int b = column_index(loaded.table, o.b);
  // Pairs with both cells present.
  std::vector<double> xs;
  std::vector<double> ys;
  int dropped = 0;
  for (Eigen::Index r = 0; r < loaded.table.values.rows(); ++r) {
    const double x = loaded.table.values(r, a);
    const double y = loaded.table.values(r, b);
    if (std::isnan(x) || std::isnan(y)) {
      ++dropped;
      continue;
    }
    xs.push_back(x);
    ys.push_back(y);
  }
  const auto n = static_cast<Eigen::Index>(xs.size());
  const stats::Sample x = Eigen::Map<const stats::Sample>(xs.data(), n);
  const stats::Sample y = Eigen::Map<const stats::Sample>(ys.data(), n);
  const auto r = stats::paired_permutation_test(x, y, permutation_options(o));
  check_status(r.status, r.message);
  if (o.json) {
    auto document = permutation_json(r);
    document["n_dropped"] = dropped;
    document["a"] = o.a;
    document["b"] = o.b;
    ordered_json out{{"schema_version", kJsonSchemaVersion}, {"test", "paired-permutation"}};
    out.update(document);
    out["provenance"] = provenance(&loaded, {{"a", o.a},
                                             {"b", o.b},
                                             {"alternative", o.alternative},
                                             {"exact", o.exact},
                                             {"resamples", r.resamples},
                                             {"seed", o.seed}});
    print_json(out);
    return;
  }
  const bool mc = r.method == "monte-carlo";
  std::cout << "\n\t" << (mc ? "Approximative (Monte Carlo)" : "Exact")
            << " paired permutation test (sign flips of the differences)\n\n";
  std::cout << "data:  " << o.a << " and " << o.b << " (" << r.n_pairs << " pairs, " << r.n_zero
            << " zero differences, " << dropped << " incomplete dropped)\n";
  std::cout << "S = " << sig(r.statistic, 5) << ", T+ = " << sig(r.positive_sum, 5)
            << ", p-value = " << p_value_text(r.p_value) << "\n";
  std::cout << "alternative hypothesis: " << alternative_sentence(r.alternative) << "\n";
  if (mc) {
    std::cout << "resamples = " << r.resamples << ", seed = " << r.seed << "\n";
    std::cout << "99 percent confidence interval (Clopper-Pearson):\n " << sig(r.ci_low, 5) << ' '
              << sig(r.ci_high, 5) << "\n";
  } else {
    std::cout << "method: exact over 2^" << r.n_pairs << " sign vectors (" << r.algorithm << ")\n";
  }
  std::cout << "smallest attainable p-value = " << p_value_text(r.floor_p)
            << (r.floor_p > 0.05 ? " (cannot reach alpha = 0.05)" : "") << "\n";
}

// ---- posthoc --------------------------------------------------------------------------------

void run_posthoc(const PermutationCli& o) {
  const auto loaded = load_table(o.table, o.form);
  stats::PosthocOptions options;
  options.permutation = permutation_options(o);
  options.adjust = parse_adjust(o.adjust);
  const auto r = stats::pairwise_permutation_tests(loaded.table.values, options);
  check_status(r.status, r.message);
  const int m = static_cast<int>(r.comparisons.size());
  const auto& names = loaded.table.treatments;
  // The most favourable raw floor over the comparisons.
  double raw_floor = 1.0;
  for (const auto& c : r.comparisons)
    raw_floor = std::min(raw_floor, c.test.floor_p);
  const double adjusted_floor = stats::adjusted_floor_p(raw_floor, m, options.adjust);
  if (o.json) {
    ordered_json comparisons = ordered_json::array();
    for (const auto& c : r.comparisons) {
      ordered_json item{{"a", names[static_cast<std::size_t>(c.a)]},
                        {"b", names[static_cast<std::size_t>(c.b)]},
                        {"statistic", number_json(c.test.statistic)},
                        {"p_value", number_json(c.test.p_value)},
                        {"p_adjusted", number_json(c.p_adjusted)}};
      item["details"] = permutation_json(c.test);
      comparisons.push_back(std::move(item));
    }
    print_json({{"schema_version", kJsonSchemaVersion},
                {"test", "posthoc"},
                {"adjust", std::string(stats::to_string(r.adjust))},
                {"alternative", o.alternative},
                {"n_blocks", r.n_blocks},
                {"n_dropped", r.n_dropped},
                {"adjusted_floor_p", number_json(adjusted_floor)},
                {"comparisons", comparisons},
                {"provenance", provenance(&loaded, {{"alternative", o.alternative},
                                                    {"adjust", o.adjust},
                                                    {"exact", o.exact},
                                                    {"seed", o.seed}})}});
    return;
  }
  std::cout << "\n\tPairwise paired permutation tests (" << o.alternative << ": a - b)\n\n";
  std::cout << "data:  " << loaded.path << " (" << r.n_blocks << " blocks, " << r.n_dropped
            << " incomplete dropped)\n\n";
  std::printf("%-16s %-16s %12s %10s %10s  %s\n", "a", "b", "statistic", "p.value", "p.adjusted",
              "method");
  for (const auto& c : r.comparisons) {
    std::printf("%-16s %-16s %12s %10s %10s  %s\n", names[static_cast<std::size_t>(c.a)].c_str(),
                names[static_cast<std::size_t>(c.b)].c_str(), sig(c.test.statistic, 6).c_str(),
                p_value_text(c.test.p_value).c_str(), p_value_text(c.p_adjusted).c_str(),
                c.test.method.c_str());
  }
  std::fflush(stdout);
  std::cout << "\nP value adjustment method: " << stats::to_string(r.adjust) << "\n";
  std::cout << "smallest attainable adjusted p-value = " << p_value_text(adjusted_floor)
            << (adjusted_floor > 0.05 ? " (this design cannot reach alpha = 0.05)" : "") << "\n";
}

// ---- adjust ---------------------------------------------------------------------------------

struct AdjustCli {
  std::string method = "holm";
  std::vector<double> p_values;
  bool json = false;
  bool quiet = false;  // one vocabulary: the tests print no notes to silence
};

void run_adjust(const AdjustCli& o) {
  const auto method = parse_adjust(o.method);
  for (double p : o.p_values) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw CommandFailure(kExitInputRejected, "p-values must lie in [0, 1], got " + sig(p, 6));
    }
  }
  const auto adjusted = stats::adjust_p_values(o.p_values, method);
  if (o.json) {
    ordered_json values = ordered_json::array();
    for (double p : adjusted)
      values.push_back(number_json(p));
    print_json(
        {{"schema_version", kJsonSchemaVersion},
         {"method", std::string(stats::to_string(method))},
         {"adjusted", values},
         {"provenance", provenance(nullptr, {{"method", o.method}, {"input", o.p_values}})}});
    return;
  }
  // R prints the vector: [1] 0.010 0.018 ...
  std::cout << "[1]";
  for (double p : adjusted)
    std::cout << ' ' << sig(p, 7);
  std::cout << "\n";
}

// ---- floor ----------------------------------------------------------------------------------

struct FloorCli {
  int pairs = 0;
  int k = 3;
  double alpha = 0.05;
  std::string alternative = "greater";
  std::string adjust = "holm";
  bool json = false;
  bool quiet = false;  // one vocabulary: the tests print no notes to silence
};

void run_floor(const FloorCli& o) {
  const auto alternative = parse_alternative(o.alternative);
  const auto method = parse_adjust(o.adjust);
  if (o.pairs < 1 || o.k < 2)
    throw CommandFailure(kExitUsage, "need --pairs >= 1 and --k >= 2");
  const auto f = stats::design_floor(o.pairs, o.k, o.alpha, alternative, method);
  if (o.json) {
    print_json({{"schema_version", kJsonSchemaVersion},
                {"n_pairs", f.n_pairs},
                {"k", f.k},
                {"m_comparisons", f.m_comparisons},
                {"alpha", f.alpha},
                {"alternative", o.alternative},
                {"adjust", std::string(stats::to_string(method))},
                {"friedman_floor_p", f.friedman_floor},
                {"friedman_exact_floor_p", f.friedman_exact_floor},
                {"permutation_floor_p", f.permutation_floor},
                {"permutation_adjusted_floor_p", f.permutation_adjusted_floor},
                {"friedman_can_reach_alpha", f.friedman_can_reach_alpha},
                {"pairwise_can_reach_alpha", f.pairwise_can_reach_alpha},
                {"min_pairs_pairwise", f.min_pairs_pairwise},
                {"min_blocks_friedman", f.min_blocks_friedman},
                {"provenance", provenance(nullptr, {})}});
    return;
  }
  std::cout << "design: " << f.n_pairs << " blocks x " << f.k << " treatments, " << f.m_comparisons
            << " pairwise comparisons, alpha = " << sig(f.alpha, 4) << "\n";
  std::cout << "Friedman (chi-squared) smallest p = " << p_value_text(f.friedman_floor)
            << "; exact = " << p_value_text(f.friedman_exact_floor)
            << "; reaches alpha from n = " << f.min_blocks_friedman << "\n";
  std::cout << "paired permutation (" << o.alternative
            << ") smallest p = " << p_value_text(f.permutation_floor) << "; after "
            << stats::to_string(method) << " over " << f.m_comparisons << " = "
            << p_value_text(f.permutation_adjusted_floor) << "\n";
  std::cout << "pairwise comparisons " << (f.pairwise_can_reach_alpha ? "can" : "can never")
            << " reach alpha; smallest N = " << f.min_pairs_pairwise << "\n";
}

}  // namespace

void add_stats_commands(CLI::App& app) {
  auto* stats_cmd = app.add_subcommand(
      "stats", "Friedman test, paired permutation tests, post-hoc with Holm, p-value adjustment");
  stats_cmd->require_subcommand(1);
  const std::string table_help =
      "CSV file (- = stdin). Wide: header of treatment names, one block per row, optional first "
      "column 'block'. Long (with --block, --treatment, --value): one row per observation, as "
      "`preylab export --table runs` writes. Empty or NA = missing";
  const auto add_long_form = [](CLI::App* cmd, LongForm& form) {
    cmd->add_option("--block", form.block,
                    "Long form: the column(s) naming a block, comma-separated (e.g. instance_id)")
        ->delimiter(',');
    cmd->add_option("--treatment", form.treatment,
                    "Long form: the column naming the treatment (e.g. strategy)");
    cmd->add_option("--value", form.value,
                    "Long form: the column of values (e.g. efficiency_prey_per_duty_h)");
  };

  {
    auto o = std::make_shared<FriedmanCli>();
    auto* cmd = stats_cmd->add_subcommand(
        "friedman", "Friedman rank sum test (as R friedman.test), Kendall's W, Iman-Davenport F");
    cmd->add_option("table", o->table, table_help)->required();
    add_long_form(cmd, o->form);
    cmd->add_flag("--exact", o->exact, "Exact conditional p-value (small designs)");
    cmd->add_flag("--json", o->json, "Print as JSON");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_friedman(*o); });
  }
  auto add_permutation_options = [&](CLI::App* cmd, const std::shared_ptr<PermutationCli>& o) {
    cmd->add_option("table", o->table, table_help)->required();
    add_long_form(cmd, o->form);
    cmd->add_option("--alternative", o->alternative, "greater | less | two-sided (default greater)")
        ->check(CLI::IsMember({"greater", "less", "two-sided"}));
    auto* exact = cmd->add_flag("--exact", o->exact, "Exact p-value (fails beyond 44 pairs)");
    o->resamples_option =
        cmd->add_option("--resamples", o->resamples, "Monte Carlo with B resamples")
            ->check(CLI::PositiveNumber);
    o->resamples_option->excludes(exact);
    cmd->add_option("--seed", o->seed, "Monte Carlo seed (default 1)");
    cmd->add_flag("--json", o->json, "Print as JSON");
    add_quiet_flag(*cmd, o->quiet);
  };
  {
    auto o = std::make_shared<PermutationCli>();
    auto* cmd = stats_cmd->add_subcommand(
        "permutation",
        "Paired permutation test of column a - column b (exact when feasible, else Monte Carlo)");
    add_permutation_options(cmd, o);
    cmd->add_option("--a", o->a, "First column (treatment)")->required();
    cmd->add_option("--b", o->b, "Second column (treatment)")->required();
    cmd->callback([o] { run_permutation(*o); });
  }
  {
    auto o = std::make_shared<PermutationCli>();
    auto* cmd = stats_cmd->add_subcommand(
        "posthoc", "Paired permutation tests over all column pairs, adjusted (Holm by default)");
    add_permutation_options(cmd, o);
    cmd->add_option("--adjust", o->adjust, "holm | hochberg | bonferroni (default holm)")
        ->check(CLI::IsMember({"holm", "hochberg", "bonferroni"}));
    cmd->callback([o] { run_posthoc(*o); });
  }
  {
    auto o = std::make_shared<AdjustCli>();
    auto* cmd = stats_cmd->add_subcommand("adjust", "Adjust p-values as R p.adjust");
    cmd->add_option("--method", o->method, "holm | hochberg | bonferroni (default holm)")
        ->check(CLI::IsMember({"holm", "hochberg", "bonferroni"}));
    cmd->add_option("p", o->p_values, "p-values")->required();
    cmd->add_flag("--json", o->json, "Print as JSON");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_adjust(*o); });
  }
  {
    auto o = std::make_shared<FloorCli>();
    auto* cmd = stats_cmd->add_subcommand(
        "floor", "Smallest attainable p-values of a design and the smallest N that reaches alpha");
    cmd->add_option("--pairs", o->pairs, "Blocks (pairs per comparison)")->required();
    cmd->add_option("--k", o->k, "Treatments (default 3)");
    cmd->add_option("--alpha", o->alpha, "Significance level (default 0.05)");
    cmd->add_option("--alternative", o->alternative, "greater | less | two-sided")
        ->check(CLI::IsMember({"greater", "less", "two-sided"}));
    cmd->add_option("--adjust", o->adjust, "holm | hochberg | bonferroni")
        ->check(CLI::IsMember({"holm", "hochberg", "bonferroni"}));
    cmd->add_flag("--json", o->json, "Print as JSON");
    add_quiet_flag(*cmd, o->quiet);
    cmd->callback([o] { run_floor(*o); });
  }
}

}  // namespace preylab::app
