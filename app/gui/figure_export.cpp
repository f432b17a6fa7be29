#include "app/gui/figure_export.hpp"

#include "core/table.hpp"

#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QSaveFile>
#include <cmath>

namespace preylab::gui {

QString setup_display(const std::string& key) {
  QString text = QString::fromStdString(key);
  text.replace(QLatin1Char('x'), QChar(0x00D7));
  return text;
}

QString figure_display_name(const report::ReportFigure& figure, const analysis::StudyData& data) {
  const std::string lab = report::source_label(core::RunSource::real, data);
  const QString lab_name =
      lab == "real" ? QStringLiteral("lab") : QString::fromStdString(lab) + QStringLiteral(" lab");
  const std::string& stem = figure.name;
  auto source_of = [&](const std::string& s) {
    return s == "sim" ? QStringLiteral("sim") : lab_name;
  };
  auto starts = [&](const std::string& prefix) { return stem.rfind(prefix, 0) == 0; };
  if (starts("sim_vs_real_")) {
    return QStringLiteral("Specialization, %1, sim vs %2")
        .arg(setup_display(stem.substr(12)), lab_name);
  }
  for (const char* metric : {"efficiency_", "captured_prey_"}) {
    if (starts(metric)) {
      const bool efficiency = std::string(metric) == "efficiency_";
      return QStringLiteral("%1, %2").arg(
          efficiency ? QStringLiteral("Efficiency") : QStringLiteral("Captured prey"),
          source_of(stem.substr(std::string(metric).size())));
    }
  }
  if (starts("specialization_")) {
    const std::string rest = stem.substr(15);  // SOURCE_strategyN or SOURCE_SETUP
    const auto underscore = rest.find('_');
    const std::string source = rest.substr(0, underscore);
    const std::string what = underscore == std::string::npos ? "" : rest.substr(underscore + 1);
    if (what.rfind("strategy", 0) == 0) {
      // The strategy's name is in the figure's title: "Specialization: NAME (source), ...".
      std::string strategy = what;
      if (const auto* h = std::get_if<report::HistogramFigure>(&figure.figure)) {
        const std::string prefix = "Specialization: ";
        if (h->title.rfind(prefix, 0) == 0) {
          strategy = h->title.substr(prefix.size());
          strategy = strategy.substr(0, strategy.find_first_of(" ,"));
        }
      }
      return QStringLiteral("Specialization, %1, every setup, %2")
          .arg(QString::fromStdString(strategy), source_of(source));
    }
    return QStringLiteral("Specialization, %1, strategies side by side, %2")
        .arg(setup_display(what), source_of(source));
  }
  return QString::fromStdString(stem);
}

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

std::string figure_csv(const report::Figure& figure, const analysis::StudyData& data) {
  return core::csv_text(report::figure_table(figure, data));
}

QString export_figure(const report::Figure& figure, const analysis::StudyData& data,
                      const QString& path, ExportFormat format, int png_scale, int png_dpi) {
  if (format == ExportFormat::png && (png_scale != 2 || png_dpi != 192)) {
    report::ensure_rendering();
    const auto [w, h] = report::figure_size(figure);
    QImage image(w * png_scale, h * png_scale, QImage::Format_ARGB32_Premultiplied);
    const int dots_per_meter = static_cast<int>(std::lround(png_dpi / 0.0254));
    image.setDotsPerMeterX(dots_per_meter);
    image.setDotsPerMeterY(dots_per_meter);
    image.fill(Qt::white);
    QPainter painter(&image);
    painter.scale(png_scale, png_scale);
    report::paint_figure(painter, figure);
    painter.end();
    return image.save(path, "PNG") ? QString() : QObject::tr("cannot write %1").arg(path);
  }
  if (format == ExportFormat::csv) {
    // Written beside the file and renamed into place: a failure leaves no partial CSV.
    QSaveFile out(path);
    const std::string csv = figure_csv(figure, data);
    const bool written =
        out.open(QIODevice::WriteOnly) &&
        out.write(csv.data(), static_cast<qint64>(csv.size())) == static_cast<qint64>(csv.size()) &&
        out.commit();
    return written ? QString() : QObject::tr("cannot write %1").arg(path);
  }
  const report::ImageFormat image = format == ExportFormat::png   ? report::ImageFormat::png
                                    : format == ExportFormat::pdf ? report::ImageFormat::pdf
                                                                  : report::ImageFormat::svg;
  return QString::fromStdString(report::write_figure(figure, path.toStdString(), image));
}

}  // namespace preylab::gui
