#include "app/report/histogram_export.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

namespace preylab::report {

namespace v = analysis;

HistogramExport histogram_export(const v::StudyData& data, const core::Setup& setup,
                                 const std::string& source,
                                 const std::vector<std::string>& strategies,
                                 const v::HistogramOptions& options) {
  // "both" = every source with runs of the setup; sim or real = that one.
  std::vector<core::RunSource> sources;
  for (auto s : {core::RunSource::sim, core::RunSource::real}) {
    if (source != "both" && source != core::to_string(s))
      continue;
    const bool has_runs =
        std::any_of(data.runs.begin(), data.runs.end(),
                    [&](const v::RunRecord& r) { return r.source == s && r.setup == setup; });
    if (has_runs || source != "both")
      sources.push_back(s);
  }
  const std::set<std::string> wanted(strategies.begin(), strategies.end());
  // The axis is shared by every strategy and source of the setup, whatever is drawn.
  std::vector<std::vector<double>> all;
  std::map<std::pair<core::RunSource, std::string>, std::pair<std::vector<double>, int>> cells;
  for (const auto& run : data.runs) {
    if (run.setup != setup)
      continue;
    all.push_back(run.rest_equivalents_s);
    if (std::find(sources.begin(), sources.end(), run.source) == sources.end())
      continue;
    if (!wanted.empty() && !wanted.contains(run.strategy))
      continue;
    auto& cell = cells[{run.source, run.strategy}];
    cell.first.insert(cell.first.end(), run.rest_equivalents_s.begin(),
                      run.rest_equivalents_s.end());
    ++cell.second;
  }
  if (cells.empty()) {
    throw std::invalid_argument("no valid " + (source == "both" ? std::string() : source + " ") +
                                "run of setup " + setup.key() +
                                (wanted.empty() ? "" : " for the strategies asked"));
  }
  const v::HistogramAxis axis = v::shared_axis(all, options);
  std::map<std::string, int> series;
  for (const auto& s : data.strategies)
    series.try_emplace(s, static_cast<int>(series.size()));
  HistogramExport out;
  HistogramFigure& figure = out.figure;
  figure.axis = axis;
  figure.relative = sources.size() > 1;
  std::set<std::string> strategies_drawn;
  for (const auto& [key, cell] : cells)
    strategies_drawn.insert(key.second);
  // Side by side: sources in columns when both, else the strategies in one row.
  figure.columns = sources.size() > 1 ? 2 : static_cast<int>(strategies_drawn.size());
  const std::string lab = source_label(core::RunSource::real, data);
  figure.title = "Specialization, setup " + setup.key() +
                 (sources.size() > 1 ? ", sim vs " + lab + " (fraction of robots)"
                                     : " (" + source_label(sources.front(), data) + ")");
  for (const auto& strategy : strategies_drawn) {
    for (auto s : sources) {
      const auto it = cells.find({s, strategy});
      v::Histogram h =
          v::bin_values(it == cells.end() ? std::vector<double>{} : it->second.first, axis);
      h.source = s;
      h.setup = setup;
      h.strategy = strategy;
      h.runs = it == cells.end() ? 0 : it->second.second;
      figure.panels.push_back(
          HistogramPanel{strategy + (sources.size() > 1 ? " " + source_label(s, data) : ""),
                         h.counts, h.robots, h.runs, series[strategy], s, setup, strategy});
      out.histograms.push_back(std::move(h));
    }
  }
  return out;
}

}  // namespace preylab::report
