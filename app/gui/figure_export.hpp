#pragma once
// Export of one report figure as SVG, PNG, PDF (app/report's painter, the same code as the CLI's
// reports) or CSV (the numbers the figure draws, report::figure_table).
#include <QString>
#include <string>

#include "app/report/figures.hpp"
#include "app/report/html_report.hpp"

namespace preylab::gui {

enum class ExportFormat { svg, png, pdf, csv };
// From a file name's extension ("svg", "png", "pdf", "csv"); svg when unknown.
[[nodiscard]] ExportFormat export_format_for(const QString& path);

// The CSV of what a figure draws: report::figure_table through core::Table's writer, the file
// `preylab analyze`/`validate` write as figures/NAME.csv and `preylab histogram --format csv`
// writes for its figure (the same columns: source, emulated, setup, ...). `data`: the runs the
// figure was built from.
[[nodiscard]] std::string figure_csv(const report::Figure& figure, const analysis::StudyData& data);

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
[[nodiscard]] QString export_figure(const report::Figure& figure, const analysis::StudyData& data,
                                    const QString& path, ExportFormat format, int png_scale = 2,
                                    int png_dpi = 192);

}  // namespace preylab::gui
