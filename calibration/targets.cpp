#include "calibration/targets.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "core/files.hpp"
#include "sim/strategy.hpp"
#include "sim/world.hpp"
#include "stats/adjust.hpp"
#include "stats/friedman.hpp"
#include "stats/permutation.hpp"

namespace preylab::calibration {

namespace {

core::Diagnostic error_at(const std::string& file, int line, std::string code,
                          std::string message) {
  return core::Diagnostic{core::Severity::error, core::SourcePosition{file, line, 0},
                          std::move(code), std::move(message)};
}

int line_of(const toml::node& node) {
  return static_cast<int>(node.source().begin.line);
}

std::string setup_key(int size, double p) {
  return std::to_string(size) + "x" + sim::format_number(p);
}

}  // namespace

sim::CampaignDesign Targets::design(int runs, std::uint64_t seed) const {
  std::set<int> sizes;
  std::set<double> probabilities;
  std::vector<std::string> strategies;
  for (const TargetCell& cell : cells) {
    sizes.insert(cell.size);
    probabilities.insert(cell.prey_probability);
    if (std::find(strategies.begin(), strategies.end(), cell.strategy) == strategies.end())
      strategies.push_back(cell.strategy);
  }
  sim::CampaignDesign design;
  design.colony_sizes.assign(sizes.begin(), sizes.end());
  design.prey_probabilities.assign(probabilities.begin(), probabilities.end());
  design.strategies = strategies;
  design.runs = runs;
  design.seed = seed;
  design.duration_ms = static_cast<core::Millis>(std::llround(duration_s * 1000.0));
  return design;
}

std::string min_delay_text(const MinDelayConstraint& constraint, double min_delay_s) {
  char line[128];
  std::snprintf(line, sizeof line, "%.1f s (target %g ± %g s)%s", min_delay_s, constraint.target_s,
                constraint.tolerance_s, constraint.holds(min_delay_s) ? "" : " -- OUTSIDE");
  return line;
}

namespace {

// The file's TOML table, or its syntax error at its line.
core::Expected<toml::table> parse_toml(const std::string& text, const std::string& file_name) {
  try {
    return toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    return core::Expected<toml::table>::failure(
        error_at(file_name, static_cast<int>(e.source().begin.line), "toml-syntax",
                 std::string(e.description())));
  }
}

// A targets file's errors, in the order found, each at its line (0: the file as a whole).
struct TargetErrors {
  const std::string& file_name;
  std::vector<core::Diagnostic> list;

  void at(const toml::node& node, const std::string& message) {
    list.push_back(error_at(file_name, line_of(node), "targets", message));
  }
  void whole(const std::string& message) {
    list.push_back(error_at(file_name, 0, "targets", message));
  }
};

// An integer key in [low, high] into `field`; a missing key leaves it as it is.
void read_int(const toml::table& root, const char* key, int& field, int low, int high,
              TargetErrors& errors) {
  if (const toml::node* node = root.get(key)) {
    const auto value = node->value<std::int64_t>();
    if (!value || *value < low || *value > high) {
      errors.at(*node, std::string(key) + " must be an integer in [" + std::to_string(low) + ", " +
                           std::to_string(high) + "]");
    } else {
      field = static_cast<int>(*value);
    }
  }
}

// The top-level settings: unknown keys, name, profile, run counts, scale and duration (s).
void read_settings(const toml::table& root, Targets& targets, TargetErrors& errors) {
  static const std::set<std::string> top_keys = {
      "name",          "description",    "profile",      "runs_per_cell",
      "held_out_runs", "held_out_seeds", "session_runs", "capture_scale_points",
      "duration_s",    "resamples",      "capture",      "conclusion",
      "min_delay"};
  for (auto&& [key, node] : root) {
    if (top_keys.count(std::string(key.str())) == 0)
      errors.at(node, "unknown key '" + std::string(key.str()) + "'");
  }
  targets.name = root["name"].value_or(std::string("targets"));
  targets.description = root["description"].value_or(std::string());
  targets.profile = root["profile"].value_or(std::string("default"));
  if (targets.profile != "default" && targets.profile != "lab") {
    errors.at(*root.get("profile"), "profile must be \"default\" or \"lab\"");
  }
  read_int(root, "runs_per_cell", targets.runs_per_cell, 1, 10000, errors);
  read_int(root, "held_out_runs", targets.held_out_runs, 1, 10000, errors);
  read_int(root, "held_out_seeds", targets.held_out_seeds, 0, 1000, errors);
  read_int(root, "session_runs", targets.session_runs, 0, 10000, errors);
  int resamples = static_cast<int>(targets.resamples);
  read_int(root, "resamples", resamples, 100, 10'000'000, errors);
  targets.resamples = static_cast<std::uint64_t>(resamples);
  if (const toml::node* node = root.get("capture_scale_points")) {
    const auto value = node->value<double>();
    if (!value || !(*value > 0.0))
      errors.at(*node, "capture_scale_points must be a positive number");
    else
      targets.capture_scale = *value;
  }
  if (const toml::node* node = root.get("duration_s")) {
    const auto value = node->value<double>();
    if (!value || !(*value >= 1.0))
      errors.at(*node, "duration_s must be a number >= 1");
    else
      targets.duration_s = *value;
  }
}

// [min_delay]: the target (s), its tolerance (s) and the seeds that check it.
void read_min_delay(const toml::table& root, Targets& targets, TargetErrors& errors) {
  const toml::node* node = root.get("min_delay");
  if (node == nullptr)
    return;
  const toml::table* table = node->as_table();
  const auto target = table ? (*table)["target_s"].value<double>() : std::nullopt;
  const auto tolerance = table ? (*table)["tolerance_s"].value<double>() : std::nullopt;
  const auto seeds = table ? (*table)["seeds"].value_or<std::int64_t>(20) : 0;
  if (!target || !tolerance || !(*target > 0.0) || !(*tolerance >= 0.0) || seeds < 1 ||
      seeds > 10000) {
    errors.at(*node, "[min_delay] needs target_s > 0, tolerance_s >= 0 and seeds in [1, 10000]");
  } else {
    targets.min_delay = MinDelayConstraint{*target, *tolerance, static_cast<int>(seeds),
                                           (*table)["source"].value_or(std::string())};
  }
}

// One [[capture]] row: a setup and the capture % (0..100) of each strategy named in it.
void read_capture_row(const toml::node& node, Targets& targets, TargetErrors& errors) {
  const toml::table* row = node.as_table();
  if (row == nullptr) {
    errors.at(node, "[[capture]] rows must be tables");
    return;
  }
  const auto size = (*row)["size"].value<std::int64_t>();
  const auto p = (*row)["prey_probability"].value<double>();
  if (!size || *size < 1 || !p || !(*p > 0.0 && *p <= 1.0)) {
    errors.at(node, "[[capture]] needs size >= 1 and prey_probability in (0, 1]");
    return;
  }
  const std::string source = (*row)["source"].value_or(std::string());
  for (auto&& [key, value_node] : *row) {
    const std::string strategy(key.str());
    if (strategy == "size" || strategy == "prey_probability" || strategy == "source")
      continue;
    if (sim::find_strategy(strategy) == nullptr) {
      errors.at(value_node, "unknown strategy '" + strategy + "' (see `preylab strategies`)");
      continue;
    }
    const auto percent = value_node.value<double>();
    if (!percent || *percent < 0.0 || *percent > 100.0) {
      errors.at(value_node, "capture % of " + strategy + " must be a number in [0, 100]");
      continue;
    }
    targets.cells.push_back(TargetCell{static_cast<int>(*size), *p, strategy, *percent, source});
  }
}

// Every (setup, strategy) of the implied design must have one target: the design is a grid.
void check_full_grid(const Targets& targets, TargetErrors& errors) {
  std::set<std::tuple<int, double, std::string>> have;
  for (const TargetCell& c : targets.cells) {
    if (!have.insert({c.size, c.prey_probability, c.strategy}).second) {
      errors.whole("duplicate capture target " + setup_key(c.size, c.prey_probability) + " " +
                   c.strategy);
    }
  }
  const sim::CampaignDesign design = targets.design(1, 1);
  for (int s : design.colony_sizes)
    for (double p : design.prey_probabilities)
      for (const std::string& st : design.strategies)
        if (have.count({s, p, st}) == 0)
          errors.whole("missing capture target " + setup_key(s, p) + " " + st +
                       " (the cells must form a full grid)");
}

std::optional<ConclusionKind> conclusion_kind(const std::string& kind) {
  if (kind == "lowest_capture")
    return ConclusionKind::lowest_capture;
  if (kind == "highest_mean_efficiency")
    return ConclusionKind::highest_mean_efficiency;
  if (kind == "greater")
    return ConclusionKind::greater;
  if (kind == "not_different")
    return ConclusionKind::not_different;
  if (kind == "friedman")
    return ConclusionKind::friedman;
  if (kind == "cells_within")
    return ConclusionKind::cells_within;
  return std::nullopt;
}

// A conclusion's strategies, alpha, weight and scope must exist in the capture table; a
// cells_within conclusion's at_least (0: every cell of its scope) is settled here.
void check_conclusion(const toml::node& node, const Targets& targets, Conclusion& c,
                      TargetErrors& errors) {
  const bool needs_strategy =
      c.kind == ConclusionKind::lowest_capture || c.kind == ConclusionKind::highest_mean_efficiency;
  const bool needs_pair =
      c.kind == ConclusionKind::greater || c.kind == ConclusionKind::not_different;
  const auto known = [&](const std::string& id) {
    return std::any_of(targets.cells.begin(), targets.cells.end(),
                       [&](const TargetCell& cell) { return cell.strategy == id; });
  };
  if (needs_strategy && !known(c.strategy))
    errors.at(node, "conclusion needs a strategy of the capture table, got '" + c.strategy + "'");
  if (needs_pair && (!known(c.a) || !known(c.b) || c.a == c.b))
    errors.at(node, "conclusion needs two different strategies a and b of the capture table");
  if (!(c.alpha > 0.0 && c.alpha < 1.0) || !(c.weight >= 0.0))
    errors.at(node, "alpha must be in (0, 1) and weight >= 0");
  if (c.scope != "all" &&
      std::none_of(targets.cells.begin(), targets.cells.end(), [&](const TargetCell& cell) {
        return setup_key(cell.size, cell.prey_probability) == c.scope;
      }))
    errors.at(node, "scope must be \"all\" or a setup of the capture table such as \"4x0.01\"");
  if (c.kind == ConclusionKind::cells_within) {
    const auto in_scope =
        std::count_if(targets.cells.begin(), targets.cells.end(), [&](const TargetCell& cell) {
          return c.scope == "all" || setup_key(cell.size, cell.prey_probability) == c.scope;
        });
    if (c.at_least == 0)
      c.at_least = static_cast<int>(in_scope);
    if (!(c.points > 0.0) || c.at_least < 1 || c.at_least > in_scope)
      errors.at(node, "cells_within needs points > 0 and at_least between 1 and the " +
                          std::to_string(in_scope) + " capture cells of its scope");
  }
}

// One [[conclusion]] row; none when its kind is unknown (reported).
std::optional<Conclusion> read_conclusion(const toml::node& node, const Targets& targets,
                                          TargetErrors& errors) {
  const toml::table* row = node.as_table();
  if (row == nullptr) {
    errors.at(node, "[[conclusion]] rows must be tables");
    return std::nullopt;
  }
  Conclusion c;
  const std::string kind = (*row)["kind"].value_or(std::string());
  if (const auto parsed = conclusion_kind(kind)) {
    c.kind = *parsed;
  } else {
    errors.at(node,
              "conclusion kind must be lowest_capture, highest_mean_efficiency, greater, "
              "not_different, friedman or cells_within, got '" +
                  kind + "'");
    return std::nullopt;
  }
  const std::string metric = (*row)["metric"].value_or(std::string("efficiency"));
  if (metric == "efficiency")
    c.metric = Metric::efficiency;
  else if (metric == "captured_prey")
    c.metric = Metric::captured_prey;
  else
    errors.at(node, "metric must be efficiency or captured_prey");
  c.strategy = (*row)["strategy"].value_or(std::string());
  c.a = (*row)["a"].value_or(std::string());
  c.b = (*row)["b"].value_or(std::string());
  c.scope = (*row)["scope"].value_or(std::string("all"));
  c.alpha = (*row)["alpha"].value_or(0.05);
  c.significant = (*row)["significant"].value_or(true);
  c.weight = (*row)["weight"].value_or(1.0);
  c.source = (*row)["source"].value_or(std::string());
  c.text = (*row)["text"].value_or(kind);
  c.points = (*row)["points"].value_or(10.0);
  c.at_least = static_cast<int>((*row)["at_least"].value_or(std::int64_t{0}));
  check_conclusion(node, targets, c, errors);
  return c;
}

}  // namespace

core::Expected<Targets> parse_targets_toml(const std::string& text, const std::string& file_name) {
  core::Expected<toml::table> parsed = parse_toml(text, file_name);
  if (!parsed.ok())
    return core::Expected<Targets>(parsed.take_diagnostics());
  const toml::table& root = *parsed;
  Targets targets;
  targets.source_file = file_name;
  TargetErrors errors{file_name, {}};
  read_settings(root, targets, errors);
  read_min_delay(root, targets, errors);
  const toml::array* capture = root["capture"].as_array();
  if (capture == nullptr || capture->empty()) {
    errors.whole("need at least one [[capture]] row");
  } else {
    for (const toml::node& node : *capture)
      read_capture_row(node, targets, errors);
  }
  check_full_grid(targets, errors);
  if (const toml::array* conclusions = root["conclusion"].as_array()) {
    for (const toml::node& node : *conclusions) {
      if (auto c = read_conclusion(node, targets, errors))
        targets.conclusions.push_back(std::move(*c));
    }
  }
  if (!errors.list.empty())
    return core::Expected<Targets>(std::move(errors.list));
  return targets;
}

core::Expected<Targets> load_targets_toml(const std::string& path) {
  const auto text = core::read_file(path);
  if (!text)
    return core::Expected<Targets>::failure(
        error_at(path, 0, "unreadable", "cannot open the targets file"));
  return parse_targets_toml(*text, path);
}

core::Expected<Prior> parse_space_toml(const std::string& text, const std::string& file_name) {
  core::Expected<toml::table> parsed = parse_toml(text, file_name);
  if (!parsed.ok())
    return core::Expected<Prior>(parsed.take_diagnostics());
  const toml::table& root = *parsed;
  Prior prior;
  std::vector<core::Diagnostic> errors;
  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    const int line = line_of(node);
    const sim::ParameterInfo* info = nullptr;
    for (const sim::ParameterInfo& row : sim::parameter_table())
      if (name == row.name)
        info = &row;
    if (info == nullptr) {
      errors.push_back(error_at(file_name, line, "space", "unknown parameter '" + name + "'"));
      continue;
    }
    if (info->from_thesis) {
      errors.push_back(error_at(file_name, line, "space",
                                name + " is given by the thesis and may not be fitted"));
      continue;
    }
    const toml::table* table = node.as_table();
    const auto low = table ? (*table)["low"].value<double>() : std::nullopt;
    const auto high = table ? (*table)["high"].value<double>() : std::nullopt;
    if (!low || !high || !std::isfinite(*low) || !std::isfinite(*high) || !(*low < *high)) {
      errors.push_back(error_at(file_name, line, "space",
                                "[" + name + "] needs numbers low < high (a uniform prior)"));
      continue;
    }
    prior.names.push_back(name);
    prior.low.push_back(*low);
    prior.high.push_back(*high);
  }
  if (errors.empty() && prior.names.empty())
    errors.push_back(error_at(file_name, 0, "space", "no parameter to fit"));
  if (!errors.empty())
    return core::Expected<Prior>(std::move(errors));
  return prior;
}

core::Expected<Prior> load_space_toml(const std::string& path) {
  const auto text = core::read_file(path);
  if (!text)
    return core::Expected<Prior>::failure(
        error_at(path, 0, "unreadable", "cannot open the space file"));
  return parse_space_toml(*text, path);
}

Prior constrained_prior(const Prior& space, const Targets& targets, const sim::WorldParams& base) {
  Prior prior = space;
  if (targets.min_delay) {
    const MinDelayConstraint constraint = *targets.min_delay;
    prior.constraint = [space, constraint, base](const std::vector<double>& theta) {
      const core::Expected<double> min_delay_s =
          sim::min_delay_scenario_s(apply_theta(base, space, theta), constraint.seeds);
      // A world that never brings the prey home is far outside any tolerance.
      return min_delay_s.ok() && constraint.holds(*min_delay_s);
    };
  }
  return prior;
}

sim::WorldParams apply_theta(const sim::WorldParams& base, const Prior& prior,
                             const std::vector<double>& theta) {
  sim::WorldParams params = base;
  for (std::size_t i = 0; i < prior.names.size(); ++i) {
    for (const sim::ParameterInfo& row : sim::parameter_table())
      if (prior.names[i] == row.name)
        params.*(row.field) = theta[i];
  }
  return params;
}

std::vector<sim::CampaignRow> simulate_design(const Targets& targets,
                                              const sim::WorldParams& params, int runs,
                                              std::uint64_t seed, int threads) {
  sim::CampaignOptions options;
  options.emit = sim::Emit::none;
  options.threads = threads;
  options.world.params = params;
  options.world.profile = targets.profile;
  return sim::run_campaign(targets.design(runs, seed), options).rows;
}

namespace {

// Sums over the valid sim runs of one (size, prey probability, strategy) cell.
struct CellSums {
  double captured = 0, appeared = 0, efficiency = 0;  // prey, prey, prey per duty hour
  int runs = 0;
};

using CellKey = std::tuple<int, double, std::string>;  // size, prey probability, strategy
using BlockKey = std::tuple<int, double, int>;         // size, prey probability, replicate
// Per strategy of a block: (captured prey, efficiency in prey per duty hour).
using BlockMetrics = std::map<std::string, std::pair<double, double>>;

struct RowTallies {
  std::map<CellKey, CellSums> cells;
  std::map<BlockKey, BlockMetrics> blocks;
};

// The valid sim rows of replicates [first_replicate, last_replicate) (last < 0: no bound), per
// cell and per block; a non-finite efficiency counts as 0.
RowTallies tally_rows(const std::vector<sim::CampaignRow>& rows, int first_replicate,
                      int last_replicate) {
  const auto in_range = [&](int run) {
    return run >= first_replicate && (last_replicate < 0 || run < last_replicate);
  };
  RowTallies tallies;
  for (const sim::CampaignRow& row : rows) {
    if (row.emulated || row.status != core::RunStatus::valid || !in_range(row.task.run_index))
      continue;
    CellSums& cell = tallies.cells[{row.task.setup.colony_size, row.task.setup.prey_probability,
                                    row.task.strategy}];
    cell.captured += row.captured_prey;
    cell.appeared += row.appeared_prey;
    const double efficiency =
        std::isfinite(row.efficiency_prey_per_duty_h) ? row.efficiency_prey_per_duty_h : 0.0;
    cell.efficiency += efficiency;
    ++cell.runs;
    tallies.blocks[{row.task.setup.colony_size, row.task.setup.prey_probability,
                    row.task.run_index}][row.task.strategy] = {
        static_cast<double>(row.captured_prey), efficiency};
  }
  return tallies;
}

// The model's capture % or mean efficiency of a target cell (0 when the targets have no such
// cell).
double cell_value(const Targets& targets, const ModelStatistics& out, int size, double p,
                  const std::string& strategy, bool capture) {
  for (std::size_t i = 0; i < targets.cells.size(); ++i) {
    const TargetCell& t = targets.cells[i];
    if (t.size == size && t.prey_probability == p && t.strategy == strategy)
      return capture ? out.capture[i] : out.efficiency[i];
  }
  return 0.0;
}

// Complete blocks of a scope ("all" or a setup key): metric values per block, per design
// strategy.
std::vector<std::vector<double>> block_values(const std::map<BlockKey, BlockMetrics>& blocks,
                                              const sim::CampaignDesign& design,
                                              const std::string& scope, Metric metric) {
  std::vector<std::vector<double>> values;
  for (const auto& [key, by_strategy] : blocks) {
    const auto& [size, p, run] = key;
    if (scope != "all" && setup_key(size, p) != scope)
      continue;
    if (by_strategy.size() != design.strategies.size())
      continue;
    std::vector<double> row;
    for (const std::string& s : design.strategies) {
      const auto& m = by_strategy.at(s);
      row.push_back(metric == Metric::captured_prey ? m.first : m.second);
    }
    values.push_back(std::move(row));
  }
  return values;
}

// lowest_capture / highest_mean_efficiency: the share of the scope's setups where c.strategy
// beats every other strategy; it holds when it does in all of them.
std::pair<double, bool> ranking_share(const Targets& targets, const ModelStatistics& out,
                                      const sim::CampaignDesign& design, const Conclusion& c) {
  int setups = 0, holding = 0;
  for (int size : design.colony_sizes) {
    for (double p : design.prey_probabilities) {
      if (c.scope != "all" && setup_key(size, p) != c.scope)
        continue;
      ++setups;
      const bool capture = c.kind == ConclusionKind::lowest_capture;
      const double own = cell_value(targets, out, size, p, c.strategy, capture);
      bool holds = true;
      for (const std::string& other : design.strategies) {
        if (other == c.strategy)
          continue;
        const double v = cell_value(targets, out, size, p, other, capture);
        holds = holds && (capture ? own < v : own > v);
      }
      holding += holds ? 1 : 0;
    }
  }
  return {setups > 0 ? static_cast<double>(holding) / setups : 0.0, holding == setups};
}

// cells_within: the scope's cells whose capture % lies within c.points of its target.
int cells_within(const Targets& targets, const ModelStatistics& out, const Conclusion& c) {
  int within = 0;
  for (std::size_t i = 0; i < targets.cells.size(); ++i) {
    const TargetCell& t = targets.cells[i];
    if (c.scope != "all" && setup_key(t.size, t.prey_probability) != c.scope)
      continue;
    within += std::fabs(out.capture[i] - t.capture_percent) <= c.points ? 1 : 0;
  }
  return within;
}

// Friedman's p over the blocks (1 when the test cannot run).
double friedman_p(const std::vector<std::vector<double>>& values, std::size_t strategies) {
  stats::BlockMatrix m(static_cast<Eigen::Index>(values.size()),
                       static_cast<Eigen::Index>(strategies));
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t j = 0; j < strategies; ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = values[i][j];
  const stats::FriedmanResult f = stats::friedman_test(m);
  return f.status == stats::Status::ok ? f.p_value : 1.0;
}

// The paired permutation test's raw p of a − b over the blocks (greater: one-tailed; else
// two-sided; 1 when the test cannot run).
double paired_p(const std::vector<std::vector<double>>& values, const sim::CampaignDesign& design,
                const Conclusion& c, stats::PermutationOptions permutation) {
  const auto strategy_index = [&](const std::string& id) {
    return static_cast<std::size_t>(
        std::find(design.strategies.begin(), design.strategies.end(), id) -
        design.strategies.begin());
  };
  stats::Sample a(static_cast<Eigen::Index>(values.size())), b(a.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    a(static_cast<Eigen::Index>(i)) = values[i][strategy_index(c.a)];
    b(static_cast<Eigen::Index>(i)) = values[i][strategy_index(c.b)];
  }
  permutation.alternative = c.kind == ConclusionKind::greater ? stats::Alternative::greater
                                                              : stats::Alternative::two_sided;
  const stats::PermutationResult r = stats::paired_permutation_test(a, b, permutation);
  return r.status == stats::Status::ok ? r.p_value : 1.0;
}

}  // namespace

ModelStatistics statistics_from_rows(const Targets& targets,
                                     const std::vector<sim::CampaignRow>& rows, int first_replicate,
                                     int last_replicate) {
  ModelStatistics out;
  const sim::CampaignDesign design = targets.design(1, 1);
  const RowTallies tallies = tally_rows(rows, first_replicate, last_replicate);
  for (const TargetCell& target : targets.cells) {
    const auto found = tallies.cells.find({target.size, target.prey_probability, target.strategy});
    const CellSums cell = found == tallies.cells.end() ? CellSums{} : found->second;
    out.capture.push_back(cell.appeared > 0 ? 100.0 * cell.captured / cell.appeared : 0.0);
    out.efficiency.push_back(cell.runs > 0 ? cell.efficiency / cell.runs : 0.0);
  }
  stats::PermutationOptions permutation;
  permutation.resamples = targets.resamples;
  permutation.max_exact_pairs = 24;  // beyond: Monte Carlo (fast, seeded)
  // One-tailed tests of one metric and scope form a Holm family, as in the thesis.
  std::map<std::pair<std::string, int>, std::vector<std::size_t>> families;
  std::vector<double> raw_p(targets.conclusions.size(), 1.0);
  out.conclusion_value.assign(targets.conclusions.size(), 0.0);
  out.conclusion_holds.assign(targets.conclusions.size(), false);
  for (std::size_t k = 0; k < targets.conclusions.size(); ++k) {
    const Conclusion& c = targets.conclusions[k];
    if (c.kind == ConclusionKind::lowest_capture ||
        c.kind == ConclusionKind::highest_mean_efficiency) {
      const auto [share, holds] = ranking_share(targets, out, design, c);
      out.conclusion_value[k] = share;
      out.conclusion_holds[k] = holds;
      continue;
    }
    if (c.kind == ConclusionKind::cells_within) {
      const int within = cells_within(targets, out, c);
      out.conclusion_value[k] = within;
      out.conclusion_holds[k] = within >= c.at_least;
      continue;
    }
    const auto values = block_values(tallies.blocks, design, c.scope, c.metric);
    out.blocks = std::max(out.blocks, static_cast<int>(values.size()));
    if (values.size() < 2) {
      out.conclusion_value[k] = std::nan("");
      continue;
    }
    if (c.kind == ConclusionKind::friedman) {
      const double p = friedman_p(values, design.strategies.size());
      out.conclusion_value[k] = p;
      out.conclusion_holds[k] = (p < c.alpha) == c.significant;
      continue;
    }
    raw_p[k] = paired_p(values, design, c, permutation);
    if (c.kind == ConclusionKind::greater) {
      families[{c.scope, static_cast<int>(c.metric)}].push_back(k);
    } else {
      out.conclusion_value[k] = raw_p[k];
      out.conclusion_holds[k] = raw_p[k] >= c.alpha;
    }
  }
  for (const auto& [family, members] : families) {
    std::vector<double> p;
    for (std::size_t k : members)
      p.push_back(raw_p[k]);
    const std::vector<double> adjusted = stats::adjust_p_values(p, stats::AdjustMethod::holm);
    for (std::size_t i = 0; i < members.size(); ++i) {
      out.conclusion_value[members[i]] = adjusted[i];
      out.conclusion_holds[members[i]] = adjusted[i] < targets.conclusions[members[i]].alpha;
    }
  }
  return out;
}

double distance(const Targets& targets, const ModelStatistics& statistics) {
  double sum = 0.0;
  for (std::size_t i = 0; i < targets.cells.size(); ++i) {
    const double z =
        (statistics.capture[i] - targets.cells[i].capture_percent) / targets.capture_scale;
    sum += z * z;
  }
  double d = std::sqrt(sum / static_cast<double>(targets.cells.size()));
  for (std::size_t k = 0; k < targets.conclusions.size(); ++k) {
    const Conclusion& c = targets.conclusions[k];
    const bool ordering = c.kind == ConclusionKind::lowest_capture ||
                          c.kind == ConclusionKind::highest_mean_efficiency;
    const double value = statistics.conclusion_value[k];
    // cells_within is graded like an ordering: a world one cell short is nearer than one three
    // short. A test holds or not.
    const double held = ordering ? value
                        : c.kind == ConclusionKind::cells_within
                            ? std::min(value, static_cast<double>(c.at_least)) / c.at_least
                            : (statistics.conclusion_holds[k] ? 1.0 : 0.0);
    d += c.weight * (1.0 - held);
  }
  return d;
}

Evaluation evaluate(const Targets& targets, const sim::WorldParams& base, const Prior& prior,
                    const Candidate& candidate) {
  const sim::WorldParams params = apply_theta(base, prior, candidate.theta);
  const auto rows =
      simulate_design(targets, params, targets.runs_per_cell, candidate.model_seed, 1);
  const ModelStatistics statistics = statistics_from_rows(targets, rows);
  Evaluation evaluation;
  evaluation.distance = distance(targets, statistics);
  evaluation.summary = statistics.capture;
  evaluation.summary.insert(evaluation.summary.end(), statistics.efficiency.begin(),
                            statistics.efficiency.end());
  evaluation.summary.insert(evaluation.summary.end(), statistics.conclusion_value.begin(),
                            statistics.conclusion_value.end());
  return evaluation;
}

std::vector<std::string> summary_names(const Targets& targets) {
  std::vector<std::string> names;
  for (const TargetCell& c : targets.cells)
    names.push_back("capture_" + setup_key(c.size, c.prey_probability) + "_" + c.strategy);
  for (const TargetCell& c : targets.cells)
    names.push_back("efficiency_" + setup_key(c.size, c.prey_probability) + "_" + c.strategy);
  for (std::size_t k = 0; k < targets.conclusions.size(); ++k)
    names.push_back("conclusion_" + std::to_string(k + 1));
  return names;
}

std::string params_toml(const sim::WorldParams& params, const std::string& profile,
                        const std::string& version,
                        const std::vector<std::string>& header_comments) {
  std::ostringstream out;
  for (const std::string& line : header_comments)
    out << "# " << line << '\n';
  out << "profile = \"" << profile << "\"\n";
  out << "version = \"" << version << "\"\n";
  std::string section;
  for (const sim::ParameterInfo& row : sim::parameter_table()) {
    if (row.section != section) {
      section = row.section;
      out << "\n[" << section << "]\n";
    }
    std::string value = sim::format_number(params.*(row.field));
    if (value.find_first_of(".eE") == std::string::npos)
      value += ".0";  // keep TOML floats floats
    out << row.name << " = " << value << (row.from_thesis ? "  # thesis" : "") << '\n';
  }
  return out.str();
}

}  // namespace preylab::calibration
