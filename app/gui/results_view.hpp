#pragma once
// The analysis view and the validation view: what `preylab analyze` and `preylab validate`
// compute (analysis, same options and defaults) with the report's figures (app/report)
// shown and exportable one by one (SVG/PNG/PDF/CSV) or as the full HTML report folder.
// Computation runs off the UI thread.
#include <QFuture>
#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/results.hpp"
#include "analysis/validation.hpp"
#include "app/report/report_builder.hpp"
#include "core/study_store.hpp"

class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableWidget;
class QTimer;

namespace preylab::gui {

class FigureView;

class ResultsView : public QWidget {
  Q_OBJECT

 public:
  enum class Kind { analysis, validation };

  explicit ResultsView(Kind kind, QWidget* parent = nullptr);
  ~ResultsView() override;

  // The store stays owned by the caller; results are cleared.
  void setStore(const core::StudyStore* store);
  void run();     // computes off the UI thread; finished() when done
  void cancel();  // the result of a running computation is dropped when it arrives
  [[nodiscard]] bool busy() const;
  [[nodiscard]] bool hasResults() const { return has_report_; }
  [[nodiscard]] Kind kind() const { return kind_; }

  [[nodiscard]] const std::vector<report::ReportFigure>& figures() const { return report_.figures; }
  [[nodiscard]] int currentFigure() const;
  void showFigure(int index);
  // Returns an error message, empty on success. Format from the file extension.
  [[nodiscard]] QString exportFigure(int index, const QString& path) const;
  [[nodiscard]] QString exportReport(const QString& dir, bool pdf) const;

  [[nodiscard]] QPushButton* runButton() const { return run_button_; }
  [[nodiscard]] QListWidget* figureList() const { return figure_list_; }
  [[nodiscard]] FigureView* figureView() const { return figure_view_; }
  [[nodiscard]] QLabel* statusLabel() const { return status_; }
  [[nodiscard]] QTabWidget* tables() const { return tables_; }
  [[nodiscard]] QSpinBox* resamples() const { return resamples_; }
  [[nodiscard]] QSpinBox* powerReplicates() const { return power_replicates_; }
  [[nodiscard]] const std::optional<analysis::ValidationResult>& validationResult() const {
    return report_.validation;
  }

 public slots:
  void exportCurrentFigureInteractive();
  void exportReportInteractive();

 signals:
  void finished(bool ok);

 private:
  struct Job {
    std::atomic<bool> cancelled{false};
    analysis::StudyData data;
    std::string content_hash;
    analysis::AnalysisOptions analysis_options;
    analysis::ValidationOptions validation_options;
    std::optional<report::Report> report;  // the one report pipeline of the CLI and the GUI
    std::atomic<int> done{0}, total{0};    // validation progress, written by the worker
    std::string error;
  };
  void finish();
  void fillTables();

  Kind kind_;
  const core::StudyStore* store_ = nullptr;
  std::shared_ptr<Job> job_;
  QFuture<void> future_;
  QTimer* poll_;

  // Last results.
  report::Report report_;
  bool has_report_ = false;
  QPushButton* run_button_;
  QPushButton* cancel_button_;
  QPushButton* export_figure_button_;
  QPushButton* export_report_button_;
  QSpinBox* seed_;
  QSpinBox* resamples_;
  QSpinBox* power_replicates_;
  QProgressBar* progress_;
  QLabel* status_;
  QListWidget* figure_list_;
  FigureView* figure_view_;
  QTabWidget* tables_;
};

}  // namespace preylab::gui
