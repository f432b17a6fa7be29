#include "usecases/histogram.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "usecases/run_selection.hpp"
#include "usecases/study.hpp"

namespace preylab::usecases {

namespace v = analysis;

namespace {

// The sources a request draws: the one asked, else each source with runs of the setup.
std::vector<core::RunSource> drawn_sources(const v::StudyData& data,
                                           const HistogramRequest& request) {
  if (request.source)
    return {*request.source};
  std::vector<core::RunSource> sources;
  for (auto s : {core::RunSource::sim, core::RunSource::real}) {
    if (std::any_of(data.runs.begin(), data.runs.end(), [&](const v::RunRecord& r) {
          return r.source == s && r.setup == request.setup;
        }))
      sources.push_back(s);
  }
  return sources;
}

std::string no_run_message(const HistogramRequest& request) {
  return "no valid " + (request.source ? core::to_string(*request.source) + " " : std::string()) +
         "run of setup " + request.setup.key() +
         (request.strategies.empty() ? "" : " for the strategies asked");
}

}  // namespace

core::Expected<HistogramResult> histogram(const v::StudyData& data,
                                          const HistogramRequest& request) {
  HistogramResult out;
  out.sources = drawn_sources(data, request);
  RunSelection selection;
  selection.setups = {request.setup};
  selection.strategies = request.strategies;
  // The axis is shared by every strategy and source of the setup, whatever is drawn.
  std::vector<std::vector<double>> all;
  // Per (strategy, source): the robots' values and the runs.
  std::map<std::pair<core::StrategyId, core::RunSource>, std::pair<std::vector<double>, int>> cells;
  for (const auto& run : data.runs) {
    if (run.setup != request.setup)
      continue;
    all.push_back(run.rest_equivalents_s);
    const bool drawn =
        std::find(out.sources.begin(), out.sources.end(), run.source) != out.sources.end();
    if (!drawn || !selection.contains(run.source, run.setup, run.strategy))
      continue;
    auto& cell = cells[{run.strategy, run.source}];
    cell.first.insert(cell.first.end(), run.rest_equivalents_s.begin(),
                      run.rest_equivalents_s.end());
    ++cell.second;
  }
  if (cells.empty())
    return failure({}, "no-run", no_run_message(request));
  out.axis = v::shared_axis(all, request.options);
  std::set<core::StrategyId> strategies;
  for (const auto& [key, cell] : cells)
    strategies.insert(key.first);
  for (const auto& strategy : strategies) {
    for (auto s : out.sources) {
      const auto it = cells.find({strategy, s});
      v::Histogram h =
          v::bin_values(it == cells.end() ? std::vector<double>{} : it->second.first, out.axis);
      h.source = s;
      h.setup = request.setup;
      h.strategy = strategy;
      h.runs = it == cells.end() ? 0 : it->second.second;
      out.histograms.push_back(std::move(h));
    }
  }
  return out;
}

}  // namespace preylab::usecases
