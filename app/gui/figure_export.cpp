#include "app/gui/figure_export.hpp"

#include "analysis/text.hpp"

#include <QFileInfo>
#include <fstream>

namespace preylab::gui {

namespace {

// Number text and CSV quoting are the report tables' own (analysis/text.hpp), so an
// exported figure CSV reads like tables/*.csv.
using analysis::csv_field;
using analysis::number_text;

std::string histogram_csv(const report::HistogramFigure& figure) {
  std::string out = "panel,bin_low_s,bin_high_s,count,robots,runs\n";
  for (const report::HistogramPanel& panel : figure.panels) {
    for (std::size_t i = 0; i < panel.counts.size(); ++i) {
      const int bin = static_cast<int>(i);
      out += csv_field(panel.title) + ',' + number_text(figure.axis.edge(bin)) + ',' +
             number_text(figure.axis.edge(bin + 1)) + ',' + std::to_string(panel.counts[i]) + ',' +
             std::to_string(panel.robots) + ',' + std::to_string(panel.runs) + '\n';
    }
  }
  return out;
}

std::string boxplot_csv(const report::BoxPlotFigure& figure) {
  std::string out = "panel,group,series,n,q1,median,q3,whisker_low,whisker_high,outliers\n";
  for (const report::BoxPanel& panel : figure.panels) {
    for (const report::BoxGroup& group : panel.groups) {
      for (std::size_t s = 0; s < group.boxes.size(); ++s) {
        const std::string series = s < figure.series.size() ? figure.series[s] : std::to_string(s);
        const auto& box = group.boxes[s];
        out +=
            csv_field(panel.title) + ',' + csv_field(group.label) + ',' + csv_field(series) + ',';
        if (!box) {
          out += "0,NA,NA,NA,NA,NA,\n";
          continue;
        }
        std::string outliers;
        for (double v : box->outliers)
          outliers += (outliers.empty() ? "" : " ") + number_text(v);
        out += std::to_string(box->n) + ',' + number_text(box->q1) + ',' +
               number_text(box->median) + ',' + number_text(box->q3) + ',' +
               number_text(box->whisker_low) + ',' + number_text(box->whisker_high) + ',' +
               csv_field(outliers) + '\n';
      }
    }
  }
  return out;
}

}  // namespace

ExportFormat export_format_for(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == QStringLiteral("png"))
    return ExportFormat::png;
  if (suffix == QStringLiteral("pdf"))
    return ExportFormat::pdf;
  if (suffix == QStringLiteral("csv"))
    return ExportFormat::csv;
  return ExportFormat::svg;
}

std::string figure_csv(const report::Figure& figure) {
  if (const auto* histogram = std::get_if<report::HistogramFigure>(&figure)) {
    return histogram_csv(*histogram);
  }
  return boxplot_csv(std::get<report::BoxPlotFigure>(figure));
}

QString export_figure(const report::Figure& figure, const QString& path, ExportFormat format) {
  if (format == ExportFormat::csv) {
    std::ofstream out(path.toStdString(), std::ios::binary);
    out << figure_csv(figure);
    out.close();
    return out ? QString() : QObject::tr("cannot write %1").arg(path);
  }
  const report::ImageFormat image = format == ExportFormat::png   ? report::ImageFormat::png
                                    : format == ExportFormat::pdf ? report::ImageFormat::pdf
                                                                  : report::ImageFormat::svg;
  return QString::fromStdString(report::write_figure(figure, path.toStdString(), image));
}

}  // namespace preylab::gui
