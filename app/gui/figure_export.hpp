#pragma once
// Export of one report figure as SVG, PNG, PDF (app/report's painter, the same code as the CLI's
// reports) or CSV (the numbers the figure draws).
#include <QString>
#include <string>

#include "app/report/figures.hpp"
#include "app/report/html_report.hpp"

namespace preylab::gui {

enum class ExportFormat { svg, png, pdf, csv };
// From a file name's extension ("svg", "png", "pdf", "csv"); svg when unknown.
[[nodiscard]] ExportFormat export_format_for(const QString& path);

// Tidy CSV of what a figure draws: for histograms one row per panel and bin
// (panel,bin_low_s,bin_high_s,count,robots,runs); for box plots one row per panel, group and
// series (panel,group,series,n,q1,median,q3,whisker_low,whisker_high,outliers). app/report has no
// CSV writer for figure descriptions, hence this one; numbers are written locale-independently.
[[nodiscard]] std::string figure_csv(const report::Figure& figure);

// How the figure list names a report figure, as a researcher knows it:
// "sim_vs_real_4x0.01" → "Specialization, 4×0.01, sim vs emulated lab",
// "efficiency_sim" → "Efficiency, sim", "specialization_real_strategy2" → "Specialization,
// labella, every setup, emulated lab". The file stem stays the report's (machine-readable).
[[nodiscard]] QString figure_display_name(const report::ReportFigure& figure,
                                          const analysis::StudyData& data);
// "4x0.01" → "4×0.01".
[[nodiscard]] QString setup_display(const std::string& key);

// Writes the figure; returns an error message, empty on success. SVG, PDF, and PNG at the
// default scale 2 and 192 dpi are report::write_figure's (byte for byte the CLI's); another PNG
// scale or dpi (Preferences) paints the same figure into a larger image.
[[nodiscard]] QString export_figure(const report::Figure& figure, const QString& path,
                                    ExportFormat format, int png_scale = 2, int png_dpi = 192);

}  // namespace preylab::gui
