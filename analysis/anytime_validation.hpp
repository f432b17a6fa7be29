#pragma once
// The anytime design of `preylab validate` (docs/validation.md, "Anytime design"): verdicts that
// stay true when the study is validated again after every lab session.
//
// Each look forms *units* from matched cells no earlier look used: a cell (one strategy on one
// instance of one setup) whose lab runs are new, paired with the cell's sim runs that no earlier
// unit used. The units are recorded in the study (core::ValidationLedger), so later looks rebuild
// every earlier look exactly. Members per scope (each setup with lab runs, and "all" when there
// are several) and metric:
//   - one level per strategy (its cells' pair differences lab − sim),
//   - the pooled level (per instance block whose every strategy formed its unit in the same look:
//     the mean over strategies of lab − sim),
//   - one effect per pair a − b (per instance with both units formed in the same look:
//     (lab_a − sim_a) − (lab_b − sim_b)).
// Each member is a betting confidence sequence and its e-processes (stats/sequential.hpp), with
// the margin and betting scale fixed from sim's runs at the look that first saw the member and
// stored in the study. Claims (verdict.hpp): "inside" from the running confidence sequence at
// alpha (intersection–union); "beyond the margin", "opposite sign" and "differs" from e-values
// with e-Holm over the whole family (all scopes and metrics), accumulated over looks, so a
// simulator that matches reality is called contradicted at any look with probability <= alpha.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/verdict.hpp"
#include "core/validation_ledger.hpp"

namespace preylab::analysis {

enum class ValidationDesign { anytime, fixed };
[[nodiscard]] std::string to_string(ValidationDesign design);  // "anytime", "fixed"
[[nodiscard]] std::optional<ValidationDesign> design_from_name(const std::string& name);

struct AnytimeOptions {
  double alpha = 0.05;
  std::map<Metric, Margin> margins;         // levels; a metric not listed: default_margin
  std::map<Metric, Margin> effect_margins;  // effects; not listed: the level rule, of the mean
                                            // of the pair's two sim levels
  std::uint64_t seed = 1;                   // the forecast's pseudo sessions
  int forecast_replicates = 200;            // pseudo continuations per forecast
  int forecast_session_runs = 5;            // lab runs per cell per pseudo session
  int forecast_max_runs = 80;               // largest lab runs per cell the forecast tries
  // The forecast's sim runs per cell for new cells (nullopt: as many as the study's cells have,
  // the median); `preylab plan` varies it to say how many sim runs make lab runs count most.
  std::optional<int> forecast_sim_runs_per_cell;
  std::string recorded_at;  // the new look's time when the caller knows it (else the store's)
  int threads = 0;          // forecast workers (0: all cores); results do not depend on it
};

// One member's sequence at one look.
struct SequencePoint {
  int look = 0;
  int cells = 0;                   // units in the sequence at this look
  double lab_runs_per_cell = 0.0;  // the scope's lab runs per strategy × setup cell, cumulative
  double estimate = 0.0;           // metric unit
  double low = -kUnbounded, high = kUnbounded;  // running (1 − alpha) confidence sequence
  double log_e_beyond = 0.0;                    // e-process against |δ| <= margin (natural log)
  double log_e_differs = 0.0;                   // e-process against δ = 0
  double log_e_opposite = 0.0;  // effects: against "the lab effect has sim's sign" (0: not asked)
};

struct SequenceMember {
  MemberEvidence evidence;  // the claims at the latest look (what the verdict rule reads)
  std::string key;          // ledger member key: "SCOPE|METRIC|level|STRATEGY" or "...|effect|A|B"
  double scale = 1.0;       // betting scale c, the metric's unit
  std::vector<SequencePoint> path;  // one point per look with units, ascending
  // The first look at which each claim held (claims only accumulate: a running confidence
  // sequence only narrows, a rejection stays).
  std::optional<int> inside_since, beyond_since, differs_since;
};

struct LookSummary {
  int look = 0;
  std::string recorded_at;  // ISO 8601 UTC ("" for a new look not recorded yet)
  std::string design;       // "anytime" or "fixed"
  int lab_runs = 0;
  double lab_runs_per_cell = 0.0;
  std::vector<std::pair<std::string, Verdict>> verdicts;  // per scope, then "overall"
  bool is_new = false;                                    // this validation's own look
};

struct AnytimeResult {
  std::vector<SequenceMember> members;   // per scope: per metric, levels (pooled first), effects
  std::vector<std::string> scopes;       // in verdict order, without "overall"
  std::vector<VerdictOutcome> outcomes;  // per scope, then the overall verdict last
  std::vector<LookSummary> looks;        // every recorded look, then the new one if any
  // What to record in the study: the new look (nullopt when no new unit formed: validating
  // again without new lab runs changes nothing) and the members seen for the first time.
  std::optional<core::ValidationLookRecord> new_look;
  std::vector<core::ValidationMarginRecord> new_margins;
  int lab_runs_waiting = 0;   // lab runs whose cell has no sim run left unused
  int incomplete_blocks = 0;  // instance blocks whose strategies formed units in different looks
  int replaced_runs = 0;      // runs of recorded units no longer in the study (replaced/removed)
  std::vector<std::string> notes;  // plain words: what the look did and did not use
};

// A look's summary_json (what the study stores with the look: look, design, lab runs, lab runs
// per cell, verdicts) and its reader, one pair for both designs.
[[nodiscard]] std::string look_summary_json_text(const LookSummary& look);
[[nodiscard]] LookSummary look_summary_of(const core::ValidationLookRecord& record);

// Validates the study's lab runs against sim anytime-validly, given what the study recorded.
// Deterministic for given data, ledger and options. Refuses nothing: with no lab run it returns
// no member and an inconclusive overall verdict.
[[nodiscard]] AnytimeResult validate_anytime(const StudyData& data,
                                             const core::ValidationLedger& ledger,
                                             const AnytimeOptions& options);

// The chance that each scope's verdict is conclusive (not invalidated or contradicted) after
// more lab sessions, simulated from sim's own runs: pseudo lab runs on new instances are sim's
// residual noise (two-way instance × strategy fit per setup) plus each strategy's level, drawn
// per pseudo campaign from its current estimate and standard error (normal), added session by
// session to the current sequences and judged by the same rule.
struct Forecast {
  std::vector<std::string> scopes;                     // as AnytimeResult::scopes, then "overall"
  std::vector<int> runs_per_cell;                      // candidate totals: now + k · session runs
  std::vector<std::vector<double>> chance_conclusive;  // [scope][candidate]
  std::vector<std::optional<int>> runs_needed;         // per scope: smallest candidate with >= 80 %
  int replicates = 0;
  int sim_runs_per_cell = 1;  // assumed for new cells
};
[[nodiscard]] Forecast forecast_sessions(const StudyData& data,
                                         const core::ValidationLedger& ledger,
                                         const AnytimeOptions& options);

}  // namespace preylab::analysis
