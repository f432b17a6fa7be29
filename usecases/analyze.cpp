#include "usecases/analyze.hpp"

#include <array>
#include <utility>

#include "usecases/run_selection.hpp"

namespace preylab::usecases {

namespace v = analysis;

std::vector<const v::AnalysisResult*> pointers_of(const std::vector<v::AnalysisResult>& analyses) {
  std::vector<const v::AnalysisResult*> out;
  out.reserve(analyses.size());
  for (const auto& a : analyses)
    out.push_back(&a);
  return out;
}

std::vector<const v::AnalysisResult*> Analysis::pointers() const {
  return pointers_of(analyses);
}

core::Expected<Analysis> analyze(StudyInput study, const AnalyzeRequest& request) {
  Analysis out;
  out.study = std::move(study);
  out.source = request.source ? core::to_string(*request.source) : "both";
  out.options = request.options;
  if (request.source)
    out.study.data = select_source(std::move(out.study.data), *request.source);
  const v::StudyData& data = out.study.data;
  const v::AnalysisOptions& options = request.options;
  // One progress count over both sources: every test (analysis_steps).
  const std::array<core::RunSource, 2> sources = {core::RunSource::sim, core::RunSource::real};
  const std::array<int, 2> steps = {v::analysis_steps(data, sources[0]),
                                    v::analysis_steps(data, sources[1])};
  const int total = steps[0] + steps[1];
  int offset = 0;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (v::setups_of(data, sources[i]).empty())
      continue;
    v::AnalysisOptions source_options = options;
    if (options.progress) {
      source_options.progress = [&options, offset, total](int done, int) {
        options.progress(offset + done, total);
      };
    }
    out.analyses.push_back(v::analyze(data, sources[i], source_options));
    offset += steps[i];
  }
  if (out.analyses.empty())
    return failure({}, "no-valid-run", "the study holds no valid " + out.source + " run");
  out.options.progress = nullptr;  // the caller's counter is not kept past the analysis
  return out;
}

}  // namespace preylab::usecases
