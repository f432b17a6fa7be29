#include "app/gui/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QRadioButton>
#include <QScreen>
#include <QSettings>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>

#include "app/gui/import_wizard.hpp"
#include "app/gui/preferences.hpp"
#include "app/gui/results_view.hpp"
#include "app/gui/run_timeline_widget.hpp"
#include "app/gui/study_browser.hpp"
#include "app/gui/widget_helpers.hpp"
#include "preylab/version.hpp"

namespace preylab::gui {

namespace {
constexpr auto kRecentKey = "recentStudies";
const QString kStudyFilter =
    QObject::tr("preylab studies (*.db *.preylab *.sqlite);;All files (*)");
}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      open_url_([](const QUrl& url) { return QDesktopServices::openUrl(url); }) {
  setObjectName(QStringLiteral("mainWindow"));
  setWindowTitle(tr("preylab"));
  setAcceptDrops(true);  // a lab-session folder dropped on the window opens the import wizard

  // Welcome page: shown while no study is open.
  welcome_ = new QWidget;
  welcome_->setObjectName(QStringLiteral("welcomePage"));
  auto* title =
      new QLabel(tr("<h2>preylab</h2><p>Import lab sessions and simulator logs, "
                    "compare learning strategies, validate the simulator.</p>"));
  title->setWordWrap(true);
  auto* new_button = new QPushButton(tr("&New study…"));
  new_button->setObjectName(QStringLiteral("welcomeNew"));
  auto* open_button = new QPushButton(tr("&Open study…"));
  open_button->setObjectName(QStringLiteral("welcomeOpen"));
  auto* recent_label = new QLabel(tr("&Recent studies:"));
  welcome_recent_ = new QListWidget;
  welcome_recent_->setObjectName(QStringLiteral("welcomeRecent"));
  recent_label->setBuddy(welcome_recent_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(new_button);
  buttons->addWidget(open_button);
  buttons->addStretch();
  auto* welcome_layout = new QVBoxLayout(welcome_);
  welcome_layout->setContentsMargins(48, 32, 48, 32);
  welcome_layout->addWidget(title);
  welcome_layout->addLayout(buttons);
  welcome_layout->addWidget(recent_label);
  welcome_layout->addWidget(welcome_recent_, 1);

  browser_ = new StudyBrowser;
  browser_->setObjectName(QStringLiteral("studyBrowser"));
  tabs_ = new QTabWidget;
  tabs_->setObjectName(QStringLiteral("viewTabs"));
  analysis_ = new ResultsView(ResultsView::Kind::analysis);
  analysis_->setObjectName(QStringLiteral("analysisView"));
  validation_ = new ResultsView(ResultsView::Kind::validation);
  validation_->setObjectName(QStringLiteral("validationView"));
  tabs_->addTab(browser_, tr("&Browser"));
  tabs_->addTab(analysis_, tr("&Analysis"));
  tabs_->addTab(validation_, tr("&Validation"));

  stack_ = new QStackedWidget;
  stack_->addWidget(welcome_);
  stack_->addWidget(tabs_);
  setCentralWidget(stack_);

  status_study_ = new QLabel(tr("No study open"));
  status_study_->setObjectName(QStringLiteral("statusStudy"));
  statusBar()->addWidget(status_study_, 1);

  buildMenus();
  connect(new_button, &QPushButton::clicked, new_study_, &QAction::trigger);
  connect(open_button, &QPushButton::clicked, open_study_, &QAction::trigger);
  connect(welcome_recent_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
    QString error;
    if (!openStudy(item->data(Qt::UserRole).toString(), false, &error)) {
      QMessageBox::warning(this, tr("Open study"), error);
    }
  });
  rebuildRecentMenu();
  updateActions();

  // 1280×800 is the smallest layout this window is designed for; smaller screens get 90 %.
  QSize size(1280, 800);
  if (const QScreen* screen = QGuiApplication::primaryScreen()) {
    size = size.boundedTo(screen->availableSize() * 9 / 10);
  }
  resize(size);
  restoreLayout();
}

namespace {
const QString kLayoutKey = QStringLiteral("layout/");
}  // namespace

void MainWindow::saveLayout() const {
  QSettings settings;
  settings.setValue(kLayoutKey + QStringLiteral("geometry"), saveGeometry());
  settings.setValue(kLayoutKey + QStringLiteral("browser"), browser_->saveState());
  settings.setValue(kLayoutKey + QStringLiteral("analysis"), analysis_->saveState());
  settings.setValue(kLayoutKey + QStringLiteral("validation"), validation_->saveState());
}

void MainWindow::restoreLayout() {
  const QSettings settings;
  if (settings.contains(kLayoutKey + QStringLiteral("geometry")))
    restoreGeometry(settings.value(kLayoutKey + QStringLiteral("geometry")).toByteArray());
  browser_->restoreLayout(settings.value(kLayoutKey + QStringLiteral("browser")).toByteArray());
  analysis_->restoreLayout(settings.value(kLayoutKey + QStringLiteral("analysis")).toByteArray());
  validation_->restoreLayout(
      settings.value(kLayoutKey + QStringLiteral("validation")).toByteArray());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  saveLayout();
  QMainWindow::closeEvent(event);
}

void MainWindow::applyPreferences() {
  const Preferences preferences = Preferences::load();
  analysis_->setDefaults(preferences.seed, preferences.resamples);
  validation_->setDefaults(preferences.seed, preferences.resamples);
  if (preferences.custom_font)
    QApplication::setFont(preferences.font);
}

void MainWindow::showPreferences() {
  auto* dialog = new PreferencesDialog(Preferences::load(), this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &QDialog::accepted, this, [this, dialog] {
    dialog->preferences().save();
    applyPreferences();
  });
  dialog->open();
}

QString MainWindow::documentPath(const QString& name) {
  // Installed: <prefix>/share/doc/preylab/docs/ (cmake/packaging.cmake); from the build tree:
  // the source's docs/.
  const QStringList folders{
      QCoreApplication::applicationDirPath() + QStringLiteral("/../share/doc/preylab/docs"),
      QStringLiteral(PREYLAB_DOCS_DIR)};
  for (const QString& folder : folders) {
    const QFileInfo file(folder + QLatin1Char('/') + name);
    if (file.isFile())
      return file.canonicalFilePath();
  }
  return {};
}

// A lab-session folder (or its session.toml, or a single file) dropped on the window.
void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  const QList<QUrl> urls = event->mimeData()->urls();
  if (store_ && urls.size() == 1 && urls.front().isLocalFile())
    event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QList<QUrl> urls = event->mimeData()->urls();
  if (urls.size() != 1 || !urls.front().isLocalFile())
    return;
  event->acceptProposedAction();
  const QString path = urls.front().toLocalFile();
  // Opened after the drop returns: a modal wizard inside the drop handler would block it.
  QTimer::singleShot(0, this, [this, path] {
    if (importPath(path) == nullptr) {
      QMessageBox::warning(this, tr("Import"),
                           tr("%1 is not a lab-session folder, manifest or log file.").arg(path));
    }
  });
}

ImportWizard* MainWindow::importPath(const QString& path) {
  const QFileInfo info(path);
  if (!store_ || !info.exists())
    return nullptr;
  ImportWizard* wizard = startImport();
  if (wizard == nullptr)
    return nullptr;
  SourcePage* source = wizard->sourcePage();
  const QString manifest = info.isDir() ? info.absoluteFilePath() + QStringLiteral("/session.toml")
                                        : info.absoluteFilePath();
  if (QFileInfo(manifest).isFile() && manifest.endsWith(QStringLiteral(".toml"))) {
    source->manifest_mode->setChecked(true);  // a session described by its manifest
    source->manifest_edit->setText(QDir::toNativeSeparators(manifest));
  } else if (info.isDir()) {
    // RCX downloads (the mapping page) when the folder holds any; else every file as it is.
    bool rcx = false;
    for (const ScannedFile& file : scan_session_folder(info.absoluteFilePath()))
      rcx = rcx || file.format == parsers::FileFormat::rcx;
    (rcx ? source->folder_mode : source->files_mode)->setChecked(true);
    source->folder_edit->setText(QDir::toNativeSeparators(info.absoluteFilePath()));
  } else {
    source->files_mode->setChecked(true);
    source->folder_edit->setText(QDir::toNativeSeparators(info.absolutePath()));
  }
  return wizard;
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  new_study_ = file->addAction(tr("&New Study…"), this, &MainWindow::newStudyInteractive);
  new_study_->setShortcut(QKeySequence::New);
  open_study_ = file->addAction(tr("&Open Study…"), this, &MainWindow::openStudyInteractive);
  open_study_->setShortcut(QKeySequence::Open);
  recent_menu_ = file->addMenu(tr("Open &Recent"));
  close_study_ = file->addAction(tr("&Close Study"), this, &MainWindow::closeStudy);
  close_study_->setShortcut(QKeySequence::Close);
  file->addSeparator();
  import_ = file->addAction(tr("&Import Lab Session…"), this, [this] { startImport(); });
  import_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_I));
  import_->setObjectName(QStringLiteral("importAction"));
  file->addSeparator();
  // Export acts on the view on screen: the Browser's run timeline (as shown: time window and
  // robots), else the analysis or validation view (the validation view otherwise).
  auto current_results = [this] {
    return tabs_->currentWidget() == analysis_ ? analysis_ : validation_;
  };
  export_figure_ = file->addAction(tr("&Export Figure…"), this, [this, current_results] {
    if (tabs_->currentWidget() == browser_ && browser_->timeline()->hasRun()) {
      browser_->timeline()->exportInteractive();
      return;
    }
    tabs_->setCurrentWidget(current_results());
    current_results()->exportCurrentFigureInteractive();
  });
  export_figure_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  export_figure_->setObjectName(QStringLiteral("exportFigureAction"));
  export_report_ = file->addAction(tr("Export HTML Re&port…"), this, [this, current_results] {
    tabs_->setCurrentWidget(current_results());
    current_results()->exportReportInteractive();
  });
  export_report_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E));
  file->addSeparator();
  quit_ = file->addAction(tr("&Quit"), qApp, &QApplication::closeAllWindows);
  quit_->setShortcut(QKeySequence::Quit);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  QAction* show_browser =
      view->addAction(tr("&Browser"), this, [this] { tabs_->setCurrentWidget(browser_); });
  show_browser->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_1));
  QAction* show_analysis =
      view->addAction(tr("&Analysis"), this, [this] { tabs_->setCurrentWidget(analysis_); });
  show_analysis->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_2));
  QAction* show_validation =
      view->addAction(tr("&Validation"), this, [this] { tabs_->setCurrentWidget(validation_); });
  show_validation->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_3));

  QMenu* edit = menuBar()->insertMenu(view->menuAction(), new QMenu(tr("&Edit"), this))->menu();
  QAction* preferences = edit->addAction(tr("&Preferences…"), this, &MainWindow::showPreferences);
  preferences->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Comma));
  preferences->setObjectName(QStringLiteral("preferencesAction"));

  view->addSeparator();
  view->addAction(browser_->runDock()->toggleViewAction());
  view->addAction(validation_->verdictDock()->toggleViewAction());
  validation_->verdictDock()->toggleViewAction()->setText(tr("Validation: Verdict"));
  for (ResultsView* results : {analysis_, validation_}) {
    QAction* options = results->optionsDock()->toggleViewAction();
    QAction* tables = results->resultsDock()->toggleViewAction();
    const QString page = results == analysis_ ? tr("Analysis") : tr("Validation");
    options->setText(tr("%1: %2").arg(page, options->text()));
    tables->setText(tr("%1: %2").arg(page, tables->text()));
    view->addAction(options);
    view->addAction(tables);
  }

  help_menu_ = menuBar()->addMenu(tr("&Help"));
  QMenu* help = help_menu_;
  const std::pair<QString, QString> documents[] = {
      {tr("preylab-gui &guide"), QStringLiteral("gui.md")},
      {tr("&Validation method"), QStringLiteral("validation.md")},
      {tr("&Statistics"), QStringLiteral("statistics.md")},
      {tr("File &formats"), QStringLiteral("formats.md")},
      {tr("Study &store"), QStringLiteral("study-store.md")},
  };
  for (const auto& [title, document] : documents) {
    QAction* action = help->addAction(title, this, [this, document] {
      const QString path = documentPath(document);
      if (path.isEmpty() || !open_url_(QUrl::fromLocalFile(path))) {
        QMessageBox::information(
            this, tr("Help"), tr("%1 is not installed with this copy of preylab.").arg(document));
      }
    });
    action->setData(document);
  }
  help->actions().front()->setShortcut(QKeySequence::HelpContents);
  help->addSeparator();
  help->addAction(tr("&About preylab"), this, [this] {
    QMessageBox::about(
        this, tr("About preylab"),
        tr("<b>preylab %1</b> (git %2)<br>Foraging-strategy comparison and "
           "simulator validation for swarm robotics.")
            .arg(QString::fromLatin1(preylab::kVersion), QString::fromLatin1(preylab::kGitHash)));
  });
}

bool MainWindow::openStudy(const QString& path, bool create, QString* error) {
  const std::string native = QDir::toNativeSeparators(path).toStdString();
  auto describe = [&](const std::vector<core::Diagnostic>& errors) {
    if (error != nullptr) {
      QStringList reasons;
      for (const core::Diagnostic& d : errors)
        reasons << QString::fromStdString(d.to_string());
      *error = tr("Cannot open %1:\n%2").arg(path, reasons.join(QLatin1Char('\n')));
    }
    return false;
  };
  if (create && !QFileInfo::exists(path)) {
    // The store creates study files (atomically: an empty import linked into place), as the
    // CLI's `import` does; nothing half-made is left behind on failure.
    auto created = core::StudyStore::import_into(native, core::ImportBatch{}, core::ImportPolicy{});
    if (!created.ok())
      return describe(created.errors());
  }
  auto opened = core::StudyStore::open(native, core::StudyStore::OpenMode::existing_only);
  if (!opened.ok())
    return describe(opened.errors());
  browser_->setStore(nullptr);
  analysis_->setStore(nullptr);
  validation_->setStore(nullptr);
  store_ = std::move(opened.value());
  study_path_ = QFileInfo(path).absoluteFilePath();
  rememberRecent(study_path_);
  setWindowTitle(tr("%1 — preylab").arg(QFileInfo(path).fileName()));
  stack_->setCurrentWidget(tabs_);
  tabs_->setCurrentWidget(browser_);
  refreshAfterChange();
  updateActions();
  emit studyOpened(study_path_);
  return true;
}

void MainWindow::closeStudy() {
  browser_->setStore(nullptr);
  analysis_->setStore(nullptr);
  validation_->setStore(nullptr);
  store_.reset();
  study_path_.clear();
  setWindowTitle(tr("preylab"));
  status_study_->setText(tr("No study open"));
  stack_->setCurrentWidget(welcome_);
  updateActions();
}

void MainWindow::refreshAfterChange() {
  browser_->setStore(store_.get());
  // Results of the previous data are stale: the views are cleared until run again.
  analysis_->setStore(store_.get());
  validation_->setStore(store_.get());
  if (store_) {
    status_study_->setText(
        tr("%1 — %2, schema v%3")
            .arg(QDir::toNativeSeparators(study_path_))
            .arg(count_text(static_cast<std::size_t>(browser_->matrix().total_runs()), "run"))
            .arg(store_->schema_version()));
  }
  emit studyDataChanged();
}

void MainWindow::updateActions() {
  const bool open = store_ != nullptr;
  close_study_->setEnabled(open);
  import_->setEnabled(open);
  export_figure_->setEnabled(open);
  export_report_->setEnabled(open);
}

void MainWindow::newStudyInteractive() {
  QFileDialog dialog(this, tr("New study"), QDir::homePath(), kStudyFilter);
  dialog.setObjectName(QStringLiteral("newStudyDialog"));
  dialog.setAcceptMode(QFileDialog::AcceptSave);
  dialog.setOption(QFileDialog::DontConfirmOverwrite);  // an existing study is opened, asked below
  // Qt's own dialog where no platform dialog exists (offscreen, as under test): it is a widget
  // of this process that a test can fill in.
  if (QGuiApplication::platformName() == QStringLiteral("offscreen"))
    dialog.setOption(QFileDialog::DontUseNativeDialog);
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty())
    return;
  QString path = dialog.selectedFiles().front();
  if (path.isEmpty())
    return;
  if (QFileInfo(path).suffix().isEmpty())
    path += QStringLiteral(".db");
  if (QFileInfo::exists(path)) {
    const auto answer = QMessageBox::question(
        this, tr("New study"),
        tr("%1 exists already. Open it instead? Nothing in it is changed.").arg(path));
    if (answer != QMessageBox::Yes)
      return;
  }
  QString error;
  if (!openStudy(path, true, &error))
    QMessageBox::warning(this, tr("New study"), error);
}

void MainWindow::openStudyInteractive() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open study"),
      study_path_.isEmpty() ? QDir::homePath() : QFileInfo(study_path_).absolutePath(),
      kStudyFilter);
  if (path.isEmpty())
    return;
  QString error;
  if (!openStudy(path, false, &error))
    QMessageBox::warning(this, tr("Open study"), error);
}

QStringList MainWindow::recentStudies() const {
  return QSettings().value(QString::fromLatin1(kRecentKey)).toStringList();
}

void MainWindow::rememberRecent(const QString& path) {
  QStringList recent = recentStudies();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kMaxRecentStudies)
    recent.removeLast();
  QSettings().setValue(QString::fromLatin1(kRecentKey), recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  welcome_recent_->clear();
  const QStringList recent = recentStudies();
  int number = 1;
  for (const QString& path : recent) {
    // "&1 name" gives each entry a mnemonic.
    QAction* action = recent_menu_->addAction(
        tr("&%1 %2").arg(number++).arg(QDir::toNativeSeparators(path)), this, [this, path] {
          QString error;
          if (!openStudy(path, false, &error))
            QMessageBox::warning(this, tr("Open study"), error);
        });
    action->setData(path);
    auto* item = new QListWidgetItem(QDir::toNativeSeparators(path), welcome_recent_);
    item->setData(Qt::UserRole, path);
  }
  recent_menu_->setEnabled(!recent.isEmpty());
}

ImportWizard* MainWindow::startImport() {
  if (!store_)
    return nullptr;
  auto* wizard = new ImportWizard(store_.get(), this);
  wizard->setStudyPath(study_path_);
  wizard->setAttribute(Qt::WA_DeleteOnClose);
  connect(wizard, &ImportWizard::studyChanged, this, &MainWindow::refreshAfterChange);
  wizard->open();
  return wizard;
}

}  // namespace preylab::gui
