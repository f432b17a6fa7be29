#pragma once
// The study browser: the setup × strategy × source matrix with run counts, the run list with
// filters (applied by StudyStore::list_runs, the same query the CLI's `ls` runs), and the run
// view (metrics from core/metrics.hpp and the per-robot timeline).
#include <QWidget>
#include <vector>

#include "app/gui/study_matrix.hpp"
#include "core/study_store.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QTableWidget;

namespace preylab::gui {

class RunTimelineWidget;

class StudyBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit StudyBrowser(QWidget* parent = nullptr);

  // The store stays owned by the caller; nullptr shows an empty browser.
  void setStore(const core::StudyStore* store);
  void reload();  // after an import

  [[nodiscard]] QTableWidget* matrixTable() const { return matrix_table_; }
  [[nodiscard]] QTableWidget* runTable() const { return run_table_; }
  [[nodiscard]] QComboBox* sourceFilter() const { return source_filter_; }
  [[nodiscard]] QComboBox* setupFilter() const { return setup_filter_; }
  [[nodiscard]] QComboBox* strategyFilter() const { return strategy_filter_; }
  [[nodiscard]] QLabel* runSummaryLabel() const { return run_summary_; }
  [[nodiscard]] RunTimelineWidget* timeline() const { return timeline_; }
  [[nodiscard]] const StudyMatrix& matrix() const { return matrix_; }
  // Selects the run with this id in the run list (clearing filters if needed); false if absent.
  bool selectRun(const QString& run_id);

 signals:
  void runSelected(const QString& run_id);

 private:
  void rebuildFilters();
  void reloadRuns();
  void showRun(const QString& run_id);
  void applyMatrixCell(int row, int column);
  [[nodiscard]] core::RunFilter currentFilter() const;

  const core::StudyStore* store_ = nullptr;
  StudyMatrix matrix_;
  QTableWidget* matrix_table_;
  QComboBox* source_filter_;
  QComboBox* setup_filter_;
  QComboBox* strategy_filter_;
  QCheckBox* show_discarded_;
  QLabel* run_count_;
  QTableWidget* run_table_;
  QLabel* run_summary_;
  RunTimelineWidget* timeline_;
  bool rebuilding_ = false;
};

}  // namespace preylab::gui
