#include "app/gui/result_table.hpp"

#include "core/table.hpp"

#include <QHash>
#include <QStandardItemModel>
#include <cmath>

namespace preylab::gui {

namespace {

// Column names of analysis/results.cpp whose label is not the name with spaces (units from
// docs/method.md §6: efficiency in prey per hour of colony duty time, times in seconds).
const QHash<QString, QString>& known_labels() {
  static const QHash<QString, QString> labels{
      {QStringLiteral("efficiency_prey_per_duty_h"),
       QStringLiteral("efficiency (prey per duty h)")},
      {QStringLiteral("colony_duty_time_s"), QStringLiteral("colony duty time (s)")},
      {QStringLiteral("prey_probability_per_s"), QStringLiteral("prey probability (per s)")},
      {QStringLiteral("capture_ratio"), QStringLiteral("capture ratio")},
      {QStringLiteral("percent"), QStringLiteral("captured (%)")},
      {QStringLiteral("p_value"), QStringLiteral("p")},
      {QStringLiteral("p_adjusted"), QStringLiteral("p (Holm)")},
      {QStringLiteral("sim_p_adjusted"), QStringLiteral("sim p (Holm)")},
      {QStringLiteral("real_p_adjusted"), QStringLiteral("lab p (Holm)")},
      {QStringLiteral("p_wasserstein_adjusted"), QStringLiteral("p Wasserstein (Holm)")},
      {QStringLiteral("floor_p"), QStringLiteral("smallest attainable p")},
      {QStringLiteral("wasserstein1_s"), QStringLiteral("Wasserstein-1 (s)")},
      {QStringLiteral("kendall_tau_b"), QStringLiteral("Kendall τb")},
      {QStringLiteral("n_blocks"), QStringLiteral("blocks")},
      {QStringLiteral("n_pairs"), QStringLiteral("pairs")},
      {QStringLiteral("df"), QStringLiteral("df")},
      {QStringLiteral("statistic"), QStringLiteral("statistic (χ²)")},
  };
  return labels;
}

bool is_p_column(const QString& column) {
  return column == QStringLiteral("p") || column.startsWith(QStringLiteral("p_")) ||
         column.endsWith(QStringLiteral("_p")) || column.contains(QStringLiteral("_p_"));
}

}  // namespace

QString column_label(const QString& column) {
  const auto it = known_labels().constFind(column);
  if (it != known_labels().constEnd())
    return *it;
  QString label = column;
  if (label.endsWith(QStringLiteral("_s")))
    label = label.chopped(2) + QStringLiteral(" (s)");
  label.replace(QStringLiteral("real_"), QStringLiteral("lab "));  // the lab runs, real or emulated
  label.replace(QLatin1Char('_'), QLatin1Char(' '));
  return label;
}

QString cell_display(const QString& column, const QString& text) {
  // Seeds are unsigned 64-bit identifiers (docs/formats.md): shown digit for digit, never as a
  // rounded double (15188601089249487517 is not 1.519e+19).
  if (column == QStringLiteral("seed") || column.endsWith(QStringLiteral("_seed")))
    return text;
  bool ok = false;
  const double value = text.toDouble(&ok);
  if (!ok || text.isEmpty())
    return text;
  if (!std::isfinite(value))
    return QStringLiteral("NA");
  if (value == std::floor(value) && std::abs(value) < 1e15 && !text.contains(QLatin1Char('e')) &&
      !is_p_column(column)) {
    return QString::number(static_cast<long long>(value));  // counts, seeds, sizes
  }
  if (is_p_column(column)) {
    // 3 significant digits; below 0.001 in scientific notation so the magnitude is legible.
    return std::abs(value) < 1e-3 && value != 0.0 ? QString::number(value, 'e', 2)
                                                  : QString::number(value, 'g', 3);
  }
  const double magnitude = std::abs(value);
  if (magnitude >= 1e6 || magnitude < 1e-3)
    return QString::number(value, 'e', 3);
  // 4 significant digits, never more than 3 decimals: 82.85714 → 82.86, 0.12345 → 0.123.
  const int integer_digits =
      magnitude >= 1.0 ? static_cast<int>(std::floor(std::log10(magnitude))) + 1 : 0;
  const int decimals = std::clamp(4 - integer_digits, 0, 3);
  return QString::number(value, 'f', decimals);
}

QStandardItemModel* table_model(const core::Table& table, QObject* parent) {
  auto* model = new QStandardItemModel(parent);
  QStringList header;
  for (const std::string& column : table.columns)
    header << QString::fromStdString(column);
  model->setColumnCount(static_cast<int>(header.size()));
  for (int c = 0; c < header.size(); ++c) {
    auto* item = new QStandardItem(column_label(header[c]));
    item->setToolTip(header[c]);  // the CSV column name
    item->setData(header[c], kSortRole);
    model->setHorizontalHeaderItem(c, item);
  }
  for (const std::vector<core::Cell>& row : table.rows) {
    QList<QStandardItem*> items;
    for (int c = 0; c < header.size(); ++c) {
      // The cell's CSV text (core::cell_csv): what tables/*.csv holds, unquoted.
      const QString text = QString::fromStdString(core::cell_csv(row[static_cast<std::size_t>(c)]));
      auto* item = new QStandardItem(cell_display(header[c], text));
      item->setEditable(false);
      bool ok = false;
      const double value = text.toDouble(&ok);
      bool is_unsigned = false;
      const qulonglong seed = text.toULongLong(&is_unsigned);
      // Seeds sort on their exact unsigned value (a double holds 53 bits).
      const bool seed_column =
          header[c] == QStringLiteral("seed") || header[c].endsWith(QStringLiteral("_seed"));
      item->setData(seed_column && is_unsigned ? QVariant(seed)
                    : ok                       ? QVariant(value)
                                               : QVariant(text),
                    kSortRole);
      if (ok) {
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        item->setToolTip(text);  // the exact value, as in the CSV
      } else if (text.size() > 40) {
        item->setToolTip(text);  // long reasons
      }
      items << item;
    }
    model->appendRow(items);
  }
  return model;
}

ResultTableProxy::ResultTableProxy(QObject* parent) : QSortFilterProxyModel(parent) {
  setSortRole(kSortRole);
}

void ResultTableProxy::setMetric(const QString& metric) {
  metric_ = metric;
  invalidateFilter();
}

bool ResultTableProxy::filterAcceptsRow(int row, const QModelIndex& parent) const {
  if (metric_.isEmpty())
    return true;
  const QAbstractItemModel* model = sourceModel();
  for (int c = 0; c < model->columnCount(); ++c) {
    if (model->headerData(c, Qt::Horizontal, kSortRole).toString() == QStringLiteral("metric")) {
      return model->index(row, c, parent).data(kSortRole).toString() == metric_;
    }
  }
  return true;
}

}  // namespace preylab::gui
