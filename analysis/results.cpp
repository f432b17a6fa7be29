#include "analysis/results.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "analysis/text.hpp"
#include "preylab/version.hpp"

namespace preylab::analysis {

bool emulated_in(const StudyData& data, core::RunSource source,
                 const std::optional<core::Setup>& setup,
                 const std::optional<std::string>& strategy) {
  return std::any_of(data.runs.begin(), data.runs.end(), [&](const RunRecord& r) {
    return r.emulated && r.source == source && (!setup || r.setup == *setup) &&
           (!strategy || r.strategy == *strategy);
  });
}

namespace {
using nlohmann::json;

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
json optional_number(const std::optional<double>& v) {
  return v ? number(*v) : json(nullptr);
}
json optional_int(const std::optional<int>& v) {
  return v ? json(*v) : json(nullptr);
}

std::optional<core::Setup> scope_setup(const std::string& scope) {
  return core::Setup::from_key(scope);  // "all" is no setup
}

json provenance_json(const ResultsProvenance& p) {
  return json{{"tool", "preylab"},
              {"tool_version", std::string(preylab::kVersion)},
              {"git_hash", std::string(preylab::kGitHash)},
              {"command", p.command},
              {"study_content_hash", p.study_content_hash},
              {"seed", p.seed},
              {"resamples", p.resamples},
              {"source", p.source},
              {"alpha", 0.05},
              {"exact_max_pairs", 20}};
}

json friedman_json(const FriedmanRow& r) {
  return json{{"metric", metric_name(r.metric)},
              {"scope", r.scope},
              {"source", core::to_string(r.source)},
              {"statistic", number(r.statistic)},
              {"df", r.df},
              {"p_value", number(r.p_value)},
              {"n_blocks", r.n_blocks},
              {"floor_p", number(r.floor_p)},
              {"incomplete_blocks_dropped", r.incomplete_dropped}};
}

json pairwise_json(const PairwiseRow& r) {
  return json{{"metric", metric_name(r.metric)},
              {"scope", r.scope},
              {"source", core::to_string(r.source)},
              {"a", r.a},
              {"b", r.b},
              {"alternative", r.alternative},
              {"statistic", number(r.statistic)},
              {"mean_difference", number(r.mean_difference)},
              {"p_value", number(r.p_value)},
              {"p_adjusted", number(r.p_adjusted)},
              {"method", r.method},
              {"resamples", r.resamples},
              {"floor_p", number(r.floor_p)},
              {"floor_p_raw", number(r.floor_p_raw)},
              {"n_pairs", r.n_pairs},
              {"friedman_rejected", r.friedman_rejected},
              {"significant", r.significant},
              {"rank_biserial", number(r.rank_biserial)}};
}

json capture_json(const CaptureRow& r) {
  return json{{"source", core::to_string(r.source)},
              {"setup", r.setup.key()},
              {"strategy", r.strategy},
              {"percent", number(r.percent)},
              {"captured", r.captured},
              {"appeared", r.appeared},
              {"runs", r.runs},
              {"best", r.best}};
}

json box_json(const CellSample& c, Metric metric) {
  const BoxStats b = box_stats(metric == Metric::efficiency ? c.efficiency : c.captured_prey);
  json outliers = json::array();
  for (double v : b.outliers)
    outliers.push_back(number(v));
  return json{{"source", core::to_string(c.source)},
              {"setup", c.setup.key()},
              {"strategy", c.strategy},
              {"metric", metric_name(metric)},
              {"n", b.n},
              {"q1", number(b.q1)},
              {"median", number(b.median)},
              {"q3", number(b.q3)},
              {"whisker_low", number(b.whisker_low)},
              {"whisker_high", number(b.whisker_high)},
              {"outliers", outliers}};
}

// Every row with a source says whether emulated runs stand behind it, as the CSV tables do.
json with_emulated(json row, bool emulated) {
  row["emulated"] = emulated;
  return row;
}

void add_analysis(json& out, const AnalysisResult& a, const StudyData& data) {
  for (const auto& r : a.friedman) {
    out["friedman"].push_back(
        with_emulated(friedman_json(r), emulated_in(data, r.source, scope_setup(r.scope))));
  }
  for (const auto& r : a.pairwise) {
    out["pairwise"].push_back(
        with_emulated(pairwise_json(r), emulated_in(data, r.source, scope_setup(r.scope))));
  }
  for (const auto& r : a.capture_percent) {
    out["capture_percent"].push_back(
        with_emulated(capture_json(r), emulated_in(data, r.source, r.setup, r.strategy)));
  }
  for (const auto& c : a.cells) {
    for (Metric m : kMetrics) {
      out["box_plots"].push_back(
          with_emulated(box_json(c, m), emulated_in(data, c.source, c.setup, c.strategy)));
    }
  }
}

json empty_arrays(std::initializer_list<const char*> names) {
  json out = json::object();
  for (const char* n : names)
    out[n] = json::array();
  return out;
}

}  // namespace

json study_summary_json(const StudyData& data) {
  int sim = 0, real = 0, emulated = 0;
  json sessions = json::array();
  // One entry per session: its manifest, else (runs imported without one) date and operator.
  std::map<std::string, std::size_t> session_index;
  for (const RunRecord& r : data.runs) {
    (r.source == core::RunSource::sim ? sim : real) += 1;
    if (r.source == core::RunSource::real && r.emulated)
      ++emulated;
    if (r.source != core::RunSource::real)
      continue;
    const std::string key =
        r.session.empty() ? "date:" + r.session_date + "|" + r.operator_name : r.session;
    const auto [it, added] = session_index.try_emplace(key, sessions.size());
    if (added) {
      // The session's own notes: the first line (later lines are the run's).
      sessions.push_back(json{{"date", r.session_date},
                              {"operator", r.operator_name},
                              {"notes", r.notes.substr(0, r.notes.find('\n'))},
                              {"runs", 0},
                              {"setups", json::array()},
                              {"emulated", r.emulated}});
    }
    json& session = sessions[it->second];
    session["runs"] = session["runs"].get<int>() + 1;
    if (std::find(session["setups"].begin(), session["setups"].end(), r.setup.key()) ==
        session["setups"].end())
      session["setups"].push_back(r.setup.key());
    session["emulated"] = session["emulated"].get<bool>() || r.emulated;
  }
  json setups = json::array();
  for (const core::Setup& s : data.setups)
    setups.push_back(s.key());
  return json{{"valid_runs", data.runs.size()},
              {"sim_runs", sim},
              {"real_runs", real},
              {"emulated_real_runs", emulated},
              {"discarded_runs", data.discarded_runs},
              {"strategies", data.strategies},
              {"setups", setups},
              {"lab_sessions", sessions},
              {"notes", data.notes}};
}

json analysis_results_json(const StudyData& data,
                           const std::vector<const AnalysisResult*>& analyses,
                           const ResultsProvenance& provenance) {
  json out = empty_arrays({"friedman", "pairwise", "capture_percent", "box_plots"});
  out["schema_version"] = kResultsSchemaVersion;
  out["provenance"] = provenance_json(provenance);
  out["study"] = study_summary_json(data);
  for (const AnalysisResult* a : analyses)
    add_analysis(out, *a, data);
  return out;
}

namespace {

// The fixed design's look: the lab runs of the lab setups whose cell (setup, strategy, instance)
// has a sim run, and their mean per strategy × setup cell with lab runs.
LookSummary fixed_look(const StudyData& data, const ValidationResult& v, int look) {
  std::set<std::tuple<std::string, std::string, std::string>> sim_cells;
  for (const RunRecord& r : data.runs) {
    if (r.source == core::RunSource::sim)
      sim_cells.emplace(r.setup.key(), r.strategy, r.instance_id);
  }
  std::set<std::pair<std::string, std::string>> cells;
  int matched = 0;
  for (const RunRecord& r : data.runs) {
    if (r.source != core::RunSource::real ||
        std::find(v.real_setups.begin(), v.real_setups.end(), r.setup) == v.real_setups.end())
      continue;
    cells.emplace(r.setup.key(), r.strategy);
    matched += sim_cells.contains({r.setup.key(), r.strategy, r.instance_id}) ? 1 : 0;
  }
  LookSummary summary;
  summary.look = look;
  summary.design = to_string(ValidationDesign::fixed);
  summary.lab_runs = matched;
  summary.lab_runs_per_cell =
      cells.empty() ? 0.0 : static_cast<double>(matched) / static_cast<double>(cells.size());
  for (const ScopeVerdict& s : v.verdicts)
    summary.verdicts.emplace_back(s.scope, s.verdict);
  summary.is_new = true;
  return summary;
}

json path_point_json(const SequencePoint& p, bool e_values) {
  return json{{"look", p.look},
              {"cells", p.cells},
              {"lab_runs_per_cell", number(p.lab_runs_per_cell)},
              {"estimate", number(p.estimate)},
              {"low", number(p.low)},
              {"high", number(p.high)},
              {"log_e_beyond", e_values ? number(p.log_e_beyond) : json(nullptr)},
              {"log_e_differs", e_values ? number(p.log_e_differs) : json(nullptr)},
              {"log_e_opposite", e_values ? number(p.log_e_opposite) : json(nullptr)}};
}

json member_row(const MemberEvidence& m, const std::string& key,
                const std::optional<int>& inside_since, const std::optional<int>& beyond_since,
                const std::optional<int>& differs_since, const std::string& interval_name,
                json path) {
  const bool level = m.kind == MemberKind::level;
  return json{{"scope", m.scope},
              {"metric", metric_name(m.metric)},
              {"kind", to_string(m.kind)},
              {"strategy", level && m.strategy ? json(*m.strategy) : json(nullptr)},
              {"a", level ? json(nullptr) : json(m.a)},
              {"b", level ? json(nullptr) : json(m.b)},
              {"key", key},
              {"label", member_label(m)},
              {"cells", m.cells},
              {"margin", number(m.margin)},
              {"margin_rule", margin_text(m.margin_rule)},
              {"sim_reference", number(m.sim_reference)},
              {"estimate", number(m.estimate)},
              {"low", number(m.low)},
              {"high", number(m.high)},
              {"claim", to_string(claim_of(m))},
              {"inside", m.inside},
              {"differs", m.differs},
              {"beyond", m.beyond},
              {"opposite_sign", m.opposite_sign},
              {"inside_since", optional_int(inside_since)},
              {"beyond_since", optional_int(beyond_since)},
              {"differs_since", optional_int(differs_since)},
              {"runs_to_decide", optional_int(m.runs_to_decide)},
              {"sentence", describe_member(m, interval_name)},
              {"path", std::move(path)}};
}

// The ledger key of a fixed member, as the anytime design spells it.
std::string fixed_member_key(const MemberEvidence& m) {
  std::string key = m.scope + "|" + metric_name(m.metric) + "|" + to_string(m.kind) + "|";
  if (m.kind == MemberKind::level)
    return key + m.strategy.value_or("*");
  return key + m.a + "|" + m.b;
}

}  // namespace

std::vector<LookSummary> validation_looks(const StudyData& data, const ValidationResult& v,
                                          const core::ValidationLedger& ledger) {
  std::vector<LookSummary> looks;
  if (v.anytime)  // recorded looks with no unit are summarised from their records there
    return v.anytime->looks;
  int last = 0;
  for (const core::ValidationLookRecord& record : ledger.looks) {
    looks.push_back(look_summary_of(record));
    last = std::max(last, record.look);
  }
  if (!v.real_setups.empty())
    looks.push_back(fixed_look(data, v, last + 1));
  return looks;
}

const LookSummary* new_look_of(const std::vector<LookSummary>& looks) {
  for (const LookSummary& look : looks) {
    if (look.is_new)
      return &look;
  }
  return nullptr;
}

json look_json(const LookSummary& look, bool with_time) {
  json verdicts = json::array();
  for (const auto& [scope, verdict] : look.verdicts)
    verdicts.push_back(json{{"scope", scope}, {"verdict", to_string(verdict)}});
  json out{{"look", look.look}};
  if (with_time)
    out["recorded_at"] = look.recorded_at.empty() ? json(nullptr) : json(look.recorded_at);
  out["design"] = look.design;
  out["lab_runs"] = look.lab_runs;
  out["lab_runs_per_cell"] = number(look.lab_runs_per_cell);
  out["verdicts"] = verdicts;
  if (with_time)
    out["is_new"] = look.is_new;
  return out;
}

std::optional<core::ValidationLookRecord> fixed_look_record(const std::vector<LookSummary>& looks) {
  const LookSummary* look = new_look_of(looks);
  if (look == nullptr || look->design != to_string(ValidationDesign::fixed))
    return std::nullopt;
  core::ValidationLookRecord record;
  record.look = look->look;
  record.design = look->design;
  record.lab_runs = look->lab_runs;
  record.lab_runs_per_cell = look->lab_runs_per_cell;
  record.summary_json = look_summary_json_text(*look);
  return record;
}

SequencePoint fixed_member_point(const MemberEvidence& m, const std::vector<LookSummary>& looks) {
  const LookSummary* look = new_look_of(looks);
  SequencePoint p;
  p.look = look != nullptr ? look->look : 1;
  p.cells = m.cells;
  p.lab_runs_per_cell = look != nullptr ? look->lab_runs_per_cell : 0.0;
  p.estimate = m.estimate;
  p.low = m.low;
  p.high = m.high;
  return p;
}

json members_json(const ValidationResult& v, const std::vector<LookSummary>& looks) {
  json out = json::array();
  if (v.anytime) {
    for (const SequenceMember& m : v.anytime->members) {
      json path = json::array();
      for (const SequencePoint& p : m.path)
        path.push_back(path_point_json(p, true));
      out.push_back(member_row(m.evidence, m.key, m.inside_since, m.beyond_since, m.differs_since,
                               "CS", std::move(path)));
    }
    return out;
  }
  // The fixed design: one interval, at its own look; a claim holds since that look.
  for (const MemberEvidence& m : v.fixed_members) {
    const SequencePoint p = fixed_member_point(m, looks);
    const auto since = [&](bool claim) {
      return claim ? std::optional<int>(p.look) : std::nullopt;
    };
    out.push_back(member_row(m, fixed_member_key(m), since(m.inside), since(m.beyond),
                             since(m.differs), "CI", json::array({path_point_json(p, false)})));
  }
  return out;
}

json validation_results_json(const StudyData& data, const ValidationResult& v,
                             const ResultsProvenance& provenance,
                             const core::ValidationLedger& ledger) {
  return validation_results_json(data, v, provenance, validation_looks(data, v, ledger));
}

namespace {

// validation[], discrepancy[] and effect_sizes[]: the pairwise decisions, sim − lab differences
// and effect sizes.
void add_decision_rows(json& out, const ValidationResult& v) {
  for (const DecisionRow& r : v.decisions) {
    out["validation"].push_back(json{{"setup", r.setup},
                                     {"metric", metric_name(r.metric)},
                                     {"a", r.a},
                                     {"b", r.b},
                                     {"sim_decision", to_string(r.sim_decision)},
                                     {"real_decision", to_string(r.real_decision)},
                                     {"agreement", to_string(r.agreement)},
                                     {"sim_p_adjusted", number(r.sim_p_adjusted)},
                                     {"real_p_adjusted", number(r.real_p_adjusted)},
                                     {"sim_n", r.sim_n},
                                     {"real_n", r.real_n},
                                     {"floor_p", number(r.floor_p)},
                                     {"real_can_reach_alpha", r.real_can_reach_alpha},
                                     {"n_for_alpha", optional_int(r.n_for_alpha)},
                                     {"n_needed", optional_int(r.n_needed)},
                                     {"power_at_real_n", optional_number(r.power_at_real_n)},
                                     {"reason", r.reason}});
  }
  for (const DiscrepancyRow& r : v.discrepancy) {
    json d = json::array();
    for (double x : r.differences)
      d.push_back(number(x));
    out["discrepancy"].push_back(
        json{{"setup", r.setup},
             {"strategy", r.strategy},
             {"metric", metric_name(r.metric)},
             {"n", r.n},
             {"differences", d},
             {"mean_difference", number(r.mean_difference)},
             {"ci_low", optional_number(r.ci_low)},
             {"ci_high", optional_number(r.ci_high)},
             {"smallest_margin", optional_number(r.smallest_margin)},
             {"requested_margin", optional_number(r.requested_margin)},
             {"equivalent_at_margin",
              r.equivalent_at_margin ? json(*r.equivalent_at_margin) : json(nullptr)},
             {"note", r.note}});
  }
  for (const EffectRow& r : v.effects) {
    out["effect_sizes"].push_back(
        json{{"setup", r.setup},
             {"metric", metric_name(r.metric)},
             {"a", r.a},
             {"b", r.b},
             {"sim_n", r.sim_n},
             {"real_n", r.real_n},
             {"sim_rank_biserial", number(r.sim_rank_biserial)},
             {"real_rank_biserial", number(r.real_rank_biserial)},
             {"sim_ci", {number(r.sim_ci_low), number(r.sim_ci_high)}},
             {"predicted_interval_at_real_n", {number(r.predicted_low), number(r.predicted_high)}},
             {"sim_cliffs_delta", number(r.sim_cliffs_delta)},
             {"real_cliffs_delta", number(r.real_cliffs_delta)},
             {"sim_a12", number(r.sim_a12)},
             {"real_a12", number(r.real_a12)},
             {"direction_agrees", r.direction_agrees},
             {"compatible", r.compatible}});
  }
}

// rank_agreement[], histogram_distances[] and histograms[].
void add_distribution_rows(json& out, const StudyData& data, const ValidationResult& v) {
  for (const RankRow& r : v.ranks) {
    out["rank_agreement"].push_back(json{{"metric", metric_name(r.metric)},
                                         {"cells", r.cells},
                                         {"cell_labels", r.cell_labels},
                                         {"sim_means", r.sim_means},
                                         {"real_means", r.real_means},
                                         {"kendall_tau_b", number(r.tau_b)},
                                         {"p_greater", number(r.p_greater)},
                                         {"p_two_sided", number(r.p_two_sided)},
                                         {"exact", r.exact},
                                         {"pearson", number(r.pearson)},
                                         {"note", r.note}});
  }
  for (const HistogramDistanceRow& r : v.histogram_distances) {
    out["histogram_distances"].push_back(
        json{{"setup", r.setup},
             {"strategy", r.strategy},
             {"sim_runs", r.sim_runs},
             {"real_runs", r.real_runs},
             {"sim_robots", r.sim_robots},
             {"real_robots", r.real_robots},
             {"wasserstein1_s", number(r.wasserstein1_s)},
             {"ks", number(r.ks)},
             {"p_wasserstein", number(r.p_wasserstein)},
             {"p_ks", number(r.p_ks)},
             {"p_wasserstein_adjusted", number(r.p_wasserstein_adjusted)},
             {"permutations", r.permutations},
             {"effective_n", r.effective_n}});
  }
  for (const Histogram& h : v.histograms) {
    out["histograms"].push_back(json{{"source", core::to_string(h.source)},
                                     {"emulated", emulated_in(data, h.source, h.setup, h.strategy)},
                                     {"setup", h.setup.key()},
                                     {"strategy", h.strategy},
                                     {"low_s", h.axis.low_s},
                                     {"high_s", h.axis.high_s},
                                     {"bin_width_s", h.axis.bin_width_s},
                                     {"counts", h.counts},
                                     {"robots", h.robots},
                                     {"runs", h.runs},
                                     {"below_range", h.below_range},
                                     {"above_range", h.above_range}});
  }
}

// family[], levels[] and effects[]: the checks that can contradict.
void add_check_rows(json& out, const ValidationResult& v) {
  out["family"] = json::array();
  for (const FamilyTest& f : v.checks.family) {
    out["family"].push_back(json{{"scope", f.scope},
                                 {"metric", metric_name(f.metric)},
                                 {"kind", to_string(f.kind)},
                                 {"p_value", number(f.p_value)},
                                 {"p_holm", number(f.p_holm)},
                                 {"rejected", f.rejected},
                                 {"sentence", f.sentence}});
  }
  out["levels"] = json::array();
  for (const LevelCheck& l : v.checks.levels) {
    out["levels"].push_back(json{{"scope", l.scope},
                                 {"metric", metric_name(l.metric)},
                                 {"strategy", l.strategy ? json(*l.strategy) : json(nullptr)},
                                 {"cells", l.cells},
                                 {"real_runs", l.real_runs},
                                 {"emulated_runs", l.emulated_runs},
                                 {"sim_mean", number(l.sim_mean)},
                                 {"real_mean", number(l.real_mean)},
                                 {"difference", number(l.difference)},
                                 {"ci_low", number(l.ci_low)},
                                 {"ci_high", number(l.ci_high)},
                                 {"margin", number(l.margin)},
                                 {"margin_rule", margin_text(l.margin_rule)},
                                 {"p_equivalence", number(l.p_equivalence)},
                                 {"equivalent", l.equivalent},
                                 {"p_difference", number(l.p_difference)},
                                 {"runs_for_equivalence", optional_int(l.runs_for_equivalence)},
                                 {"sentence", describe_level(l)}});
  }
  out["effects"] = json::array();
  for (const EffectCheck& x : v.checks.effects) {
    json pairs = json::array();
    for (const PairEffect& p : x.pairs) {
      pairs.push_back(json{{"a", p.a},
                           {"b", p.b},
                           {"instances", p.instances},
                           {"sim_effect", number(p.sim_effect)},
                           {"real_effect", number(p.real_effect)},
                           {"difference", number(p.difference)},
                           {"ci_low", number(p.ci_low)},
                           {"ci_high", number(p.ci_high)}});
    }
    out["effects"].push_back(json{{"scope", x.scope},
                                  {"metric", metric_name(x.metric)},
                                  {"cells", x.cells},
                                  {"strategies", x.strategies},
                                  {"statistic", number(x.statistic)},
                                  {"p_value", number(x.p_value)},
                                  {"exact", x.exact},
                                  {"pairs", pairs}});
  }
}

}  // namespace

json validation_results_json(const StudyData& data, const ValidationResult& v,
                             const ResultsProvenance& provenance,
                             const std::vector<LookSummary>& looks) {
  json out = analysis_results_json(data, {&v.sim, &v.real}, provenance);
  out["design"] = to_string(v.design);
  out["looks"] = json::array();
  for (const LookSummary& look : looks)
    out["looks"].push_back(look_json(look));
  out["members"] = members_json(v, looks);
  for (const auto& r : v.sim_matched_friedman) {
    json row = friedman_json(r);
    row["scope"] = "real-setups";
    out["friedman"].push_back(row);
  }
  for (const auto& r : v.sim_matched_pairwise) {
    json row = pairwise_json(r);
    row["scope"] = "real-setups";
    out["pairwise"].push_back(row);
  }
  json real_setups = json::array();
  for (const core::Setup& s : v.real_setups)
    real_setups.push_back(s.key());
  out["real_setups"] = real_setups;
  out["unmatched_real_runs"] = v.unmatched_real_runs;
  for (const char* n : {"validation", "discrepancy", "effect_sizes", "rank_agreement",
                        "histogram_distances", "histograms", "verdicts"}) {
    out[n] = json::array();
  }
  add_decision_rows(out, v);
  add_distribution_rows(out, data, v);
  add_check_rows(out, v);
  for (const ScopeVerdict& s : v.verdicts) {
    out["verdicts"].push_back(json{{"scope", s.scope},
                                   {"verdict", to_string(s.verdict)},
                                   {"verdict_text", s.verdict_text},
                                   {"runs_needed", optional_int(s.runs_needed)},
                                   {"reasons", s.reasons},
                                   {"notes", s.notes}});
  }
  return out;
}

namespace {

using core::Cell;
using core::Table;

Cell yes_no(bool value) {
  return Cell::of_bool(value);
}

Cell optional_cell(const std::optional<double>& v) {
  return Cell::of_optional(v);
}

Cell optional_count(const std::optional<int>& v) {
  return Cell::of_optional(v);
}

}  // namespace

core::Table histogram_table(const StudyData& data, const std::vector<Histogram>& histograms) {
  Table t({"source", "emulated", "setup", "colony_size", "prey_probability_per_s", "strategy",
           "bin_low_s", "bin_high_s", "count", "robots", "runs"});
  for (const Histogram& h : histograms) {
    const bool emulated = emulated_in(data, h.source, h.setup, h.strategy);
    for (int i = 0; i < static_cast<int>(h.counts.size()); ++i) {
      t.add({Cell::of(core::to_string(h.source)), yes_no(emulated), Cell::of(h.setup.key()),
             Cell::of_int(h.setup.colony_size), Cell::of(h.setup.prey_probability),
             Cell::of(h.strategy), Cell::of(h.axis.edge(i)),
             Cell::of(std::min(h.axis.edge(i + 1), h.axis.high_s)),
             Cell::of_int(h.counts[static_cast<std::size_t>(i)]), Cell::of_int(h.robots),
             Cell::of_int(h.runs)});
    }
  }
  return t;
}

core::Table run_metrics_table(const StudyData& data) {
  Table t({"run_id", "source", "emulated", "setup", "colony_size", "prey_probability_per_s",
           "strategy", "instance_id", "seed", "retrieved_prey", "appeared_prey",
           "colony_duty_time_s", "efficiency_prey_per_duty_h", "capture_ratio"});
  for (const RunRecord& r : data.runs) {
    t.add({Cell::of(r.run_id), Cell::of(core::to_string(r.source)), yes_no(r.emulated),
           Cell::of(r.setup.key()), Cell::of_int(r.setup.colony_size),
           Cell::of(r.setup.prey_probability), Cell::of(r.strategy), Cell::of(r.instance_id),
           Cell::of_optional(r.seed), Cell::of_int(r.metrics.retrieved_prey),
           Cell::of_int(r.metrics.appeared_prey), Cell::of(r.metrics.colony_duty_time_s),
           Cell::of(r.metrics.efficiency_prey_per_duty_h), Cell::of(r.metrics.capture_ratio)});
  }
  return t;
}

std::map<std::string, Table> analysis_tables(const StudyData& data,
                                             const std::vector<const AnalysisResult*>& analyses) {
  Table friedman({"source", "emulated", "metric", "scope", "statistic", "df", "p_value", "n_blocks",
                  "floor_p"});
  Table pairwise({"source", "emulated", "metric", "scope", "a", "b", "alternative", "statistic",
                  "mean_difference", "p_value", "p_adjusted", "method", "resamples", "floor_p",
                  "n_pairs", "significant", "rank_biserial"});
  Table capture({"source", "emulated", "setup", "colony_size", "prey_probability_per_s", "strategy",
                 "percent", "captured", "appeared", "runs", "best"});
  for (const AnalysisResult* a : analyses) {
    for (const auto& r : a->friedman) {
      friedman.add({Cell::of(core::to_string(r.source)),
                    yes_no(emulated_in(data, r.source, scope_setup(r.scope))),
                    Cell::of(metric_name(r.metric)), Cell::of(r.scope), Cell::of(r.statistic),
                    Cell::of_int(r.df), Cell::of(r.p_value), Cell::of_int(r.n_blocks),
                    Cell::of(r.floor_p)});
    }
    for (const auto& r : a->pairwise) {
      pairwise.add({Cell::of(core::to_string(r.source)),
                    yes_no(emulated_in(data, r.source, scope_setup(r.scope))),
                    Cell::of(metric_name(r.metric)), Cell::of(r.scope), Cell::of(r.a),
                    Cell::of(r.b), Cell::of(r.alternative), Cell::of(r.statistic),
                    Cell::of(r.mean_difference), Cell::of(r.p_value), Cell::of(r.p_adjusted),
                    Cell::of(r.method), Cell::of_int(r.resamples), Cell::of(r.floor_p),
                    Cell::of_int(r.n_pairs), yes_no(r.significant), Cell::of(r.rank_biserial)});
    }
    for (const auto& r : a->capture_percent) {
      capture.add({Cell::of(core::to_string(r.source)),
                   yes_no(emulated_in(data, r.source, r.setup, r.strategy)),
                   Cell::of(r.setup.key()), Cell::of_int(r.setup.colony_size),
                   Cell::of(r.setup.prey_probability), Cell::of(r.strategy), Cell::of(r.percent),
                   Cell::of_int(r.captured), Cell::of_int(r.appeared), Cell::of_int(r.runs),
                   yes_no(r.best)});
    }
  }
  std::map<std::string, Table> tables;
  tables.emplace("friedman.csv", std::move(friedman));
  tables.emplace("pairwise.csv", std::move(pairwise));
  tables.emplace("capture_percent.csv", std::move(capture));
  tables.emplace("run_metrics.csv", run_metrics_table(data));
  return tables;
}

namespace {
// A JSON value as a table cell (null: missing).
Cell json_cell(const json& value) {
  if (value.is_null())
    return Cell::missing();
  if (value.is_boolean())
    return yes_no(value.get<bool>());
  if (value.is_number_integer())
    return Cell::of_int(value.get<std::int64_t>());
  if (value.is_number())
    return Cell::of(value.get<double>());
  return Cell::of(value.is_string() ? value.get<std::string>() : value.dump());
}

Table rows_table(const std::vector<std::string>& columns, const json& rows) {
  Table t(columns);
  for (const json& row : rows) {
    std::vector<Cell> cells;
    cells.reserve(columns.size());
    for (const std::string& c : columns)
      cells.push_back(row.contains(c) ? json_cell(row[c]) : Cell::missing());
    t.add(std::move(cells));
  }
  return t;
}
}  // namespace

std::map<std::string, Table> validation_tables(const StudyData& data, const ValidationResult& v,
                                               const std::vector<LookSummary>& looks) {
  std::map<std::string, Table> tables = analysis_tables(data, {&v.sim, &v.real});
  // looks.csv: one row per look and scope; members.csv: one row per member at this look.
  json look_rows = json::array();
  for (const LookSummary& look : looks) {
    json row = look_json(look);
    for (const auto& [scope, verdict] : look.verdicts) {
      row["scope"] = scope;
      row["verdict"] = to_string(verdict);
      look_rows.push_back(row);
    }
    if (look.verdicts.empty()) {
      row["scope"] = nullptr;
      row["verdict"] = nullptr;
      look_rows.push_back(row);
    }
  }
  tables.insert_or_assign(
      "looks.csv", rows_table({"look", "recorded_at", "design", "lab_runs", "lab_runs_per_cell",
                               "is_new", "scope", "verdict"},
                              look_rows));
  tables.insert_or_assign("members.csv", rows_table({"scope",
                                                     "metric",
                                                     "kind",
                                                     "strategy",
                                                     "a",
                                                     "b",
                                                     "cells",
                                                     "margin",
                                                     "margin_rule",
                                                     "sim_reference",
                                                     "estimate",
                                                     "low",
                                                     "high",
                                                     "claim",
                                                     "inside",
                                                     "differs",
                                                     "beyond",
                                                     "opposite_sign",
                                                     "inside_since",
                                                     "beyond_since",
                                                     "differs_since",
                                                     "runs_to_decide"},
                                                    members_json(v, looks)));
  Table decisions({"setup", "metric", "a", "b", "sim_decision", "real_decision", "sim_p_adjusted",
                   "real_p_adjusted", "sim_n", "real_n", "floor_p", "real_can_reach_alpha",
                   "n_for_alpha", "n_needed", "power_at_real_n", "agreement"});
  for (const auto& r : v.decisions) {
    decisions.add({Cell::of(r.setup), Cell::of(metric_name(r.metric)), Cell::of(r.a), Cell::of(r.b),
                   Cell::of(to_string(r.sim_decision)), Cell::of(to_string(r.real_decision)),
                   Cell::of(r.sim_p_adjusted), Cell::of(r.real_p_adjusted), Cell::of_int(r.sim_n),
                   Cell::of_int(r.real_n), Cell::of(r.floor_p), yes_no(r.real_can_reach_alpha),
                   optional_count(r.n_for_alpha), optional_count(r.n_needed),
                   optional_cell(r.power_at_real_n), Cell::of(to_string(r.agreement))});
  }
  Table discrepancy({"setup", "strategy", "metric", "n", "mean_difference", "ci_low", "ci_high",
                     "smallest_margin", "requested_margin", "equivalent_at_margin"});
  for (const auto& r : v.discrepancy) {
    discrepancy.add({Cell::of(r.setup), Cell::of(r.strategy), Cell::of(metric_name(r.metric)),
                     Cell::of_int(r.n), Cell::of(r.mean_difference), optional_cell(r.ci_low),
                     optional_cell(r.ci_high), optional_cell(r.smallest_margin),
                     optional_cell(r.requested_margin), Cell::of_optional(r.equivalent_at_margin)});
  }
  Table effects({"setup", "metric", "a", "b", "sim_n", "real_n", "sim_rank_biserial",
                 "real_rank_biserial", "sim_ci_low", "sim_ci_high", "predicted_low",
                 "predicted_high", "sim_cliffs_delta", "real_cliffs_delta", "sim_a12", "real_a12",
                 "direction_agrees", "compatible"});
  for (const auto& r : v.effects) {
    effects.add({Cell::of(r.setup), Cell::of(metric_name(r.metric)), Cell::of(r.a), Cell::of(r.b),
                 Cell::of_int(r.sim_n), Cell::of_int(r.real_n), Cell::of(r.sim_rank_biserial),
                 Cell::of(r.real_rank_biserial), Cell::of(r.sim_ci_low), Cell::of(r.sim_ci_high),
                 Cell::of(r.predicted_low), Cell::of(r.predicted_high),
                 Cell::of(r.sim_cliffs_delta), Cell::of(r.real_cliffs_delta), Cell::of(r.sim_a12),
                 Cell::of(r.real_a12), yes_no(r.direction_agrees), yes_no(r.compatible)});
  }
  Table ranks({"metric", "cells", "kendall_tau_b", "p_greater", "p_two_sided", "exact", "pearson"});
  for (const auto& r : v.ranks) {
    ranks.add({Cell::of(metric_name(r.metric)), Cell::of_int(r.cells), Cell::of(r.tau_b),
               Cell::of(r.p_greater), Cell::of(r.p_two_sided), yes_no(r.exact),
               Cell::of(r.pearson)});
  }
  Table distances({"setup", "strategy", "sim_runs", "real_runs", "sim_robots", "real_robots",
                   "wasserstein1_s", "ks", "p_wasserstein", "p_ks", "p_wasserstein_adjusted",
                   "permutations"});
  for (const auto& r : v.histogram_distances) {
    distances.add({Cell::of(r.setup), Cell::of(r.strategy), Cell::of_int(r.sim_runs),
                   Cell::of_int(r.real_runs), Cell::of_int(r.sim_robots),
                   Cell::of_int(r.real_robots), Cell::of(r.wasserstein1_s), Cell::of(r.ks),
                   Cell::of(r.p_wasserstein), Cell::of(r.p_ks), Cell::of(r.p_wasserstein_adjusted),
                   Cell::of_int(r.permutations)});
  }
  Table verdicts({"scope", "verdict", "verdict_text", "reasons"});
  for (const auto& s : v.verdicts) {
    std::string reasons;
    for (const auto& r : s.reasons)
      reasons += (reasons.empty() ? "" : " | ") + r;
    verdicts.add({Cell::of(s.scope), Cell::of(to_string(s.verdict)), Cell::of(s.verdict_text),
                  Cell::of(reasons)});
  }
  tables.insert_or_assign("validation.csv", std::move(decisions));
  tables.insert_or_assign("discrepancy.csv", std::move(discrepancy));
  tables.insert_or_assign("effect_sizes.csv", std::move(effects));
  tables.insert_or_assign("rank_agreement.csv", std::move(ranks));
  tables.insert_or_assign("histogram_distances.csv", std::move(distances));
  tables.insert_or_assign("histograms.csv", histogram_table(data, v.histograms));
  tables.insert_or_assign("verdicts.csv", std::move(verdicts));
  return tables;
}

}  // namespace preylab::analysis
