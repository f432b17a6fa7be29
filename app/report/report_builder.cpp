#include "app/report/report_builder.hpp"

#include <algorithm>
#include <sstream>

#include "app/report/figures.hpp"
#include "usecases/validate.hpp"

namespace preylab::report {

namespace v = analysis;

std::vector<const v::AnalysisResult*> Report::analysis_pointers() const {
  return usecases::pointers_of(analyses);
}

Report analysis_report(usecases::Analysis analysis, const v::HistogramOptions& histogram) {
  Report report;
  report.data = std::move(analysis.study.data);
  report.provenance = {"analyze", std::move(analysis.study.content_hash), analysis.options.seed,
                       analysis.options.resamples, analysis.source};
  report.threads = analysis.options.threads;
  report.analyses = std::move(analysis.analyses);
  const auto analyses = report.analysis_pointers();
  report.figures = analysis_figures(report.data, analyses, histogram);
  report.tables = v::analysis_tables(report.data, analyses);
  report.results = v::analysis_results_json(report.data, analyses, report.provenance);
  return report;
}

Report validation_report(usecases::Validation validation) {
  Report report;
  report.data = std::move(validation.study.data);
  const v::ValidationOptions& options = validation.options;
  report.provenance = {"validate", std::move(validation.study.content_hash), options.analysis.seed,
                       options.analysis.resamples, "both"};
  report.threads = options.analysis.threads;
  report.validation = std::move(validation.result);
  report.looks = std::move(validation.looks);
  report.figures =
      validation_figures(report.data, *report.validation, options.histogram, report.looks);
  report.tables = v::validation_tables(report.data, *report.validation, report.looks);
  report.results =
      v::validation_results_json(report.data, *report.validation, report.provenance, report.looks);
  return report;
}

std::string report_html(const Report& report) {
  return report.validation ? validation_html(report.data, *report.validation, report.figures,
                                             report.provenance, report.looks)
                           : analysis_html(report.data, report.analysis_pointers(), report.figures,
                                           report.provenance);
}

std::string write_report(const std::string& dir, const Report& report, bool pdf) {
  std::map<std::string, std::string> csv;
  for (const auto& [name, table] : report.tables)
    csv.emplace(name, core::csv_text(table));
  return write_report(dir, report_html(report), report.figures, csv, report.results, pdf,
                      v::worker_threads(report.threads));
}

std::string verdict_summary_text(const Report& report, const LookRecording& recording) {
  const v::StudyData& data = report.data;
  const v::ValidationResult& result = *report.validation;
  std::ostringstream out;
  const std::string real = source_label(core::RunSource::real, data);
  if (real != "real") {
    out << "Note: " << (real == "emulated" ? "every lab run" : "some lab runs") << " of this study "
        << (real == "emulated" ? "is" : "are")
        << " emulated (the simulator's lab profile), not recorded on robots.\n\n";
  }
  // Which design decided, and which look this is.
  const std::string design = design_text(result.design);
  const auto colon = design.find(": ");
  out << "Design: " << design.substr(0, colon) << " (" << design.substr(colon + 2) << "); "
      << look_text(report.looks) << ".\n\n";
  for (const auto& s : result.verdicts) {
    if (s.scope == "overall")
      continue;
    out << (s.scope == "all" ? std::string("All setups pooled") : "Setup " + s.scope) << ": "
        << s.verdict_text << ".\n";
    for (const auto& reason : s.reasons)
      out << "  " << reason << ".\n";
    for (const auto& note : s.notes)
      out << "  (also observed, not deciding) " << note << ".\n";
    out << '\n';
  }
  const auto& overall = result.verdicts.back();
  out << "Overall: " << overall.verdict_text << ".\n";
  for (const auto& note : overall.notes)
    out << "  " << note << ".\n";
  // What the study now remembers of this validation.
  const v::LookSummary* look = v::new_look_of(report.looks);
  if (recording.look) {
    out << "\nRecorded look " << *recording.look << " (" << v::to_string(result.design);
    if (result.design == v::ValidationDesign::fixed) {
      out << ") in the study: a fixed-N test is valid once, so later validations of this study "
             "use the anytime design.\n";
    } else {
      out << ", " << core::count_of(static_cast<std::size_t>(recording.cells), "new matched cell");
      if (recording.margins > 0)
        out << ", " << core::count_of(static_cast<std::size_t>(recording.margins), "margin")
            << " fixed";
      out << ") in the study: validate again after the next lab session.\n";
    }
  } else if (look == nullptr && !report.looks.empty()) {
    out << "\nNothing recorded: no lab run is new since look " << report.looks.back().look << ".\n";
  } else if (look == nullptr) {
    out << "\nNothing recorded: no lab run is matched with a sim run yet.\n";
  } else {
    out << "\nNothing recorded (look " << look->look << " was not written to the study).\n";
  }
  return out.str();
}

nlohmann::json analysis_summary_json(const Report& report, const std::string& index) {
  nlohmann::json out;
  out["schema_version"] = v::kResultsSchemaVersion;
  out["command"] = "analyze";
  out["report"] = index;
  out["provenance"] = report.results.value("provenance", nlohmann::json::object());
  out["study"] = report.results.value("study", nlohmann::json::object());
  out["friedman"] = report.results.value("friedman", nlohmann::json::array());
  out["pairwise"] = report.results.value("pairwise", nlohmann::json::array());
  return out;
}

nlohmann::json verdict_summary_json(const Report& report, const std::string& index,
                                    const LookRecording& recording) {
  nlohmann::json out;
  out["schema_version"] = v::kResultsSchemaVersion;
  out["command"] = "validate";
  out["report"] = index;
  out["study_content_hash"] = report.provenance.study_content_hash;
  out["seed"] = report.provenance.seed;
  out["emulated_real_runs"] = report.validation ? report.validation->emulated_runs : 0;
  out["real_runs"] = report.validation ? report.validation->real_runs : 0;
  out["design"] = report.results.value("design", nlohmann::json("anytime"));
  out["looks"] = report.results.value("looks", nlohmann::json::array());
  out["recorded_look"] = recording.look ? nlohmann::json(*recording.look) : nlohmann::json(nullptr);
  out["members"] = report.results.value("members", nlohmann::json::array());
  out["verdicts"] = report.results.value("verdicts", nlohmann::json::array());
  out["overall"] = out["verdicts"].empty() ? nlohmann::json(nullptr) : out["verdicts"].back();
  return out;
}

}  // namespace preylab::report
