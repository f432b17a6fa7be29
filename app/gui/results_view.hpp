#pragma once
// The analysis view and the validation view: what `preylab analyze` and `preylab validate`
// compute, through the one report pipeline of the CLI (usecases::analyze and
// report::analysis_report / usecases::validate and report::validation_report), with live options
// (source, setups, strategies, metric, histogram bins, seed, resamples). Computation runs off the
// UI thread with progress; Cancel sets the cancellation flag the analysis checks between tests, so
// the work really stops. A QMainWindow inside the main window's tab: the options and the tables are
// dock widgets the user can move, float or close; the layout is saved (saveState) by the main
// window.
#include <QElapsedTimer>
#include <QFuture>
#include <QMainWindow>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/results.hpp"
#include "analysis/validation.hpp"
#include "app/report/histogram_export.hpp"
#include "app/report/report_builder.hpp"
#include "core/study_store.hpp"

class QAction;
class QCheckBox;
class QDockWidget;
class QComboBox;
class QGroupBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableView;
class QTextBrowser;
class QTimer;

namespace preylab::gui {

class FigureView;

class ResultsView : public QMainWindow {
  Q_OBJECT

 public:
  enum class Kind { analysis, validation };

  explicit ResultsView(Kind kind, QWidget* parent = nullptr);
  ~ResultsView() override;

  // The store stays owned by the caller; results are cleared, setup and strategy lists rebuilt.
  void setStore(const core::StudyStore* store);
  // Computes with the current options off the UI thread; finished() when done. While a
  // computation runs it is cancelled and this one starts when it has stopped.
  void run();
  void cancel();  // stops the running computation at the next test boundary
  [[nodiscard]] bool busy() const;
  [[nodiscard]] bool hasResults() const { return has_report_; }
  [[nodiscard]] Kind kind() const { return kind_; }
  // Default seed and resamples (Preferences); they apply to the option fields now.
  void setDefaults(int seed, int resamples);

  // The report's figures (as `analyze`/`validate` write them), then in the analysis view one
  // histogram per ticked setup as `preylab histogram` draws it with the same options (source,
  // strategies, bins): exported, it is that command's file.
  [[nodiscard]] const std::vector<report::ReportFigure>& figures() const { return report_.figures; }
  struct HistogramFigure {
    std::string stem;  // "histogram_4x0.01_sim"
    std::string setup;
    report::Figure figure;  // report::histogram_export's figure
  };
  [[nodiscard]] const std::vector<HistogramFigure>& histogramFigures() const {
    return histogram_figures_;
  }
  // Figure `index` of figures() then histogramFigures(); nullptr when out of range.
  [[nodiscard]] const report::Figure* figureAt(int index) const;
  // As figureAt, but the figure on screen as shown: with the figure view's zoom window.
  [[nodiscard]] const report::Figure* shownFigureAt(int index) const;
  [[nodiscard]] std::string figureStem(int index) const;
  [[nodiscard]] const report::Report& report() const { return report_; }
  [[nodiscard]] int currentFigure() const;  // index into figures(), -1 when none
  void showFigure(int index);
  // Index of the figure with this report file stem ("sim_vs_real_4x0.01"), -1 if absent.
  [[nodiscard]] int figureIndex(const std::string& stem) const;
  // Returns an error message, empty on success. Format from the file extension. The figure on
  // screen is exported as shown (shownFigureAt): a zoomed view is the CLI's figure with the
  // window option the view names (FigureView::windowOption). The CSV is the figure's table.
  [[nodiscard]] QString exportFigure(int index, const QString& path) const;
  [[nodiscard]] QString exportReport(const QString& dir, bool pdf) const;
  // The histogram options of the option fields (as `--bin-width`, `--range-low`, ...).
  [[nodiscard]] analysis::HistogramOptions histogramOptions() const;

  [[nodiscard]] QPushButton* runButton() const { return run_button_; }
  [[nodiscard]] QPushButton* cancelButton() const { return cancel_button_; }
  [[nodiscard]] QListWidget* figureList() const { return figure_list_; }
  [[nodiscard]] FigureView* figureView() const { return figure_view_; }
  [[nodiscard]] QLabel* statusLabel() const { return status_; }
  [[nodiscard]] QTextBrowser* summaryPanel() const { return summary_; }
  [[nodiscard]] QTabWidget* tables() const { return tables_; }
  [[nodiscard]] QTableView* table(const QString& name) const;  // "friedman", "verdicts", ...
  [[nodiscard]] QComboBox* sourceBox() const { return source_; }
  [[nodiscard]] QComboBox* metricBox() const { return metric_; }
  [[nodiscard]] QListWidget* setupList() const { return setups_; }
  [[nodiscard]] QListWidget* strategyList() const { return strategies_; }
  [[nodiscard]] QDoubleSpinBox* binWidth() const { return bin_width_; }
  [[nodiscard]] QDoubleSpinBox* rangeLow() const { return range_low_; }
  [[nodiscard]] QDoubleSpinBox* rangeHigh() const { return range_high_; }
  [[nodiscard]] QSpinBox* seed() const { return seed_; }
  [[nodiscard]] QSpinBox* resamples() const { return resamples_; }
  [[nodiscard]] QSpinBox* powerReplicates() const { return power_replicates_; }
  [[nodiscard]] QCheckBox* liveBox() const { return live_; }
  [[nodiscard]] QProgressBar* progressBar() const { return progress_; }
  [[nodiscard]] QDockWidget* optionsDock() const { return options_dock_; }
  [[nodiscard]] QDockWidget* resultsDock() const { return results_dock_; }
  [[nodiscard]] QDockWidget* verdictDock() const { return verdict_dock_; }  // validation only
  // restoreState() that also keeps the first show from applying the default dock sizes.
  bool restoreLayout(const QByteArray& state);
  [[nodiscard]] const std::optional<analysis::ValidationResult>& validationResult() const {
    return report_.validation;
  }
  // How many computations were started and how many stopped by Cancel (for the status line).
  [[nodiscard]] int cancelledRuns() const { return cancelled_runs_; }

 public slots:
  void exportCurrentFigureInteractive();
  void exportReportInteractive();

 signals:
  void finished(bool ok);

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  struct Job {
    std::atomic<bool> cancelled{false};
    analysis::StudyData data;
    std::string content_hash;
    std::string source = "both";
    analysis::AnalysisOptions analysis_options;
    analysis::ValidationOptions validation_options;
    std::optional<report::Report> report;  // the one report pipeline of the CLI and the GUI
    analysis::StudyData all_data;  // every run: `preylab histogram`'s axis spans all strategies
    std::vector<std::string> strategies;  // ticked (empty: all)
    std::vector<HistogramFigure> histograms;
    std::atomic<int> done{0}, total{0};  // steps counted, written by the worker
    bool stopped = false;                // analysis::Cancelled was thrown
    std::string error;
  };
  // The constructor's parts, in order.
  void buildControls();
  void buildOptionWidgets();
  QGroupBox* buildOptionsForm();
  void buildToolBar();
  void buildDocks(QGroupBox* options);
  void connectSignals();
  void finish();
  // The determinate bar "step k of n" and the status line with the time left.
  void showProgress(int done, int total);
  void fillFigures();
  void fillTables();
  void fillSummary();
  void applyMetricFilter();
  void optionsChanged();
  void rebuildSelectionLists();
  [[nodiscard]] std::vector<core::Run> selectedRuns(const std::vector<core::Run>& all) const;
  [[nodiscard]] std::vector<std::string> selectedStrategies() const;  // empty: all ticked

  Kind kind_;
  const core::StudyStore* store_ = nullptr;
  std::shared_ptr<Job> job_;
  QFuture<void> future_;
  QTimer* poll_;
  QTimer* debounce_;
  QElapsedTimer started_;  // since the computation started (for the time left)
  bool restart_pending_ = false;
  int cancelled_runs_ = 0;

  report::Report report_;
  std::vector<HistogramFigure> histogram_figures_;
  analysis::StudyData histogram_data_;  // every run: what histogram_figures_ are built from
  bool has_report_ = false;
  QPushButton* run_button_;
  QPushButton* cancel_button_;
  QPushButton* export_figure_button_;
  QPushButton* export_report_button_;
  QComboBox* source_;
  QComboBox* metric_;
  QListWidget* setups_;
  QListWidget* strategies_;
  QDoubleSpinBox* bin_width_;
  QDoubleSpinBox* range_low_;
  QDoubleSpinBox* range_high_;
  QSpinBox* seed_;
  QSpinBox* resamples_;
  QSpinBox* power_replicates_;
  QCheckBox* live_;
  QProgressBar* progress_;
  QAction* progress_action_;  // the toolbar's item of progress_
  QLabel* status_;
  QListWidget* figure_list_;
  FigureView* figure_view_;
  QTextBrowser* summary_;
  QTabWidget* tables_;
  QDockWidget* options_dock_;
  QDockWidget* results_dock_;
  QDockWidget* verdict_dock_;
  bool initial_layout_done_ = false;
};

}  // namespace preylab::gui
