#include "app/gui/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTabWidget>
#include <QVBoxLayout>

#include "app/gui/import_wizard.hpp"
#include "app/gui/results_view.hpp"
#include "app/gui/study_browser.hpp"
#include "preylab/version.hpp"

namespace preylab::gui {

namespace {
constexpr auto kRecentKey = "recentStudies";
const QString kStudyFilter =
    QObject::tr("preylab studies (*.db *.preylab *.sqlite);;All files (*)");
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setObjectName(QStringLiteral("mainWindow"));
  setWindowTitle(tr("preylab"));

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
  // Export acts on the analysis or validation view on screen (the validation view otherwise).
  auto current_results = [this] {
    return tabs_->currentWidget() == analysis_ ? analysis_ : validation_;
  };
  export_figure_ = file->addAction(tr("&Export Figure…"), this, [this, current_results] {
    tabs_->setCurrentWidget(current_results());
    current_results()->exportCurrentFigureInteractive();
  });
  export_figure_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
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

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About preylab"), this, [this] {
    QMessageBox::about(
        this, tr("About preylab"),
        tr("<b>preylab %1</b> (git %2)<br>Foraging-strategy comparison and "
           "simulator validation for swarm robotics.")
            .arg(QString::fromLatin1(preylab::kVersion), QString::fromLatin1(preylab::kGitHash)));
  });
}

bool MainWindow::openStudy(const QString& path, bool create, QString* error) {
  const auto mode = create ? core::StudyStore::OpenMode::create_or_open
                           : core::StudyStore::OpenMode::existing_only;
  auto opened = core::StudyStore::open(QDir::toNativeSeparators(path).toStdString(), mode);
  if (!opened.ok()) {
    if (error != nullptr) {
      QStringList reasons;
      for (const core::Diagnostic& d : opened.errors()) {
        reasons << QString::fromStdString(d.to_string());
      }
      *error = tr("Cannot open %1:\n%2").arg(path, reasons.join(QLatin1Char('\n')));
    }
    return false;
  }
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
        tr("%1 — %n run(s), schema v%2", nullptr, browser_->matrix().total_runs())
            .arg(QDir::toNativeSeparators(study_path_))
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
  QString path = QFileDialog::getSaveFileName(this, tr("New study"), QDir::homePath(), kStudyFilter,
                                              nullptr, QFileDialog::DontConfirmOverwrite);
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
  wizard->setAttribute(Qt::WA_DeleteOnClose);
  connect(wizard, &ImportWizard::studyChanged, this, &MainWindow::refreshAfterChange);
  wizard->open();
  return wizard;
}

}  // namespace preylab::gui
