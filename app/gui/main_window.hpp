#pragma once
// preylab-gui's main window: open or create a study (recent studies remembered with QSettings),
// the study browser, the lab-session import wizard (also by dropping a session folder on the
// window), and the analysis and validation views with figure and report export; dockable panels
// whose layout is saved, preferences, and a Help menu opening the documentation.
#include <QMainWindow>
#include <QStringList>
#include <QUrl>
#include <functional>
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
  [[nodiscard]] QMenu* helpMenu() const { return help_menu_; }

  // Opens the import wizard with `path` (a lab-session folder or manifest) filled in: what
  // dropping it on the window does. nullptr when no study is open or the path is not usable.
  ImportWizard* importPath(const QString& path);

  // Preferences (QSettings "preferences/…"): default seed and resamples of the analysis and
  // validation views, PNG export scale and DPI, the application font. Applied at start and when
  // the Preferences dialog is accepted.
  void applyPreferences();
  void showPreferences();
  // The docks, toolbars and window geometry, as saved at close and restored at start.
  void saveLayout() const;
  void restoreLayout();

  // A document of the Help menu ("gui.md", "validation.md", ...): its path, empty if not found.
  [[nodiscard]] static QString documentPath(const QString& name);
  // How Help opens a document (QDesktopServices::openUrl; tests record instead).
  void setUrlOpener(std::function<bool(const QUrl&)> opener) { open_url_ = std::move(opener); }

 signals:
  void studyOpened(const QString& path);
  void studyDataChanged();

 private:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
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
  QMenu* help_menu_;
  std::function<bool(const QUrl&)> open_url_;
};

}  // namespace preylab::gui
