#pragma once
// Export of one report figure as SVG, PNG, PDF (app/report's painter, the same code as the CLI's
// reports) or CSV (the numbers the figure draws).
#include <QString>
#include <string>

#include "app/report/figures.hpp"

namespace preylab::gui {

enum class ExportFormat { svg, png, pdf, csv };
// From a file name's extension ("svg", "png", "pdf", "csv"); svg when unknown.
[[nodiscard]] ExportFormat export_format_for(const QString& path);

// Tidy CSV of what a figure draws: for histograms one row per panel and bin
// (panel,bin_low_s,bin_high_s,count,robots,runs); for box plots one row per panel, group and
// series (panel,group,series,n,q1,median,q3,whisker_low,whisker_high,outliers). app/report has no
// CSV writer for figure descriptions, hence this one; numbers are written locale-independently.
[[nodiscard]] std::string figure_csv(const report::Figure& figure);

// Writes the figure; returns an error message, empty on success.
[[nodiscard]] QString export_figure(const report::Figure& figure, const QString& path,
                                    ExportFormat format);

}  // namespace preylab::gui
