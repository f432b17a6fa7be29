#pragma once
// The report's tidy tables (tables/*.csv) as a person reads them: a sortable model whose headers
// carry units ("efficiency (prey per duty hour)") and whose numbers show sensible digits
// (p-values 3 significant, counts as integers), while sorting uses the exact values.
#include <QSortFilterProxyModel>
#include <QString>
#include <QStringList>
#include <string>
#include <vector>

#include "core/table.hpp"

class QStandardItemModel;

namespace preylab::gui {

// The role holding a cell's exact value (double for numbers, the text otherwise); sorting uses it.
inline constexpr int kSortRole = Qt::UserRole + 10;

// "p_adjusted" → "p (Holm-adjusted)", "colony_duty_time_s" → "colony duty time (s)", ...
[[nodiscard]] QString column_label(const QString& column);
// The shown text of one CSV cell of `column`: numbers rounded for reading, "NA" kept.
[[nodiscard]] QString cell_display(const QString& column, const QString& text);
// A model of a report's table (display text, exact value under kSortRole, the cell's CSV text as
// tooltip), from the table itself: nothing is parsed back from CSV.
[[nodiscard]] QStandardItemModel* table_model(const core::Table& table, QObject* parent);

// Sorts on kSortRole and keeps only the rows whose `metric` column (when present) matches.
class ResultTableProxy : public QSortFilterProxyModel {
  Q_OBJECT
 public:
  explicit ResultTableProxy(QObject* parent = nullptr);
  void setMetric(const QString& metric);  // empty: every metric
 protected:
  [[nodiscard]] bool filterAcceptsRow(int row, const QModelIndex& parent) const override;

 private:
  QString metric_;
};

}  // namespace preylab::gui
