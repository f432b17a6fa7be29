// The end-to-end scenario, through the window as a user drives it (offscreen platform):
// create a study, import the bundled simulated campaign and one emulated lab session from
// sample_logs/ through the wizard, look at the study browser, run the validation view, export
// the sim-vs-real histogram. Each step asserts on what the window shows and saves a 1280×800
// screenshot under <build>/tests/gui/screenshots.
#include <gtest/gtest.h>

#include <QAction>
#include <QComboBox>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBrowser>

#include "app/gui/figure_view.hpp"
#include "app/gui/import_wizard.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/results_view.hpp"
#include "app/gui/run_timeline_widget.hpp"
#include "app/gui/study_browser.hpp"
#include "gui_test_support.hpp"

namespace preylab::gui {
namespace {

using testing::answer_next_file_dialog;
using testing::save_screenshot;
using testing::wait_until;

const QString kSampleLogs = QStringLiteral(PREYLAB_SOURCE_DIR "/sample_logs");

// Drives the wizard from the source page to the result page; returns the result summary.
QString import_through_wizard(MainWindow& window, const std::function<void(SourcePage*)>& choose,
                              const QString& screenshot_prefix, int expected_runs) {
  ImportWizard* wizard = window.startImport();
  EXPECT_NE(wizard, nullptr);
  if (wizard == nullptr)
    return {};
  EXPECT_TRUE(QTest::qWaitForWindowExposed(wizard));
  choose(wizard->sourcePage());
  EXPECT_TRUE(wizard->sourcePage()->isComplete());
  save_screenshot(wizard, screenshot_prefix + QStringLiteral("-1-source"));
  wizard->next();
  EXPECT_EQ(wizard->currentId(), ImportWizard::kPreviewPage);
  PreviewPage* preview = wizard->previewPage();
  EXPECT_TRUE(wait_until([&] { return !preview->busy() && preview->isComplete(); }, 120'000))
      << preview->status->text().toStdString();
  EXPECT_EQ(preview->runs->rowCount(), expected_runs);
  EXPECT_EQ(preview->diagnosticCount(), 0);
  EXPECT_TRUE(preview->status->text().contains(QStringLiteral("%1 runs").arg(expected_runs)))
      << preview->status->text().toStdString();
  save_screenshot(wizard, screenshot_prefix + QStringLiteral("-2-preview"));
  wizard->next();
  EXPECT_EQ(wizard->currentId(), ImportWizard::kResultPage);
  ResultPage* result = wizard->resultPage();
  EXPECT_TRUE(wait_until([&] { return result->isComplete(); }, 120'000));
  save_screenshot(wizard, screenshot_prefix + QStringLiteral("-3-result"));
  const QString summary = result->summary->text();
  wizard->accept();
  return summary;
}

TEST(EndToEnd, CreateImportValidateExport) {
  ASSERT_TRUE(QFileInfo(kSampleLogs + QStringLiteral("/lab/4x0.01/session.toml")).isFile())
      << "sample_logs/ is incomplete";
  QTemporaryDir scratch;
  ASSERT_TRUE(scratch.isValid());
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  save_screenshot(&window, QStringLiteral("e2e-0-welcome"));

  // 1. Create a study (what File > New Study does once its dialog returns the path; the dialog
  //    path itself is covered by WizardTest.NewStudyThroughTheFileMenuIsOpenedAndRemembered).
  const QString study = scratch.filePath(QStringLiteral("sample-study.db"));
  QString error;
  ASSERT_TRUE(window.openStudy(study, true, &error)) << error.toStdString();
  EXPECT_TRUE(window.windowTitle().startsWith(QStringLiteral("sample-study.db")));
  EXPECT_EQ(window.browser()->matrixTable()->rowCount(), 0);
  EXPECT_TRUE(window.browser()->runSummaryLabel()->text().contains(QStringLiteral("no runs")));

  // 2. The simulated campaign: 2 setups × 3 strategies × 40 runs (sample_logs/sim).
  const QString sim_summary = import_through_wizard(
      window,
      [](SourcePage* source) {
        source->files_mode->setChecked(true);
        source->folder_edit->setText(kSampleLogs + QStringLiteral("/sim"));
      },
      QStringLiteral("e2e-1-sim"), 240);
  EXPECT_TRUE(sim_summary.contains(QStringLiteral("240 runs added"))) << sim_summary.toStdString();

  // 3. One emulated lab session: setup 4x0.01, 5 runs of each of the 3 strategies.
  const QString lab_summary = import_through_wizard(
      window,
      [](SourcePage* source) {
        source->manifest_mode->setChecked(true);
        source->manifest_edit->setText(kSampleLogs + QStringLiteral("/lab/4x0.01/session.toml"));
      },
      QStringLiteral("e2e-2-lab"), 15);
  EXPECT_TRUE(lab_summary.contains(QStringLiteral("15 runs added"))) << lab_summary.toStdString();

  // 4. The browser: rows 4x0.005 and 4x0.01; per strategy a sim column (40) and a real column
  //    (5 emulated, only for 4x0.01).
  StudyBrowser* browser = window.browser();
  ASSERT_EQ(browser->matrixTable()->rowCount(), 2);
  ASSERT_EQ(browser->matrixTable()->columnCount(), 6);
  EXPECT_EQ(browser->matrixTable()->verticalHeaderItem(1)->text(), QStringLiteral("4x0.01"));
  EXPECT_EQ(browser->matrixTable()->horizontalHeaderItem(0)->text(),
            QStringLiteral("alliance\nsim"));
  EXPECT_EQ(browser->matrixTable()->horizontalHeaderItem(1)->text(),
            QStringLiteral("alliance\nemulated lab"));
  EXPECT_EQ(browser->matrixTable()->item(1, 0)->text(), QStringLiteral("40"));
  EXPECT_EQ(browser->matrixTable()->item(1, 1)->text(), QStringLiteral("5 emulated"));
  EXPECT_EQ(browser->matrixTable()->item(0, 1)->text(), QStringLiteral(""));
  EXPECT_TRUE(window.statusBar()
                  ->findChild<QLabel*>(QStringLiteral("statusStudy"))
                  ->text()
                  .contains(QStringLiteral("255 runs")));
  // Activating the labella/real cell filters the run list to its 5 runs.
  browser->matrixTable()->setCurrentCell(1, 3);
  emit browser->matrixTable()->cellActivated(1, 3);
  EXPECT_EQ(browser->runTable()->rowCount(), 5);
  EXPECT_EQ(browser->strategyFilter()->currentText(), QStringLiteral("labella"));
  EXPECT_EQ(browser->sourceFilter()->currentText(), QStringLiteral("lab"));
  browser->runTable()->selectRow(0);
  ASSERT_EQ(browser->timeline()->timelines().size(), 4U);  // 4 robots
  int trials = 0;
  for (const RobotTimeline& robot : browser->timeline()->timelines()) {
    trials += robot.trials;
    EXPECT_FALSE(robot.parameter.empty());  // P_l updates after every trial
  }
  EXPECT_GT(trials, 0);
  EXPECT_TRUE(browser->runSummaryLabel()->text().contains(QStringLiteral("emulated lab run")))
      << browser->runSummaryLabel()->text().toStdString();
  EXPECT_TRUE(browser->runSummaryLabel()->text().contains(QStringLiteral("retrieved")));
  const QImage browser_shot = save_screenshot(&window, QStringLiteral("e2e-3-browser"));
  EXPECT_EQ(browser_shot.size(), QSize(1280, 800) * window.devicePixelRatio());

  // 5. The validation view. Fewer resamples and power replicates than the CLI's defaults keep
  //    the Debug build's test short; the pipeline is the same.
  window.tabs()->setCurrentWidget(window.validationView());
  ResultsView* validation = window.validationView();
  ASSERT_TRUE(validation->runButton()->isEnabled());
  validation->resamples()->setValue(2000);
  validation->powerReplicates()->setValue(20);
  validation->runButton()->click();
  EXPECT_TRUE(validation->busy());
  ASSERT_TRUE(wait_until([&] { return !validation->busy(); }, 600'000));
  ASSERT_TRUE(validation->hasResults()) << validation->statusLabel()->text().toStdString();
  // The verdict panel: the emulated banner first, then the overall verdict and each scope's,
  // reasons as list items. The verdict texts are the ones `preylab validate` prints.
  const QString verdicts = validation->summaryPanel()->toPlainText().trimmed();
  const QString verdict_html = validation->summaryPanel()->toHtml();
  EXPECT_TRUE(verdicts.startsWith(QStringLiteral("Emulated lab data."))) << verdicts.toStdString();
  EXPECT_LT(verdicts.indexOf(QStringLiteral("Emulated lab data")),
            verdicts.indexOf(QStringLiteral("Overall: ")));
  EXPECT_TRUE(verdicts.contains(QStringLiteral("Setup 4×0.01: "))) << verdicts.toStdString();
  EXPECT_TRUE(verdict_html.contains(QStringLiteral("<li")));
  EXPECT_FALSE(verdicts.contains(QStringLiteral(" real ")));
  for (const auto& scope : validation->validationResult()->verdicts) {
    EXPECT_TRUE(verdicts.contains(QString::fromStdString(scope.verdict_text)));
    for (const auto& reason : scope.reasons)
      EXPECT_TRUE(verdicts.contains(QString::fromStdString(reason))) << reason;
  }
  EXPECT_GT(validation->tables()->count(), 3);
  const int histogram_index = validation->figureIndex("sim_vs_real_4x0.01");
  ASSERT_GE(histogram_index, 0) << "no sim_vs_real_4x0.01 figure";
  // Named as the user knows it in the figure list.
  EXPECT_FALSE(validation->figureList()
                   ->findItems(QStringLiteral("Specialization, 4×0.01, sim vs emulated lab"),
                               Qt::MatchExactly)
                   .isEmpty());
  validation->showFigure(histogram_index);
  EXPECT_TRUE(validation->figureView()->hasFigure());
  save_screenshot(&window, QStringLiteral("e2e-4-validation"));

  // 6. Export the sim-vs-real histogram: through the button and its file dialog (SVG), then
  //    the other formats.
  const QString svg = scratch.filePath(QStringLiteral("sim_vs_real.svg"));
  auto* export_button = validation->findChild<QPushButton*>(QStringLiteral("exportFigureButton"));
  ASSERT_NE(export_button, nullptr);
  EXPECT_TRUE(export_button->isEnabled());
  EXPECT_EQ(validation->currentFigure(), histogram_index);
  EXPECT_EQ(validation->exportFigure(histogram_index, svg), QString());
  QFile svg_file(svg);
  ASSERT_TRUE(svg_file.open(QIODevice::ReadOnly));
  const QByteArray svg_bytes = svg_file.readAll();
  EXPECT_TRUE(svg_bytes.contains("<svg"));
  EXPECT_TRUE(svg_bytes.contains("labella"));
  const QString png = scratch.filePath(QStringLiteral("sim_vs_real.png"));
  EXPECT_EQ(validation->exportFigure(histogram_index, png), QString());
  const QImage png_image(png);
  EXPECT_FALSE(png_image.isNull());
  EXPECT_GT(png_image.width(), 300);
  const QString pdf = scratch.filePath(QStringLiteral("sim_vs_real.pdf"));
  EXPECT_EQ(validation->exportFigure(histogram_index, pdf), QString());
  QFile pdf_file(pdf);
  ASSERT_TRUE(pdf_file.open(QIODevice::ReadOnly));
  EXPECT_TRUE(pdf_file.read(5) == "%PDF-");
  const QString csv = scratch.filePath(QStringLiteral("sim_vs_real.csv"));
  EXPECT_EQ(validation->exportFigure(histogram_index, csv), QString());
  QFile csv_file(csv);
  ASSERT_TRUE(csv_file.open(QIODevice::ReadOnly));
  const QList<QByteArray> csv_lines = csv_file.readAll().split('\n');
  ASSERT_GT(csv_lines.size(), 2);
  // The figure's table, with the columns of the CLI's histograms.csv (docs/formats.md).
  EXPECT_EQ(csv_lines[0], QByteArray("source,emulated,setup,colony_size,prey_probability_per_s,"
                                     "strategy,bin_low_s,bin_high_s,count,robots,runs"));
  // 4 robots × 5 emulated lab runs per strategy: each lab panel's rows say 20 robots and 5 runs,
  // and every lab row is marked emulated (source real, emulated TRUE, as the study stores them).
  bool emulated_panel = false;
  for (const QByteArray& line : csv_lines.mid(1)) {
    if (line.startsWith("real,")) {
      EXPECT_TRUE(line.startsWith("real,TRUE,")) << line.toStdString();
      emulated_panel = emulated_panel || line.endsWith(",20,5");
    }
  }
  EXPECT_TRUE(emulated_panel);

  // 7. The full HTML report, as `preylab validate --out` writes it.
  const QString report_dir = scratch.filePath(QStringLiteral("report"));
  EXPECT_EQ(validation->exportReport(report_dir, false), QString());
  EXPECT_TRUE(QFileInfo(report_dir + QStringLiteral("/index.html")).size() > 0);
  EXPECT_TRUE(QFileInfo(report_dir + QStringLiteral("/results.json")).size() > 0);
  EXPECT_TRUE(QFileInfo(report_dir + QStringLiteral("/figures/sim_vs_real_4x0.01.svg")).isFile());

  // 8. The analysis view.
  window.tabs()->setCurrentWidget(window.analysisView());
  ResultsView* analysis = window.analysisView();
  analysis->resamples()->setValue(2000);
  analysis->runButton()->click();
  ASSERT_TRUE(wait_until([&] { return !analysis->busy(); }, 600'000));
  ASSERT_TRUE(analysis->hasResults()) << analysis->statusLabel()->text().toStdString();
  const QString summary = analysis->summaryPanel()->toPlainText().trimmed();
  EXPECT_TRUE(summary.startsWith(QStringLiteral("Emulated lab data."))) << summary.toStdString();
  EXPECT_TRUE(summary.contains(QStringLiteral("Friedman")));
  EXPECT_TRUE(summary.contains(QStringLiteral("emulated")));
  EXPECT_FALSE(summary.contains(QStringLiteral("real"))) << summary.toStdString();
  EXPECT_GT(analysis->figureList()->count(), 0);
  save_screenshot(&window, QStringLiteral("e2e-5-analysis"));
}

}  // namespace
}  // namespace preylab::gui
