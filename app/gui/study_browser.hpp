#pragma once
// The study browser: the setup × strategy × source matrix with run counts, the run list with
// filters (applied by StudyStore::list_runs, the same query the CLI's `ls` runs), and the run
// view (metrics from core/metrics.hpp and the per-robot timeline).
#include <QMainWindow>
#include <vector>

#include "app/gui/study_matrix.hpp"
#include "core/study_store.hpp"

class QCheckBox;
class QComboBox;
class QDockWidget;
class QGridLayout;
class QGroupBox;
class QLabel;
class QMenu;
class QTableWidget;
class QToolButton;

namespace preylab::gui {

class RunTimelineWidget;

// A QMainWindow inside the main window's tab: the run panel is a dock widget (move, float, close;
// the layout is saved by the main window).
class StudyBrowser : public QMainWindow {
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
  [[nodiscard]] QComboBox* emulatedFilter() const { return emulated_filter_; }
  [[nodiscard]] QComboBox* statusFilter() const { return status_filter_; }
  [[nodiscard]] QCheckBox* warningsFilter() const { return warnings_only_; }
  [[nodiscard]] QMenu* columnMenu() const { return column_menu_; }  // checkable, one per column
  [[nodiscard]] QLabel* runSummaryLabel() const { return run_summary_; }
  [[nodiscard]] QString shownRun() const { return shown_run_; }  // empty when none
  // The run panel (summary and timeline), docked by the main window.
  [[nodiscard]] QWidget* runPanel() const { return run_panel_; }
  [[nodiscard]] QDockWidget* runDock() const { return run_dock_; }
  bool restoreLayout(const QByteArray& state);  // as ResultsView::restoreLayout
  [[nodiscard]] RunTimelineWidget* timeline() const { return timeline_; }
  [[nodiscard]] const StudyMatrix& matrix() const { return matrix_; }
  // Selects the run with this id in the run list (clearing filters if needed); false if absent.
  bool selectRun(const QString& run_id);

 signals:
  void runSelected(const QString& run_id);

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  // The constructor's parts: the matrix, the run list's filters and table, the run panel.
  QGroupBox* buildMatrixBox();
  QGridLayout* buildFilters();
  void buildRunTable();
  QWidget* buildRunPanel();
  void connectFilters();
  void rebuildFilters();
  void reloadRuns();
  void showRun(const QString& run_id);
  void applyMatrixCell(int row, int column);
  void showNoRun(const QString& text);
  void setColumnShown(int column, bool shown);
  [[nodiscard]] core::RunFilter currentFilter() const;

  const core::StudyStore* store_ = nullptr;
  StudyMatrix matrix_;
  QTableWidget* matrix_table_;
  QComboBox* source_filter_;
  QComboBox* setup_filter_;
  QComboBox* strategy_filter_;
  QComboBox* emulated_filter_;
  QComboBox* status_filter_;
  QCheckBox* warnings_only_;
  QToolButton* columns_button_;
  QMenu* column_menu_;
  QLabel* run_count_;
  QTableWidget* run_table_;
  QWidget* run_panel_;
  QDockWidget* run_dock_;
  bool initial_layout_done_ = false;
  QLabel* run_summary_;
  RunTimelineWidget* timeline_;
  QString shown_run_;
  bool rebuilding_ = false;
};

}  // namespace preylab::gui
