// End-to-end tests of the main window and the import wizard on a small emulated session written
// by the project's own writers (session_fixture.hpp). Runs under QT_QPA_PLATFORM=offscreen.
#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSettings>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QTreeWidget>

#include "app/gui/import_wizard.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/run_timeline_widget.hpp"
#include "app/gui/source_viewer.hpp"
#include "app/gui/study_browser.hpp"
#include "gui_test_support.hpp"
#include "session_fixture.hpp"

namespace preylab::gui {
namespace {

using testing::answer_next_file_dialog;
using testing::save_screenshot;
using testing::wait_until;

class WizardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(scratch_.isValid());
    QSettings().clear();
    window_ = std::make_unique<MainWindow>();
    window_->resize(1280, 800);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
  }
  void TearDown() override { window_.reset(); }

  QString scratch(const QString& name) const { return scratch_.filePath(name); }

  // Opens the wizard and fills the source page with the fixture's folder (instance pre-filled).
  ImportWizard* startWizard(const testing::SessionFixture& fixture) {
    ImportWizard* wizard = window_->startImport();
    EXPECT_NE(wizard, nullptr);
    if (wizard == nullptr)
      return nullptr;
    EXPECT_TRUE(QTest::qWaitForWindowExposed(wizard));
    wizard->sourcePage()->folder_edit->setText(fixture.folder);
    return wizard;
  }

  QTemporaryDir scratch_;
  std::unique_ptr<MainWindow> window_;
};

// File › New Study opens Qt's own (non-native) file dialog under the offscreen platform; the
// test answers it and the store creates the study (StudyStore::import_into).
TEST_F(WizardTest, NewStudyThroughTheFileMenuIsOpenedAndRemembered) {
  const QString path = scratch(QStringLiteral("menu-study.db"));
  answer_next_file_dialog(path);
  window_->newStudyAction()->trigger();
  ASSERT_TRUE(wait_until([&] { return window_->store() != nullptr; }));
  EXPECT_TRUE(QFile::exists(path));
  EXPECT_TRUE(window_->windowTitle().contains(QStringLiteral("menu-study.db")));
  EXPECT_EQ(window_->tabs()->currentWidget(), window_->browser());
  EXPECT_EQ(window_->browser()->matrixTable()->rowCount(), 0);
  EXPECT_EQ(window_->browser()->runTable()->rowCount(), 0);
  EXPECT_TRUE(window_->importAction()->isEnabled());
  ASSERT_FALSE(window_->recentStudies().isEmpty());
  EXPECT_EQ(window_->recentStudies().front(), path);
}

TEST_F(WizardTest, RecentStudiesKeepTheNewestFirstAndAtMostEight) {
  for (int i = 0; i < MainWindow::kMaxRecentStudies + 2; ++i) {
    QString error;
    ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("s%1.db").arg(i)), true, &error))
        << error.toStdString();
  }
  const QStringList recent = window_->recentStudies();
  ASSERT_EQ(recent.size(), MainWindow::kMaxRecentStudies);
  EXPECT_EQ(recent.front(), scratch(QStringLiteral("s9.db")));
  EXPECT_EQ(recent.back(), scratch(QStringLiteral("s2.db")));
  // Reopening an older one moves it to the front without duplicating it.
  ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("s5.db")), false));
  EXPECT_EQ(window_->recentStudies().front(), scratch(QStringLiteral("s5.db")));
  EXPECT_EQ(window_->recentStudies().count(scratch(QStringLiteral("s5.db"))), 1);
}

TEST_F(WizardTest, OpeningAMissingStudyFailsWithAReason) {
  QString error;
  EXPECT_FALSE(window_->openStudy(scratch(QStringLiteral("absent.db")), false, &error));
  EXPECT_FALSE(error.isEmpty());
  EXPECT_EQ(window_->store(), nullptr);
}

TEST_F(WizardTest, FolderImportPrefillsTheMappingAndShowsTheRunInTheBrowser) {
  ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("folder.db")), true));
  const auto fixture = testing::write_session_fixture(scratch_.path());
  ImportWizard* wizard = startWizard(fixture);
  ASSERT_NE(wizard, nullptr);
  // The instance file is found by content in the folder.
  EXPECT_EQ(QFileInfo(wizard->sourcePage()->instance_edit->text()).fileName(),
            QStringLiteral("instance-p0.01-s0042.txt"));
  ASSERT_TRUE(wizard->sourcePage()->isComplete());
  wizard->next();
  ASSERT_EQ(wizard->currentId(), ImportWizard::kSessionPage);

  SessionPage* session = wizard->sessionPage();
  ASSERT_EQ(session->robot_table->rowCount(), 4);
  for (int row = 0; row < 4; ++row) {
    EXPECT_EQ(session->robot_table->item(row, 0)->text(),
              QStringLiteral("robot%1.rcx").arg(row + 1));
    EXPECT_EQ(session->robot_table->item(row, 1)->data(Qt::EditRole).toInt(), row + 1);
    EXPECT_EQ(session->robot_table->item(row, 2)->text(), QStringLiteral("labella"));
  }
  EXPECT_EQ(session->strategy->currentText(), QStringLiteral("labella"));
  EXPECT_EQ(session->colony_size->value(), 4);
  EXPECT_DOUBLE_EQ(session->prey_probability->value(), 0.01);
  EXPECT_EQ(session->duration_s->value(), 3600);
  session->emulated->setChecked(true);
  session->operator_name->setText(QStringLiteral("bench operator"));
  session->notes->setPlainText(QStringLiteral("fixture session"));
  save_screenshot(wizard, QStringLiteral("wizard-mapping"));
  ASSERT_TRUE(session->isComplete());
  wizard->next();

  ASSERT_EQ(wizard->currentId(), ImportWizard::kPreviewPage);
  PreviewPage* preview = wizard->previewPage();
  ASSERT_TRUE(wait_until([&] { return preview->isComplete(); }))
      << preview->status->text().toStdString();
  EXPECT_EQ(preview->runs->rowCount(), 1);
  EXPECT_TRUE(preview->runs->item(0, 0)->text().contains(QStringLiteral("emulated")));
  EXPECT_EQ(preview->runs->item(0, 1)->text(), QStringLiteral("4"));
  EXPECT_EQ(preview->runs->item(0, 2)->text(), QStringLiteral("20"));  // 4 robots × 5 records
  EXPECT_TRUE(preview->status->text().contains(QStringLiteral("1 run ")));
  // Nothing is written before the Import button.
  EXPECT_TRUE(window_->store()->list_runs().empty());
  save_screenshot(wizard, QStringLiteral("wizard-preview"));
  wizard->next();

  ASSERT_EQ(wizard->currentId(), ImportWizard::kResultPage);
  ResultPage* result = wizard->resultPage();
  ASSERT_TRUE(wait_until([&] { return result->isComplete(); }));
  EXPECT_TRUE(result->summary->text().contains(QStringLiteral("1 run added")))
      << result->summary->text().toStdString();
  EXPECT_EQ(wizard->importedRuns(), 1);
  save_screenshot(wizard, QStringLiteral("wizard-result"));
  wizard->accept();

  // The browser shows the run: one setup row, one real labella column, one emulated run.
  StudyBrowser* browser = window_->browser();
  ASSERT_EQ(browser->matrixTable()->rowCount(), 1);
  ASSERT_EQ(browser->matrixTable()->columnCount(), 1);
  EXPECT_EQ(browser->matrixTable()->verticalHeaderItem(0)->text(), QStringLiteral("4x0.01"));
  EXPECT_EQ(browser->matrixTable()->horizontalHeaderItem(0)->text(),
            QStringLiteral("labella\nemulated lab"));
  EXPECT_EQ(browser->matrixTable()->item(0, 0)->text(), QStringLiteral("1 emulated"));
  ASSERT_EQ(browser->runTable()->rowCount(), 1);
  EXPECT_EQ(browser->runTable()->item(0, 0)->text(), QStringLiteral("emulated lab"));
  browser->runTable()->selectRow(0);
  ASSERT_EQ(browser->timeline()->timelines().size(), 4U);
  EXPECT_EQ(browser->timeline()->timelines()[0].successes, 1);
  // 4 prey retrieved; 30 prey appear in the hour (fixture).
  EXPECT_TRUE(browser->runSummaryLabel()->text().contains(QStringLiteral("retrieved 4 of 30")))
      << browser->runSummaryLabel()->text().toStdString();
  EXPECT_TRUE(browser->runSummaryLabel()->text().contains(QStringLiteral("fixture session")));
  save_screenshot(window_.get(), QStringLiteral("browser-run"));
}

TEST_F(WizardTest, GarbledDownloadIsShownWithFileAndLineAndNothingIsWritten) {
  ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("garbled.db")), true));
  const auto fixture = testing::write_session_fixture(scratch_.path());
  {
    // Line 7 is robot 3's third record ("3 <t> 3 0"): make its time unreadable.
    QFile file(fixture.rcx_files[2]);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly));
    QList<QByteArray> lines = file.readAll().split('\n');
    file.close();
    ASSERT_GT(lines.size(), 7);
    lines[6] = "3 2x0y 3 0";
    ASSERT_TRUE(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
    file.write(lines.join('\n'));
  }
  ImportWizard* wizard = startWizard(fixture);
  ASSERT_NE(wizard, nullptr);
  wizard->next();
  SessionPage* session = wizard->sessionPage();
  ASSERT_EQ(session->robot_table->rowCount(), 4);
  // The garbled file cannot be read for its robot id: the page says why and leaves it unmapped.
  EXPECT_FALSE(session->robot_table->item(2, 4)->text().isEmpty());
  EXPECT_EQ(session->robot_table->item(2, 1)->data(Qt::EditRole).toInt(), 0);
  session->robot_table->item(2, 1)->setData(Qt::EditRole, 3);  // the user maps it by hand
  wizard->next();
  PreviewPage* preview = wizard->previewPage();
  ASSERT_TRUE(wait_until([&] { return !preview->busy() && preview->diagnosticCount() > 0; }));
  // Grouped by rule: a parent row per diagnostic code, the diagnostics under it.
  QTreeWidgetItem* garbled = nullptr;
  for (int g = 0; g < preview->diagnostics->topLevelItemCount(); ++g) {
    QTreeWidgetItem* group = preview->diagnostics->topLevelItem(g);
    EXPECT_GT(group->childCount(), 0);
    EXPECT_TRUE(group->text(2).contains(QString::number(group->childCount())));
    for (int c = 0; c < group->childCount(); ++c) {
      QTreeWidgetItem* item = group->child(c);
      if (item->text(0) == QStringLiteral("error") &&
          item->text(1).endsWith(QStringLiteral("robot3.rcx:7:3"))) {
        garbled = item;
      }
    }
  }
  ASSERT_NE(garbled, nullptr) << "no error at robot3.rcx:7:3";
  EXPECT_FALSE(garbled->parent()->text(0).isEmpty());  // the rule's code
  // Its file:line opens a read-only viewer at line 7, whose text is the garbled record.
  SourceViewer* viewer = preview->openDiagnostic(garbled);
  ASSERT_NE(viewer, nullptr);
  EXPECT_EQ(viewer->currentLine(), 7);
  EXPECT_TRUE(viewer->text()->isReadOnly());
  EXPECT_EQ(viewer->text()->textCursor().block().text(), QStringLiteral("3 2x0y 3 0"));
  save_screenshot(viewer, QStringLiteral("wizard-source-viewer"));
  viewer->close();
  EXPECT_EQ(preview->openDiagnostic(garbled->parent()), nullptr);  // a group row opens nothing
  EXPECT_FALSE(preview->isComplete());
  EXPECT_TRUE(preview->status->text().contains(QStringLiteral("error")));
  save_screenshot(wizard, QStringLiteral("wizard-preview-errors"));
  EXPECT_TRUE(window_->store()->list_runs().empty());
  wizard->reject();
}

TEST_F(WizardTest, DiscardedRunNeedsAReason) {
  ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("discard.db")), true));
  const auto fixture = testing::write_session_fixture(scratch_.path());
  ImportWizard* wizard = startWizard(fixture);
  ASSERT_NE(wizard, nullptr);
  wizard->next();
  SessionPage* session = wizard->sessionPage();
  session->status->setCurrentIndex(session->status->findData(QStringLiteral("discarded")));
  EXPECT_FALSE(session->isComplete());
  EXPECT_TRUE(session->problem->text().contains(QStringLiteral("reason")));
  session->discard_reason->setText(QStringLiteral("robot 2 lost a track"));
  EXPECT_TRUE(session->isComplete());
  const parsers::LabSession described = session->session();
  ASSERT_EQ(described.runs.size(), 1U);
  EXPECT_EQ(described.runs[0].status, core::RunStatus::discarded);
  EXPECT_EQ(described.runs[0].discard_reason, "robot 2 lost a track");
  EXPECT_EQ(described.runs[0].robots.size(), 4U);
  wizard->reject();
}

// Drives the wizard over the fixture's folder with `operator_name` to the loaded preview page.
PreviewPage* preview_fixture(ImportWizard* wizard, const QString& operator_name) {
  wizard->next();
  EXPECT_EQ(wizard->currentId(), ImportWizard::kSessionPage);
  wizard->sessionPage()->emulated->setChecked(true);
  wizard->sessionPage()->operator_name->setText(operator_name);
  wizard->next();
  PreviewPage* preview = wizard->previewPage();
  EXPECT_TRUE(wait_until([&] { return !preview->busy() && preview->isComplete(); }))
      << preview->status->text().toStdString();
  return preview;
}

QString import_from_preview(ImportWizard* wizard) {
  wizard->next();
  ResultPage* result = wizard->resultPage();
  EXPECT_TRUE(wait_until([&] { return result->isComplete(); }));
  const QString summary = result->summary->text();
  wizard->accept();
  return summary;
}

TEST_F(WizardTest, DuplicatesAndConflictsAreFlaggedWithAChoicePerRun) {
  ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("conflict.db")), true));
  const auto fixture = testing::write_session_fixture(scratch_.path());
  {
    ImportWizard* wizard = startWizard(fixture);
    PreviewPage* preview = preview_fixture(wizard, QStringLiteral("first operator"));
    ASSERT_EQ(preview->runStates().size(), 1U);
    EXPECT_EQ(preview->runStates()[0], PreviewPage::RunState::new_run);
    EXPECT_EQ(preview->runs->item(0, 4)->text(), QStringLiteral("new"));
    EXPECT_TRUE(import_from_preview(wizard).contains(QStringLiteral("1 run added")));
  }
  const std::string key = window_->store()->list_runs().front().id;
  {
    // The same session again: a duplicate, left as it is.
    ImportWizard* wizard = startWizard(fixture);
    PreviewPage* preview = preview_fixture(wizard, QStringLiteral("first operator"));
    ASSERT_EQ(preview->runStates().size(), 1U);
    EXPECT_EQ(preview->runStates()[0], PreviewPage::RunState::unchanged);
    EXPECT_TRUE(preview->runs->item(0, 4)->text().contains(QStringLiteral("unchanged")));
    EXPECT_TRUE(import_from_preview(wizard).contains(QStringLiteral("0 runs added, 1 unchanged")));
  }
  {
    // Another operator name: the same run key with other content, a conflict. Skip leaves the
    // stored run alone.
    ImportWizard* wizard = startWizard(fixture);
    PreviewPage* preview = preview_fixture(wizard, QStringLiteral("second operator"));
    ASSERT_EQ(preview->runStates()[0], PreviewPage::RunState::changed);
    EXPECT_TRUE(preview->runs->item(0, 4)->text().startsWith(QStringLiteral("conflict")));
    EXPECT_NE(preview->runs->cellWidget(0, 5), nullptr);  // the per-run choice
    EXPECT_EQ(preview->choiceAt(0), PreviewPage::Choice::skip);
    EXPECT_TRUE(
        preview->status->text().contains(QStringLiteral("1 differs from the stored version")));
    save_screenshot(wizard, QStringLiteral("wizard-preview-conflict"));
    const QString summary = import_from_preview(wizard);
    EXPECT_TRUE(summary.contains(QStringLiteral("0 runs added, 0 unchanged, 0 replaced")))
        << summary.toStdString();
    EXPECT_EQ(window_->store()->load_run(key)->operator_name, "first operator");
  }
  {
    // Replace: the new content becomes current, the old version is kept.
    ImportWizard* wizard = startWizard(fixture);
    PreviewPage* preview = preview_fixture(wizard, QStringLiteral("second operator"));
    preview->setChoice(0, PreviewPage::Choice::replace);
    const QString summary = import_from_preview(wizard);
    EXPECT_TRUE(summary.contains(QStringLiteral("1 replaced"))) << summary.toStdString();
    EXPECT_EQ(window_->store()->load_run(key)->operator_name, "second operator");
    EXPECT_EQ(window_->store()->run_versions(key).size(), 2U);
  }
}

TEST_F(WizardTest, DroppingASessionFolderOpensTheWizardOnIt) {
  ASSERT_TRUE(window_->openStudy(scratch(QStringLiteral("drop.db")), true));
  const auto fixture = testing::write_session_fixture(scratch_.path());
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(fixture.folder)});
  const QPoint centre = window_->rect().center();
  QDragEnterEvent enter(centre, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(QPointF(centre), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &drop);
  ImportWizard* wizard = nullptr;
  ASSERT_TRUE(wait_until([&] {
    wizard = window_->findChild<ImportWizard*>();
    return wizard != nullptr && wizard->isVisible();
  }));
  // RCX downloads: the mapping path, folder and instance filled in.
  EXPECT_TRUE(wizard->sourcePage()->folder_mode->isChecked());
  EXPECT_EQ(QFileInfo(wizard->sourcePage()->folder_edit->text()).absoluteFilePath(),
            QFileInfo(fixture.folder).absoluteFilePath());
  EXPECT_TRUE(wizard->sourcePage()->isComplete());
  wizard->reject();
  // A folder with a session.toml opens on the manifest.
  ImportWizard* manifest =
      window_->importPath(QStringLiteral(PREYLAB_SOURCE_DIR "/sample_logs/lab/4x0.01"));
  ASSERT_NE(manifest, nullptr);
  EXPECT_TRUE(manifest->sourcePage()->manifest_mode->isChecked());
  EXPECT_TRUE(
      manifest->sourcePage()->manifest_edit->text().endsWith(QStringLiteral("session.toml")));
  manifest->reject();
}

}  // namespace
}  // namespace preylab::gui
