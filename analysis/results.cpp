#include "analysis/results.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "analysis/text.hpp"
#include "preylab/version.hpp"

namespace preylab::analysis {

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

void add_analysis(json& out, const AnalysisResult& a) {
  for (const auto& r : a.friedman)
    out["friedman"].push_back(friedman_json(r));
  for (const auto& r : a.pairwise)
    out["pairwise"].push_back(pairwise_json(r));
  for (const auto& r : a.capture_percent)
    out["capture_percent"].push_back(capture_json(r));
  for (const auto& c : a.cells) {
    for (Metric m : kMetrics)
      out["box_plots"].push_back(box_json(c, m));
  }
}

json empty_arrays(std::initializer_list<const char*> names) {
  json out = json::object();
  for (const char* n : names)
    out[n] = json::array();
  return out;
}

std::string csv_number(double v) {
  return number_text(v);
}
std::string csv_optional(const std::optional<double>& v) {
  return v ? number_text(*v) : "NA";
}
}  // namespace

json study_summary_json(const StudyData& data) {
  int sim = 0, real = 0, emulated = 0;
  json sessions = json::array();
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  for (const RunRecord& r : data.runs) {
    (r.source == core::RunSource::sim ? sim : real) += 1;
    if (r.source == core::RunSource::real && r.emulated)
      ++emulated;
    if (r.source == core::RunSource::real &&
        seen.insert({r.session_date, r.operator_name, r.notes}).second) {
      sessions.push_back(json{{"date", r.session_date},
                              {"operator", r.operator_name},
                              {"notes", r.notes},
                              {"emulated", r.emulated}});
    }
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
    add_analysis(out, *a);
  return out;
}

json validation_results_json(const StudyData& data, const ValidationResult& v,
                             const ResultsProvenance& provenance) {
  json out = analysis_results_json(data, {&v.sim, &v.real}, provenance);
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

std::map<std::string, std::string> analysis_tables(
    const StudyData& data, const std::vector<const AnalysisResult*>& analyses) {
  std::ostringstream friedman, pairwise, capture, runs;
  friedman << "source,metric,scope,statistic,df,p_value,n_blocks,floor_p\n";
  pairwise
      << "source,metric,scope,a,b,alternative,statistic,mean_difference,p_value,p_adjusted,method,"
         "resamples,floor_p,n_pairs,significant,rank_biserial\n";
  capture << "source,setup,colony_size,prey_probability_per_s,strategy,percent,captured,appeared,"
             "runs,best\n";
  for (const AnalysisResult* a : analyses) {
    for (const auto& r : a->friedman) {
      friedman << core::to_string(r.source) << ',' << metric_name(r.metric) << ',' << r.scope << ','
               << csv_number(r.statistic) << ',' << r.df << ',' << csv_number(r.p_value) << ','
               << r.n_blocks << ',' << csv_number(r.floor_p) << '\n';
    }
    for (const auto& r : a->pairwise) {
      pairwise << core::to_string(r.source) << ',' << metric_name(r.metric) << ',' << r.scope << ','
               << csv_field(r.a) << ',' << csv_field(r.b) << ',' << r.alternative << ','
               << csv_number(r.statistic) << ',' << csv_number(r.mean_difference) << ','
               << csv_number(r.p_value) << ',' << csv_number(r.p_adjusted) << ',' << r.method << ','
               << r.resamples << ',' << csv_number(r.floor_p) << ',' << r.n_pairs << ','
               << (r.significant ? "TRUE" : "FALSE") << ',' << csv_number(r.rank_biserial) << '\n';
    }
    for (const auto& r : a->capture_percent) {
      capture << core::to_string(r.source) << ',' << r.setup.key() << ',' << r.setup.colony_size
              << ',' << csv_number(r.setup.prey_probability) << ',' << csv_field(r.strategy) << ','
              << csv_number(r.percent) << ',' << r.captured << ',' << r.appeared << ',' << r.runs
              << ',' << (r.best ? "TRUE" : "FALSE") << '\n';
    }
  }
  runs << "run_id,source,emulated,setup,strategy,instance_id,seed,retrieved_prey,appeared_prey,"
          "colony_duty_time_s,efficiency_prey_per_duty_h,capture_ratio\n";
  for (const RunRecord& r : data.runs) {
    runs << csv_field(r.run_id) << ',' << core::to_string(r.source) << ','
         << (r.emulated ? "TRUE" : "FALSE") << ',' << r.setup.key() << ',' << csv_field(r.strategy)
         << ',' << csv_field(r.instance_id) << ',' << (r.seed ? std::to_string(*r.seed) : "NA")
         << ',' << r.metrics.retrieved_prey << ',' << r.metrics.appeared_prey << ','
         << csv_number(r.metrics.colony_duty_time_s) << ','
         << csv_number(r.metrics.efficiency_prey_per_duty_h) << ','
         << csv_number(r.metrics.capture_ratio) << '\n';
  }
  return {{"friedman.csv", friedman.str()},
          {"pairwise.csv", pairwise.str()},
          {"capture_percent.csv", capture.str()},
          {"run_metrics.csv", runs.str()}};
}

std::map<std::string, std::string> validation_tables(const StudyData& data,
                                                     const ValidationResult& v) {
  std::map<std::string, std::string> tables = analysis_tables(data, {&v.sim, &v.real});
  std::ostringstream decisions, discrepancy, effects, ranks, distances, histograms, verdicts;
  decisions
      << "setup,metric,a,b,sim_decision,real_decision,sim_p_adjusted,real_p_adjusted,sim_n,real_n,"
         "floor_p,real_can_reach_alpha,n_for_alpha,n_needed,power_at_real_n,agreement\n";
  for (const auto& r : v.decisions) {
    decisions << r.setup << ',' << metric_name(r.metric) << ',' << csv_field(r.a) << ','
              << csv_field(r.b) << ',' << to_string(r.sim_decision) << ','
              << to_string(r.real_decision) << ',' << csv_number(r.sim_p_adjusted) << ','
              << csv_number(r.real_p_adjusted) << ',' << r.sim_n << ',' << r.real_n << ','
              << csv_number(r.floor_p) << ',' << (r.real_can_reach_alpha ? "TRUE" : "FALSE") << ','
              << (r.n_for_alpha ? std::to_string(*r.n_for_alpha) : "NA") << ','
              << (r.n_needed ? std::to_string(*r.n_needed) : "NA") << ','
              << csv_optional(r.power_at_real_n) << ',' << csv_field(to_string(r.agreement))
              << '\n';
  }
  discrepancy
      << "setup,strategy,metric,n,mean_difference,ci_low,ci_high,smallest_margin,requested_margin,"
         "equivalent_at_margin\n";
  for (const auto& r : v.discrepancy) {
    discrepancy << r.setup << ',' << csv_field(r.strategy) << ',' << metric_name(r.metric) << ','
                << r.n << ',' << csv_number(r.mean_difference) << ',' << csv_optional(r.ci_low)
                << ',' << csv_optional(r.ci_high) << ',' << csv_optional(r.smallest_margin) << ','
                << csv_optional(r.requested_margin) << ','
                << (r.equivalent_at_margin ? (*r.equivalent_at_margin ? "TRUE" : "FALSE") : "NA")
                << '\n';
  }
  effects << "setup,metric,a,b,sim_n,real_n,sim_rank_biserial,real_rank_biserial,sim_ci_low,sim_ci_"
             "high,"
             "predicted_low,predicted_high,sim_cliffs_delta,real_cliffs_delta,sim_a12,real_a12,"
             "direction_agrees,compatible\n";
  for (const auto& r : v.effects) {
    effects << r.setup << ',' << metric_name(r.metric) << ',' << csv_field(r.a) << ','
            << csv_field(r.b) << ',' << r.sim_n << ',' << r.real_n << ','
            << csv_number(r.sim_rank_biserial) << ',' << csv_number(r.real_rank_biserial) << ','
            << csv_number(r.sim_ci_low) << ',' << csv_number(r.sim_ci_high) << ','
            << csv_number(r.predicted_low) << ',' << csv_number(r.predicted_high) << ','
            << csv_number(r.sim_cliffs_delta) << ',' << csv_number(r.real_cliffs_delta) << ','
            << csv_number(r.sim_a12) << ',' << csv_number(r.real_a12) << ','
            << (r.direction_agrees ? "TRUE" : "FALSE") << ',' << (r.compatible ? "TRUE" : "FALSE")
            << '\n';
  }
  ranks << "metric,cells,kendall_tau_b,p_greater,p_two_sided,exact,pearson\n";
  for (const auto& r : v.ranks) {
    ranks << metric_name(r.metric) << ',' << r.cells << ',' << csv_number(r.tau_b) << ','
          << csv_number(r.p_greater) << ',' << csv_number(r.p_two_sided) << ','
          << (r.exact ? "TRUE" : "FALSE") << ',' << csv_number(r.pearson) << '\n';
  }
  distances << "setup,strategy,sim_runs,real_runs,sim_robots,real_robots,wasserstein1_s,ks,p_"
               "wasserstein,p_ks,"
               "p_wasserstein_adjusted,permutations\n";
  for (const auto& r : v.histogram_distances) {
    distances << r.setup << ',' << csv_field(r.strategy) << ',' << r.sim_runs << ',' << r.real_runs
              << ',' << r.sim_robots << ',' << r.real_robots << ',' << csv_number(r.wasserstein1_s)
              << ',' << csv_number(r.ks) << ',' << csv_number(r.p_wasserstein) << ','
              << csv_number(r.p_ks) << ',' << csv_number(r.p_wasserstein_adjusted) << ','
              << r.permutations << '\n';
  }
  write_histogram_csv(histograms, v.histograms);
  verdicts << "scope,verdict,verdict_text,reasons\n";
  for (const auto& s : v.verdicts) {
    std::string reasons;
    for (const auto& r : s.reasons)
      reasons += (reasons.empty() ? "" : " | ") + r;
    verdicts << s.scope << ',' << to_string(s.verdict) << ',' << csv_field(s.verdict_text) << ','
             << csv_field(reasons) << '\n';
  }
  tables["validation.csv"] = decisions.str();
  tables["discrepancy.csv"] = discrepancy.str();
  tables["effect_sizes.csv"] = effects.str();
  tables["rank_agreement.csv"] = ranks.str();
  tables["histogram_distances.csv"] = distances.str();
  tables["histograms.csv"] = histograms.str();
  tables["verdicts.csv"] = verdicts.str();
  return tables;
}

}  // namespace preylab::analysis
