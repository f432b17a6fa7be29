#pragma once
// Calibration targets (what the simulator should reproduce), the parameter space (what may be
// fitted), the model (a campaign of the targets' design with one parameter set and seed) and
// the distance between a model run and the targets. Formats: docs/calibration.md.
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibration/abc_smc.hpp"
#include "core/diagnostic.hpp"
#include "sim/campaign.hpp"
#include "sim/params.hpp"

namespace preylab::calibration {

struct TargetCell {
  int size = 0;
  double prey_probability = 0.0;
  std::string strategy;
  double capture_percent = 0.0;
  std::string source;  // e.g. "thesis Table 6.1"
};

enum class ConclusionKind {
  lowest_capture,           // `strategy` has the lowest capture % in every setup of the scope
  highest_mean_efficiency,  // `strategy` has the highest mean efficiency in every setup
  greater,        // one-tailed paired permutation a > b on `metric`: Holm-adjusted p < alpha
  not_different,  // two-sided paired permutation a vs b on `metric`: p >= alpha
  friedman,       // Friedman over the strategies on `metric`: (p < alpha) == significant
  cells_within,   // at least `at_least` capture cells of the scope within `points` of target
};

enum class Metric { captured_prey, efficiency };

struct Conclusion {
  ConclusionKind kind = ConclusionKind::lowest_capture;
  Metric metric = Metric::efficiency;
  std::string strategy;       // lowest_capture, highest_mean_efficiency
  std::string a, b;           // greater, not_different
  std::string scope = "all";  // "all" (every setup pooled) or a setup key such as "4x0.01"
  double alpha = 0.05;
  bool significant = true;  // friedman
  double points = 10.0;     // cells_within: the largest |model - target|, capture-% points
  int at_least = 0;         // cells_within: cells that must be within (0 = every cell of scope)
  double weight = 1.0;  // distance added when it does not hold (fraction of setups for orderings)
  std::string source;
  std::string text;  // human-readable statement
};

// A measured scenario the world must keep (thesis §5.2: min_delay = 45 s): a constraint on the
// prior, not a term of the distance (docs/calibration.md).
struct MinDelayConstraint {
  double target_s = 0.0;
  double tolerance_s = 0.0;
  int seeds = 20;  // run seeds of sim::min_delay_scenario_s
  std::string source;
  [[nodiscard]] bool holds(double min_delay_s) const {
    return std::fabs(min_delay_s - target_s) <= tolerance_s;
  }
};

// "41.0 s (target 45 ± 5 s)", with " -- OUTSIDE" when the value breaks the constraint.
[[nodiscard]] std::string min_delay_text(const MinDelayConstraint& constraint, double min_delay_s);

struct Targets {
  std::string name;
  std::string description;
  std::string profile = "default";  // which params file the fit is for: default or lab
  std::vector<TargetCell> cells;
  std::vector<Conclusion> conclusions;
  std::optional<MinDelayConstraint> min_delay;
  int runs_per_cell = 10;      // runs per cell in each fitting simulation
  int held_out_runs = 40;      // runs per cell in the held-out check
  int held_out_seeds = 3;      // fresh seeds in the held-out check
  int session_runs = 0;        // > 0: the held-out check also tests conclusions per session
  double capture_scale = 5.0;  // capture-% points that count as distance 1
  double duration_s = 3600.0;
  std::uint64_t resamples = 2000;  // Monte Carlo permutation resamples in the distance
  std::string source_file;
  // The design the cells imply.
  [[nodiscard]] sim::CampaignDesign design(int runs, std::uint64_t seed) const;
};

[[nodiscard]] core::Expected<Targets> load_targets_toml(const std::string& path);
[[nodiscard]] core::Expected<Targets> parse_targets_toml(const std::string& text,
                                                         const std::string& file_name);

// The parameter space: [name] tables with low and high (uniform priors). Only assumed world
// parameters may be fitted (never a value the thesis gives).
[[nodiscard]] core::Expected<Prior> load_space_toml(const std::string& path);
[[nodiscard]] core::Expected<Prior> parse_space_toml(const std::string& text,
                                                     const std::string& file_name);

// The prior of `space` truncated by the targets' constraints (min_delay) for the world `base`
// with theta applied.
[[nodiscard]] Prior constrained_prior(const Prior& space, const Targets& targets,
                                      const sim::WorldParams& base);

// `base` with the prior's parameters set to theta.
[[nodiscard]] sim::WorldParams apply_theta(const sim::WorldParams& base, const Prior& prior,
                                           const std::vector<double>& theta);

struct ModelStatistics {
  std::vector<double> capture;     // per target cell, %
  std::vector<double> efficiency;  // per target cell, mean prey per duty hour
  // p-value; the fraction of setups where an ordering holds; cells_within: the cells within
  std::vector<double> conclusion_value;
  std::vector<bool> conclusion_holds;
  int blocks = 0;  // complete blocks used by the tests
};

// Statistics of campaign rows (sim rows only). Replicates outside [first, last) are ignored
// (sessions of the held-out check); last < 0 = all.
[[nodiscard]] ModelStatistics statistics_from_rows(const Targets& targets,
                                                   const std::vector<sim::CampaignRow>& rows,
                                                   int first_replicate = 0,
                                                   int last_replicate = -1);

// Runs the targets' design (runs per cell, campaign seed) with `params`, nothing written.
[[nodiscard]] std::vector<sim::CampaignRow> simulate_design(const Targets& targets,
                                                            const sim::WorldParams& params,
                                                            int runs, std::uint64_t seed,
                                                            int threads);

// sqrt(mean over cells ((model - target) / capture_scale)²) + Σ weight × (1 - holds), where an
// ordering conclusion's "holds" is the fraction of its setups where it holds.
[[nodiscard]] double distance(const Targets& targets, const ModelStatistics& statistics);

// One ABC evaluation: simulate, summarize, measure. `summary` = capture, efficiency,
// conclusion values, in that order.
[[nodiscard]] Evaluation evaluate(const Targets& targets, const sim::WorldParams& base,
                                  const Prior& prior, const Candidate& candidate);

// Column names of Evaluation::summary.
[[nodiscard]] std::vector<std::string> summary_names(const Targets& targets);

// A parameters TOML (schema of sim/params/default.toml) holding every value of `params`.
[[nodiscard]] std::string params_toml(const sim::WorldParams& params, const std::string& profile,
                                      const std::string& version,
                                      const std::vector<std::string>& header_comments);

}  // namespace preylab::calibration
