#pragma once
// `preylab plan` (docs/plan.md): the next lab session of a study, and what it is expected to buy.
//
// The session runs every strategy of a setup on N instances that have sim runs and no lab run
// yet (the blocking design), instances taken in a seeded order; setups whose verdict is furthest
// from conclusive come first. The chances come from the forecast `preylab validate` uses for its
// "need ≈ n lab runs per cell" (forecast_sessions, analysis/anytime_validation.hpp): pseudo lab
// sessions of N runs per cell drawn from sim's own runs, judged by the same verdict rule, with the
// margins the study recorded. Repeating it with 1, 2, 4 and 8 sim runs per new cell says how many
// (cheap) sim runs make the (expensive) lab runs count most.
// Pure: no files are read or written here (the CLI writes the manifest skeleton and instances).
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/anytime_validation.hpp"
#include "analysis/verdict.hpp"
#include "core/validation_ledger.hpp"

namespace preylab::analysis {

struct PlanOptions {
  int runs_per_cell = 5;  // N: lab runs per strategy x setup cell in the session
  // Setups of the session; empty: every setup with lab runs (none: every setup with sim runs).
  std::vector<core::Setup> setups;
  int replicates = 200;  // pseudo continuations per forecast
  std::uint64_t seed = 1;
  std::vector<int> sim_runs_candidates{1, 2, 4, 8};  // K of the sim-runs comparison
  int threads = 0;  // forecast workers (0: all cores); results do not depend on it
};

// A (setup key, instance id) that a lab run already used, discarded ones included: the study
// keys lab runs by setup, strategy and instance, so the session must not run there again.
using LabInstance = std::pair<std::string, std::string>;

struct PlannedRun {
  core::Setup setup;
  core::StrategyId strategy;
  std::string instance_id;
  int block = 0;  // 1-based block (instance) of its setup, in session order
};

enum class SetupStatus { no_lab_runs, inconclusive, conclusive };

struct SetupPlan {
  core::Setup setup;
  SetupStatus status = SetupStatus::no_lab_runs;
  std::optional<Verdict> verdict;  // the scope's verdict now (none without lab runs)
  std::string headline;  // validate's wording ("inconclusive at this N (need ≈ 31 …)")
  std::optional<double> chance_after_session;  // forecast, [0, 1]; none: not forecast
  std::optional<int> runs_needed;              // lab runs per cell for an 80 % chance
  std::vector<core::StrategyId> strategies;    // every strategy runs on each instance
  std::vector<std::string> instances;          // chosen, in session order
  int instances_available = 0;                 // with sim runs of every strategy and no lab run
  int sim_runs_per_cell = 0;  // fewest sim runs of a planned cell (0 when nothing planned)
  std::string reason;         // plain words: why it is where it is in the order
};

struct ScopeChance {
  std::string scope;  // setup key, "all" or "overall"
  Verdict verdict = Verdict::inconclusive;
  std::string headline;
  std::optional<double> chance_after_session;  // none: the forecast tries no such session
  std::optional<int> runs_needed;
};

// One K of the sim-runs comparison.
struct SimRunsOption {
  int sim_runs_per_cell = 1;
  // Lab runs per cell validate would say it needs ("need ≈ n": the largest over the scopes not
  // yet conclusive), over the scopes some K brings within the forecast's reach (the others are
  // SessionPlan::out_of_reach); none when one of them is beyond it with this K.
  std::optional<int> runs_needed;
  std::string deciding_scope;  // the scope whose need runs_needed is
  bool beyond_reach = false;   // a scope needs more than the forecast tries (forecast_max_runs)
  std::optional<double> chance_after_session;  // overall
  std::vector<ScopeChance> scopes;             // per scope, then overall
};

struct SessionPlan {
  int runs_per_cell = 5;
  std::vector<SetupPlan> setups;    // in session order
  std::vector<PlannedRun> runs;     // setup by setup, block by block; strategies in a seeded order
  std::vector<ScopeChance> scopes;  // every scope of the study's verdict, then "overall"
  double lab_runs_per_cell_now = 0.0;
  int forecast_replicates = 0;
  int forecasts = 0;                   // forecasts run (a K equal to the main one reuses it)
  int forecast_sim_runs_per_cell = 1;  // what the main forecast assumes for new cells
  int forecast_max_runs = 80;
  std::vector<SimRunsOption> sim_runs;  // per K, ascending
  std::optional<int> recommended_sim_runs;
  // Inconclusive scopes that no K compared brings within forecast_max_runs lab runs per cell.
  std::vector<std::string> out_of_reach;
  std::string recommendation;  // plain words
  // False when the session leaves out a setup the verdict has: the forecast's pseudo sessions
  // cover every such setup, so its "all" and "overall" chances are of a larger session.
  bool forecast_covers_session = true;
  std::vector<std::string> notes;
};

// The margins of the study's ledger as AnytimeOptions rules (so members not recorded yet get the
// rule the study used): per metric, when every recorded level member has the same rule; the
// effect rules likewise when they differ from the level rules. Recorded members keep their own
// stored margins inside validate_anytime in any case.
void apply_recorded_margins(const core::ValidationLedger& ledger, AnytimeOptions& options);

// The plan. `lab_instances` are the (setup, instance) pairs any lab run used, discarded included
// (StudyData holds valid runs only; those are counted too). Throws std::invalid_argument for a
// setup in options.setups that has no sim run, or runs_per_cell < 1.
[[nodiscard]] SessionPlan plan_session(const StudyData& data, const core::ValidationLedger& ledger,
                                       const std::set<LabInstance>& lab_instances,
                                       const PlanOptions& options);

[[nodiscard]] std::string to_string(SetupStatus status);  // "no lab runs", "inconclusive", ...

}  // namespace preylab::analysis
