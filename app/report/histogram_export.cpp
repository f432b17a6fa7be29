#include "app/report/histogram_export.hpp"

#include <map>
#include <string>

namespace preylab::report {

namespace v = analysis;

HistogramFigure histogram_figure(const usecases::HistogramResult& result,
                                 const v::StudyData& data) {
  std::map<std::string, int> series;
  for (const auto& s : data.strategies)
    series.try_emplace(s, static_cast<int>(series.size()));
  const bool both = result.sources.size() > 1;
  HistogramFigure figure;
  figure.axis = result.axis;
  figure.relative = both;
  // Side by side: sources in columns when both, else the strategies in one row.
  figure.columns = both ? 2 : static_cast<int>(result.histograms.size());
  const core::Setup& setup = result.histograms.front().setup;
  const std::string lab = source_label(core::RunSource::real, data);
  figure.title = "Specialization, setup " + setup.key() +
                 (both ? ", sim vs " + lab + " (fraction of robots)"
                       : " (" + source_label(result.sources.front(), data) + ")");
  for (const v::Histogram& h : result.histograms) {
    figure.panels.push_back(
        HistogramPanel{h.strategy + (both ? " " + source_label(h.source, data) : ""), h.counts,
                       h.robots, h.runs, series[h.strategy], h.source, h.setup, h.strategy});
  }
  return figure;
}

}  // namespace preylab::report
