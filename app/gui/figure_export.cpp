#include "app/gui/figure_export.hpp"

#include <QFileInfo>
#include <charconv>
#include <fstream>

namespace preylab::gui {

namespace {

// Shortest round-trip text, '.' decimals whatever the locale.
std::string number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("NA");
}

// RFC 4180 quoting when the text needs it.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos)
    return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"')
      quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string histogram_csv(const report::HistogramFigure& figure) {
  std::string out = "panel,bin_low_s,bin_high_s,count,robots,runs\n";
  for (const report::HistogramPanel& panel : figure.panels) {
    for (std::size_t i = 0; i < panel.counts.size(); ++i) {
      const int bin = static_cast<int>(i);
      out += field(panel.title) + ',' + number(figure.axis.edge(bin)) + ',' +
             number(figure.axis.edge(bin + 1)) + ',' + std::to_string(panel.counts[i]) + ',' +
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
        out += field(panel.title) + ',' + field(group.label) + ',' + field(series) + ',';
        if (!box) {
          out += "0,NA,NA,NA,NA,NA,\n";
          continue;
        }
        std::string outliers;
        for (double v : box->outliers)
          outliers += (outliers.empty() ? "" : " ") + number(v);
        out += std::to_string(box->n) + ',' + number(box->q1) + ',' + number(box->median) + ',' +
               number(box->q3) + ',' + number(box->whisker_low) + ',' + number(box->whisker_high) +
               ',' + field(outliers) + '\n';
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
