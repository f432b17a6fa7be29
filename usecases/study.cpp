#include "usecases/study.hpp"

#include <utility>

namespace preylab::usecases {

core::Expected<StudyInput> load_study(const core::StudyStore& store, const std::string& path) {
  StudyInput loaded{analysis::gather(store.load_runs(), store.load_instances()),
                    store.content_hash()};
  if (loaded.data.runs.empty())
    return failure({}, "no-valid-run", "the study " + path + " holds no valid run");
  return loaded;
}

std::vector<core::Diagnostic> failure(std::vector<core::Diagnostic> causes, const std::string& code,
                                      const std::string& summary) {
  causes.push_back(core::Diagnostic{core::Severity::error, {}, code, summary});
  return causes;
}

}  // namespace preylab::usecases
