#pragma once
// preylab-gui's main window: open or create a study (recent studies remembered with QSettings),
// the study browser, the lab-session import wizard, and the analysis and validation views with
// figure and report export.
#include <QMainWindow>
#include <QStringList>
#include <memory>

#include "core/study_store.hpp"

class QAction;
class QLabel;
class QListWidget;
class QMenu;
class QStackedWidget;
class QTabWidget;

namespace preylab::gui {

class ImportWizard;
class ResultsView;
class StudyBrowser;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  static constexpr int kMaxRecentStudies = 8;

  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens (create = true: creates when missing) the study file; on failure shows nothing and
  // returns the reason in `error`. Interactive callers go through the File menu.
  bool openStudy(const QString& path, bool create, QString* error = nullptr);
  void closeStudy();
  [[nodiscard]] core::StudyStore* store() const { return store_.get(); }
  [[nodiscard]] QString studyPath() const { return study_path_; }
  [[nodiscard]] QStringList recentStudies() const;

  // A window-modal import wizard on the open study (nullptr when no study is open).
  ImportWizard* startImport();

  [[nodiscard]] StudyBrowser* browser() const { return browser_; }
  [[nodiscard]] ResultsView* analysisView() const { return analysis_; }
  [[nodiscard]] ResultsView* validationView() const { return validation_; }
  [[nodiscard]] QTabWidget* tabs() const { return tabs_; }
  [[nodiscard]] QAction* newStudyAction() const { return new_study_; }
  [[nodiscard]] QAction* openStudyAction() const { return open_study_; }
  [[nodiscard]] QAction* importAction() const { return import_; }

 signals:
  void studyOpened(const QString& path);
  void studyDataChanged();

 private:
  void buildMenus();
  void newStudyInteractive();
  void openStudyInteractive();
  void rememberRecent(const QString& path);
  void rebuildRecentMenu();
  void refreshAfterChange();
  void updateActions();

  std::unique_ptr<core::StudyStore> store_;
  QString study_path_;
  QStackedWidget* stack_;
  QWidget* welcome_;
  QListWidget* welcome_recent_;
  QTabWidget* tabs_;
  StudyBrowser* browser_;
  ResultsView* analysis_;
  ResultsView* validation_;
  QLabel* status_study_;
  QMenu* recent_menu_;
  QAction* new_study_;
  QAction* open_study_;
  QAction* close_study_;
  QAction* import_;
  QAction* export_figure_;
  QAction* export_report_;
  QAction* quit_;
};

}  // namespace preylab::gui
