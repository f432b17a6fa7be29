#include "usecases/run_selection.hpp"

#include <algorithm>
#include <set>
#include <utility>

namespace preylab::usecases {

namespace {

template <class T>
bool listed(const std::vector<T>& wanted, const T& value) {
  return wanted.empty() || std::find(wanted.begin(), wanted.end(), value) != wanted.end();
}

}  // namespace

bool RunSelection::contains(core::RunSource run_source, const core::Setup& setup,
                            const core::StrategyId& strategy) const {
  return (!source || *source == run_source) && listed(setups, setup) &&
         listed(strategies, strategy);
}

std::optional<std::optional<core::RunSource>> source_choice(const std::string& text) {
  if (text == "both")
    return std::optional<core::RunSource>{};
  if (auto source = core::run_source_from_string(text))
    return std::optional<core::RunSource>{*source};
  return std::nullopt;
}

StudyValues study_values(const std::vector<core::RunSummary>& runs) {
  std::set<core::StrategyId> strategies;
  std::set<core::Setup> setups;
  for (const auto& run : runs) {
    strategies.insert(run.strategy);
    setups.insert(run.setup);
  }
  return {{strategies.begin(), strategies.end()}, {setups.begin(), setups.end()}};
}

StudyValues study_values(const core::StudyStore& store) {
  return study_values(store.list_runs());
}

std::vector<core::Run> select_runs(const core::StudyStore& store, const RunSelection& selection) {
  core::RunFilter filter;
  filter.source = selection.source;
  return select_runs(store.load_runs(filter), selection);
}

std::vector<core::Run> select_runs(std::vector<core::Run> runs, const RunSelection& selection) {
  std::erase_if(runs, [&](const core::Run& run) {
    return !selection.contains(run.source, run.setup, run.strategy);
  });
  return runs;
}

analysis::StudyData select_source(analysis::StudyData data, core::RunSource source) {
  std::erase_if(data.runs, [source](const analysis::RunRecord& r) { return r.source != source; });
  const bool real = source == core::RunSource::real;
  data.discarded_runs =
      real ? data.discarded_real_runs : data.discarded_runs - data.discarded_real_runs;
  data.discarded_real_runs = real ? data.discarded_runs : 0;
  data.setups = analysis::setups_of(data, source);
  std::set<core::StrategyId> strategies;
  for (const auto& r : data.runs)
    strategies.insert(r.strategy);
  data.strategies.assign(strategies.begin(), strategies.end());
  return data;
}

}  // namespace preylab::usecases
