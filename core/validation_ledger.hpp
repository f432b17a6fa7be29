#pragma once
// What a study remembers of its validations (docs/validation.md, "Looks"): the margins fixed at
// the first look, and every look — when it was taken, which design, and which matched cells it
// added to the anytime-valid sequences (lab runs paired with sim runs no earlier look used).
// Later looks rebuild the earlier ones from these records exactly, so a sequence never changes
// after the fact when runs are added, and the margin band does not move as cells arrive.
// Plain data; the study store (core/study_store.hpp) reads and writes it, analysis/ interprets it.
#include <string>
#include <vector>

namespace preylab::core {

// One member's margin and betting scale, fixed at the look that first saw the member.
struct ValidationMarginRecord {
  // The member: "SCOPE|METRIC|level|STRATEGY" (STRATEGY "*" = all strategies pooled) or
  // "SCOPE|METRIC|effect|A|B" (the strategy effect A − B); SCOPE a setup key or "all".
  std::string member;
  double margin = 0.0;         // ±margin, the metric's unit (absolute)
  double scale = 1.0;          // betting scale c of the member's sequence, the metric's unit
  double sim_reference = 0.0;  // sim's mean (level) or sim's effect A − B (effect) it came from
  std::string rule;            // as given: "10%" (of sim_reference) or "3" (absolute)
  int first_look = 0;          // the look that fixed it
};

// One matched cell of a look: a lab run (or several) of one strategy on one instance, paired
// with sim runs of the same cell that no earlier look used.
struct ValidationCellRecord {
  std::string setup;                     // core::Setup::key(), e.g. "4x0.01"
  std::string strategy;                  // e.g. "labella"
  std::string instance_id;               // the instance both sources ran on
  std::vector<std::string> lab_run_ids;  // run keys (core::run_key()), sorted
  std::vector<std::string> sim_run_ids;  // run keys, sorted
};

struct ValidationLookRecord {
  int look = 0;                    // 1, 2, ... in the order they were recorded
  std::string recorded_at;         // ISO 8601 UTC, set by the store when recorded
  std::string design;              // "anytime" or "fixed"
  int lab_runs = 0;                // lab runs in the study's matched cells at this look
  double lab_runs_per_cell = 0.0;  // lab runs per strategy x setup cell at this look (mean)
  std::string summary_json;        // the look's verdicts (docs/results-json.md, "looks[]")
  std::vector<ValidationCellRecord> cells;  // cells this look added (fixed design: none)
};

struct ValidationLedger {
  std::vector<ValidationMarginRecord> margins;  // sorted by member
  std::vector<ValidationLookRecord> looks;      // by look, ascending
  [[nodiscard]] bool empty() const { return looks.empty(); }
};

}  // namespace preylab::core
