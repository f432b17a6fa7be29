#pragma once
// "Import a lab session": the GUI face of `preylab import`. The wizard never parses or writes by
// itself: it builds parsers::LoadOptions (writing a manifest with parsers::write_manifest when
// the session is described in the wizard), previews parsers::load_inputs' diagnostics, and hands
// the batch to core::StudyStore::import_batch — one transaction — off the UI thread.
#include <QFuture>
#include <QWizard>
#include <QWizardPage>
#include <atomic>
#include <memory>
#include <optional>

#include "core/study_store.hpp"
#include "parsers/load_inputs.hpp"
#include "usecases/check_inputs.hpp"

class QCheckBox;
class QComboBox;
class QDateEdit;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QRadioButton;
class QSpinBox;
class QTableWidget;
class QTreeWidget;
class QTreeWidgetItem;
class QTimer;

namespace preylab::gui {

// One file of the chosen folder, as the mapping page pre-fills it.
struct ScannedFile {
  QString path;  // absolute
  parsers::FileFormat format = parsers::FileFormat::unknown;
  int robot = 0;    // robot id stored on the brick (rcx only)
  QString program;  // BrickOS program name (rcx only)
  int records = 0;  // rcx records
  QString problem;  // first parse error, empty when the file reads cleanly
};
// Reads every regular file of `folder` (not recursive), sorted by name.
[[nodiscard]] std::vector<ScannedFile> scan_session_folder(const QString& folder);

class ImportWizard;

class SourcePage : public QWizardPage {
  Q_OBJECT
 public:
  explicit SourcePage(ImportWizard* wizard);
  [[nodiscard]] bool isComplete() const override;
  [[nodiscard]] int nextId() const override;
  [[nodiscard]] bool manifestMode() const;
  [[nodiscard]] bool filesMode() const;  // every file of the folder as it is (simulator logs, ...)

  QRadioButton* folder_mode;
  QRadioButton* manifest_mode;
  QRadioButton* files_mode;
  QLineEdit* folder_edit;
  QLineEdit* instance_edit;
  QLineEdit* manifest_edit;
  QLabel* hint;

 private:
  void updateHint();
};

class SessionPage : public QWizardPage {
  Q_OBJECT
 public:
  explicit SessionPage(ImportWizard* wizard);
  void initializePage() override;
  [[nodiscard]] bool isComplete() const override;
  [[nodiscard]] bool validatePage() override;
  // The session described on this page (absolute file paths), as parsers::write_manifest takes it.
  [[nodiscard]] parsers::LabSession session() const;
  [[nodiscard]] int robotAt(int row) const;  // the Robot column; 0 = file left out

  QTableWidget* robot_table;  // File | Robot | Program | Records | Problem
  QComboBox* strategy;
  QComboBox* parameter_kind;
  QSpinBox* colony_size;
  QDoubleSpinBox* prey_probability;  // per second
  QSpinBox* duration_s;
  QSpinBox* run_index;  // 0 = unknown
  QComboBox* status;
  QLineEdit* discard_reason;
  QDateEdit* session_date;
  QLineEdit* operator_name;
  QPlainTextEdit* notes;
  QCheckBox* emulated;
  QLabel* problem;

 private:
  ImportWizard* wizard_;
  QString scanned_folder_;
  QString instance_path_;
};

class PreviewPage : public QWizardPage {
  Q_OBJECT
 public:
  explicit PreviewPage(ImportWizard* wizard);
  ~PreviewPage() override;
  void initializePage() override;
  void cleanupPage() override;
  [[nodiscard]] bool isComplete() const override;
  void cancel();  // cancels a running parse (load_inputs' progress callback returns false)
  [[nodiscard]] bool busy() const;

  // How a run of the batch relates to the study (looked up by run key before anything is
  // written, as `preylab check --study` does); a changed run needs a choice: skip it, or
  // replace it (the old version is kept).
  using RunState = usecases::RunState;
  enum class Choice { import, skip, replace };

  QProgressBar* progress;
  QPushButton* cancel_button;
  QLabel* status;
  // Grouped by rule (diagnostic code): a parent row per code with its count, under it one row
  // per diagnostic: Severity | Where (file:line:column) | Message. Activating a row opens the
  // file read-only at that line (SourceViewer).
  QTreeWidget* diagnostics;
  QTableWidget* runs;  // Run | Robots | Events | Status | In the study | Choice
  QCheckBox* accept_warnings;
  QCheckBox* replace_changed;  // sets every changed run's choice to replace (else skip)

  [[nodiscard]] int diagnosticCount() const;  // every diagnostic, over all groups
  [[nodiscard]] const std::vector<RunState>& runStates() const { return states_; }
  [[nodiscard]] Choice choiceAt(int row) const;
  void setChoice(int row, Choice choice);
  // Opens the diagnostic's file at its line; returns the viewer (nullptr without a file).
  class SourceViewer* openDiagnostic(QTreeWidgetItem* item);

 signals:
  void loadFinished();

 private:
  void finish();
  void fillRunStates(const core::ImportBatch& batch);
  std::vector<RunState> states_;
  struct Job {
    std::atomic<bool> cancelled{false};
    std::atomic<std::uint64_t> bytes_done{0};
    core::ImportBatch batch;
  };
  ImportWizard* wizard_;
  std::shared_ptr<Job> job_;
  QFuture<void> future_;
  QTimer* poll_;
  std::uint64_t total_bytes_ = 0;
  bool loaded_ = false;
};

class ResultPage : public QWizardPage {
  Q_OBJECT
 public:
  explicit ResultPage(ImportWizard* wizard);
  ~ResultPage() override;
  void initializePage() override;
  [[nodiscard]] bool isComplete() const override;
  [[nodiscard]] bool busy() const;

  QProgressBar* progress;
  QLabel* summary;
  QPlainTextEdit* messages;

 signals:
  void importFinished(bool ok);

 private:
  void finish();
  struct Job {
    std::optional<core::Expected<core::ImportReport>> result;
  };
  ImportWizard* wizard_;
  std::shared_ptr<Job> job_;
  QFuture<void> future_;
  QTimer* poll_;
  bool done_ = false;
};

class ImportWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId { kSourcePage, kSessionPage, kPreviewPage, kResultPage };

  // `store` must outlive the wizard; the wizard writes to it only on the result page.
  explicit ImportWizard(core::StudyStore* store, QWidget* parent = nullptr);
  // The study file of `store`: the import then goes through core::StudyStore::import_into (one
  // transaction on its own connection), as `preylab import` does. Empty: store->import_batch.
  void setStudyPath(const QString& path) { study_path_ = path; }
  [[nodiscard]] QString studyPath() const { return study_path_; }
  // The batch as imported: the preview's batch without the runs chosen to be skipped.
  [[nodiscard]] core::ImportBatch chosenBatch(bool* replace) const;
  ~ImportWizard() override;

  [[nodiscard]] SourcePage* sourcePage() const { return source_page_; }
  [[nodiscard]] SessionPage* sessionPage() const { return session_page_; }
  [[nodiscard]] PreviewPage* previewPage() const { return preview_page_; }
  [[nodiscard]] ResultPage* resultPage() const { return result_page_; }

  // What the check and the import read: a folder, a manifest, or the wizard's lab session in
  // memory.
  [[nodiscard]] std::optional<parsers::LoadOptions> loadOptions() const;
  [[nodiscard]] core::StudyStore* store() const { return store_; }
  [[nodiscard]] const std::optional<core::ImportBatch>& batch() const { return batch_; }
  [[nodiscard]] const std::optional<core::ImportReport>& report() const { return report_; }
  [[nodiscard]] int importedRuns() const;

  void reject() override;

 signals:
  void studyChanged();

 private:
  friend class PreviewPage;
  friend class ResultPage;
  core::StudyStore* store_;
  SourcePage* source_page_;
  SessionPage* session_page_;
  PreviewPage* preview_page_;
  ResultPage* result_page_;
  QString study_path_;
  std::optional<core::ImportBatch> batch_;
  core::ImportBatch import_batch_;  // chosenBatch() while the result page imports it
  std::optional<core::ImportReport> report_;
};

}  // namespace preylab::gui
