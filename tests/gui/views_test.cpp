// The analysis, validation and browser views on the bundled sample study (sample_logs/: the
// simulated campaign and the emulated lab session of setup 4x0.01), under the offscreen
// platform: live options, real cancellation, formatted sortable tables, the verdict panel, figure
// names, interactive figures and timelines, exports equal to the CLI's, and the desktop
// conventions (docks with a saved layout, preferences, Help).
#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMouseEvent>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QWheelEvent>
#include <map>

#include "app/gui/figure_export.hpp"
#include "app/gui/figure_view.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/preferences.hpp"
#include "app/gui/result_table.hpp"
#include "app/gui/results_view.hpp"
#include "app/gui/run_timeline_widget.hpp"
#include "app/gui/study_browser.hpp"
#include "core/study_store.hpp"
#include "gui_test_support.hpp"
#include "parsers/load_inputs.hpp"

namespace preylab::gui {
namespace {

using testing::answer_next_file_dialog;
using testing::save_screenshot;
using testing::wait_until;

const std::string kSampleLogs = PREYLAB_SOURCE_DIR "/sample_logs";

// The sample study, imported once per test binary as `preylab import` does (load_inputs, then
// one import_into): 240 sim runs and 15 emulated lab runs of setup 4x0.01.
class ViewsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new QTemporaryDir;
    study_ = scratch_->filePath(QStringLiteral("sample.db"));
    parsers::LoadOptions options;
    options.paths = {kSampleLogs + "/sim"};
    options.manifests = {kSampleLogs + "/lab/4x0.01/session.toml"};
    const core::ImportBatch batch = parsers::load_inputs(options);
    ASSERT_FALSE(core::has_errors(batch.diagnostics));
    auto imported = core::StudyStore::import_into(study_.toStdString(), batch, {});
    ASSERT_TRUE(imported.ok());
    ASSERT_EQ(imported.value().report.runs_added, 255);
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  void SetUp() override {
    QSettings().clear();
    window_ = std::make_unique<MainWindow>();
    window_->resize(1280, 800);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    QString error;
    ASSERT_TRUE(window_->openStudy(study_, false, &error)) << error.toStdString();
  }
  void TearDown() override { window_.reset(); }

  // Runs `view` with few resamples (the pipeline is the CLI's; fewer draws keep tests short).
  static void compute(ResultsView* view, int resamples = 2000) {
    view->resamples()->setValue(resamples);
    view->powerReplicates()->setValue(20);
    view->runButton()->click();
    ASSERT_TRUE(wait_until([&] { return !view->busy(); }, 120'000));
    ASSERT_TRUE(view->hasResults()) << view->statusLabel()->text().toStdString();
  }

  static QTemporaryDir* scratch_;
  static QString study_;
  std::unique_ptr<MainWindow> window_;
};
QTemporaryDir* ViewsTest::scratch_ = nullptr;
QString ViewsTest::study_;

// --- readable tables ----------------------------------------------------------------------------

TEST(ResultTable, NumbersAreRoundedForReadingAndHeadersCarryUnits) {
  // The example: 82.85714285714286 shows as 82.86 (4 significant digits).
  EXPECT_EQ(cell_display(QStringLiteral("percent"), QStringLiteral("82.85714285714286")),
            QStringLiteral("82.86"));
  EXPECT_EQ(cell_display(QStringLiteral("efficiency_prey_per_duty_h"), QStringLiteral("0.1234567")),
            QStringLiteral("0.123"));
  EXPECT_EQ(cell_display(QStringLiteral("n_blocks"), QStringLiteral("40")), QStringLiteral("40"));
  EXPECT_EQ(cell_display(QStringLiteral("p_adjusted"), QStringLiteral("0.04567")),
            QStringLiteral("0.0457"));
  EXPECT_EQ(cell_display(QStringLiteral("p_value"), QStringLiteral("4.40621e-15")),
            QStringLiteral("4.41e-15"));
  EXPECT_EQ(cell_display(QStringLiteral("p_value"), QStringLiteral("1")), QStringLiteral("1"));
  EXPECT_EQ(cell_display(QStringLiteral("verdict"), QStringLiteral("inconclusive")),
            QStringLiteral("inconclusive"));
  EXPECT_EQ(cell_display(QStringLiteral("statistic"), QStringLiteral("NA")), QStringLiteral("NA"));
  // A seed is an unsigned 64-bit identifier, shown digit for digit (a run key's seed).
  EXPECT_EQ(cell_display(QStringLiteral("seed"), QStringLiteral("15188601089249487517")),
            QStringLiteral("15188601089249487517"));
  EXPECT_EQ(column_label(QStringLiteral("efficiency_prey_per_duty_h")),
            QStringLiteral("efficiency (prey per duty h)"));
  EXPECT_EQ(column_label(QStringLiteral("colony_duty_time_s")),
            QStringLiteral("colony duty time (s)"));
  EXPECT_EQ(column_label(QStringLiteral("wasserstein1_s")), QStringLiteral("Wasserstein-1 (s)"));
  EXPECT_EQ(column_label(QStringLiteral("real_runs")), QStringLiteral("lab runs"));
}

TEST(ResultTable, SortingUsesTheExactValuesAndTheMetricFilterKeepsItsRows) {
  core::Table table({"metric", "scope", "p_value"});
  table.add({core::Cell::of("efficiency"), core::Cell::of("all"), core::Cell::of(0.5)});
  table.add({core::Cell::of("captured_prey"), core::Cell::of("all"), core::Cell::of(1e-05)});
  table.add({core::Cell::of("efficiency"), core::Cell::of("4x0.01"), core::Cell::of(10.0)});
  table.add({core::Cell::of("efficiency"), core::Cell::of("4x0.005"), core::Cell::of(9.0)});
  QStandardItemModel* model = table_model(table, nullptr);
  ResultTableProxy proxy;
  proxy.setSourceModel(model);
  proxy.sort(2, Qt::AscendingOrder);
  ASSERT_EQ(proxy.rowCount(), 4);
  // Numerically 1e-05 < 0.5 < 9 < 10 (as text "10" would sort before "9").
  EXPECT_EQ(proxy.index(0, 2).data().toString(), QStringLiteral("1.00e-05"));
  EXPECT_EQ(proxy.index(2, 2).data().toString(), QStringLiteral("9"));
  EXPECT_EQ(proxy.index(3, 2).data().toString(), QStringLiteral("10"));
  EXPECT_EQ(proxy.index(0, 2).data(Qt::ToolTipRole).toString(), QStringLiteral("1e-05"));
  proxy.setMetric(QStringLiteral("efficiency"));
  EXPECT_EQ(proxy.rowCount(), 3);
  delete model;
}

TEST_F(ViewsTest, AnalysisTablesAreSortableFormattedAndFiguresNamedAsUsersKnowThem) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  compute(analysis);
  QTableView* runs = analysis->table(QStringLiteral("run_metrics"));
  ASSERT_NE(runs, nullptr);
  auto* proxy = qobject_cast<QSortFilterProxyModel*>(runs->model());
  ASSERT_NE(proxy, nullptr);
  int efficiency = -1;
  for (int c = 0; c < proxy->columnCount(); ++c) {
    if (proxy->headerData(c, Qt::Horizontal).toString() ==
        QStringLiteral("efficiency (prey per duty h)")) {
      efficiency = c;
    }
  }
  ASSERT_GE(efficiency, 0);
  runs->sortByColumn(efficiency, Qt::DescendingOrder);
  double previous = 1e300;
  for (int r = 0; r < proxy->rowCount(); ++r) {
    const QVariant exact = proxy->index(r, efficiency).data(kSortRole);
    if (exact.typeId() != QMetaType::Double)
      continue;  // NA
    EXPECT_LE(exact.toDouble(), previous);
    previous = exact.toDouble();
    // At most 3 decimals on screen.
    const QString shown = proxy->index(r, efficiency).data().toString();
    EXPECT_LE(shown.size() - shown.indexOf(QLatin1Char('.')) - 1, 3) << shown.toStdString();
  }
  // Figures are listed by what they show; the report's file stem is in the tooltip.
  QStringList names;
  for (int i = 0; i < analysis->figureList()->count(); ++i)
    names << analysis->figureList()->item(i)->text();
  EXPECT_TRUE(names.contains(QStringLiteral("Efficiency, sim"))) << names.join('|').toStdString();
  EXPECT_TRUE(names.contains(QStringLiteral("Captured prey, emulated lab")));
  EXPECT_TRUE(names.contains(QStringLiteral("Specialization, labella, every setup, sim")));
  EXPECT_TRUE(
      names.contains(QStringLiteral("Specialization, 4×0.01, strategies side by side, sim")));
  for (const QString& name : names)
    EXPECT_FALSE(name.contains(QLatin1Char('_'))) << name.toStdString();
  // The metric option keeps the other metric's box plots and table rows out of sight.
  analysis->metricBox()->setCurrentIndex(
      analysis->metricBox()->findData(QStringLiteral("efficiency")));
  int hidden = 0;
  for (int i = 0; i < analysis->figureList()->count(); ++i)
    hidden += analysis->figureList()->item(i)->isHidden() ? 1 : 0;
  EXPECT_EQ(hidden, 2);  // captured prey, sim and lab
  QTableView* friedman = analysis->table(QStringLiteral("friedman"));
  ASSERT_NE(friedman, nullptr);
  int metric_column = -1;  // found by its CSV name (the header's tooltip)
  for (int c = 0; c < friedman->model()->columnCount(); ++c) {
    if (friedman->model()->headerData(c, Qt::Horizontal, Qt::ToolTipRole).toString() ==
        QStringLiteral("metric"))
      metric_column = c;
  }
  ASSERT_GE(metric_column, 0);
  ASSERT_GT(friedman->model()->rowCount(), 0);
  for (int r = 0; r < friedman->model()->rowCount(); ++r) {
    EXPECT_EQ(friedman->model()->index(r, metric_column).data().toString(),
              QStringLiteral("efficiency"));
  }
  analysis->tables()->setCurrentWidget(runs);
  save_screenshot(window_.get(), QStringLiteral("views-analysis-tables"));
}

// --- live options and cancellation --------------------------------------------------------------

TEST_F(ViewsTest, ChangingAnOptionRecomputesInTheBackground) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  analysis->sourceBox()->setCurrentIndex(analysis->sourceBox()->findData(QStringLiteral("sim")));
  compute(analysis);
  EXPECT_EQ(analysis->report().analyses.size(), 1U);  // sim only
  const int comparison = analysis->figureIndex("specialization_sim_4x0.01");
  ASSERT_GE(comparison, 0);
  analysis->showFigure(comparison);
  QSignalSpy finished(analysis, &ResultsView::finished);
  // A new bin width: recomputed without pressing Run, the figure on screen kept.
  analysis->binWidth()->setValue(50.0);
  ASSERT_TRUE(finished.wait(60'000));
  ASSERT_EQ(finished.count(), 1);
  EXPECT_TRUE(finished.front().front().toBool());
  const auto& figure = std::get<report::HistogramFigure>(
      analysis->figures()[static_cast<std::size_t>(analysis->currentFigure())].figure);
  EXPECT_EQ(analysis->figures()[static_cast<std::size_t>(analysis->currentFigure())].name,
            "specialization_sim_4x0.01");
  EXPECT_DOUBLE_EQ(figure.axis.bin_width_s, 50.0);
  // Leaving out a setup and a strategy: only the rest is analysed.
  analysis->setupList()->item(0)->setCheckState(Qt::Unchecked);  // 4x0.005
  ASSERT_TRUE(finished.wait(60'000));
  analysis->strategyList()->item(0)->setCheckState(Qt::Unchecked);  // alliance
  ASSERT_TRUE(finished.wait(60'000));
  for (const auto& run : analysis->report().data.runs) {
    EXPECT_EQ(run.setup.key(), "4x0.01");
    EXPECT_NE(run.strategy, "alliance");
  }
  long sim_runs = 0;
  for (const auto& run : analysis->report().data.runs)
    sim_runs += run.source == core::RunSource::sim ? 1 : 0;
  EXPECT_EQ(sim_runs, 80);  // 2 strategies × 40 sim runs
  // The source option leaves the lab runs out of everything (tables, counts), not only the tests.
  EXPECT_EQ(analysis->report().data.runs.size(), 80U);
}

TEST_F(ViewsTest, CancelStopsTheComputationItself) {
  ResultsView* validation = window_->validationView();
  window_->tabs()->setCurrentWidget(validation);
  // Options that take far longer than the test allows (the CLI: 26 s for these on a 2-core
  // machine; `preylab validate --power-replicates 20000 --resamples 1000000`).
  validation->resamples()->setValue(1'000'000);
  validation->powerReplicates()->setValue(20'000);
  validation->runButton()->click();
  ASSERT_TRUE(validation->busy());
  // Shown in the toolbar once the layout has run.
  EXPECT_TRUE(wait_until([&] { return validation->progressBar()->isVisible(); }, 2'000));
  EXPECT_TRUE(validation->cancelButton()->isEnabled());
  QTest::qWait(300);
  QElapsedTimer stopping;
  stopping.start();
  validation->cancelButton()->click();
  ASSERT_TRUE(wait_until([&] { return !validation->busy(); }, 20'000));
  // The worker returned because it checked the flag, long before the computation's end.
  EXPECT_LT(stopping.elapsed(), 5'000);
  EXPECT_EQ(validation->cancelledRuns(), 1);
  EXPECT_FALSE(validation->hasResults());
  EXPECT_TRUE(validation->statusLabel()->text().startsWith(QStringLiteral("Cancelled")));
  EXPECT_TRUE(validation->runButton()->isEnabled());
}

TEST_F(ViewsTest, AnalysisProgressCountsStepsWithTheTimeLeft) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  // Enough draws that the tests take seconds (Monte Carlo for the 40- and 80-block scopes).
  analysis->resamples()->setValue(2'000'000);
  analysis->runButton()->click();
  ASSERT_TRUE(analysis->busy());
  QProgressBar* bar = analysis->progressBar();
  // Determinate once the first test is counted: "step k of n".
  ASSERT_TRUE(wait_until([&] { return bar->maximum() > 0 && bar->value() >= 2; }, 60'000));
  ASSERT_TRUE(analysis->busy()) << "finished before the progress could be seen";
  // Every test of both sources: sim has 2 setups of 3 strategies (scopes all, 4x0.005, 4x0.01),
  // the emulated lab 1 (all, 4x0.01); each scope is Friedman + 3 pairs = 4 tests, per metric:
  // (3 + 2) × 4 × 2 metrics = 40 (analysis::analysis_steps).
  EXPECT_TRUE(bar->isVisible());
  EXPECT_GT(bar->x(), analysis->cancelButton()->x());  // placed in the toolbar, after Cancel
  EXPECT_EQ(bar->maximum(), 40);
  EXPECT_EQ(bar->format(), QStringLiteral("step %v of %m"));
  EXPECT_EQ(bar->text(), QStringLiteral("step %1 of 40").arg(bar->value()));
  const QString status = analysis->statusLabel()->text();
  EXPECT_TRUE(status.startsWith(QStringLiteral("Analysing: step "))) << status.toStdString();
  EXPECT_TRUE(status.contains(QStringLiteral(" of 40"))) << status.toStdString();
  EXPECT_TRUE(status.contains(QStringLiteral(" left"))) << status.toStdString();
  save_screenshot(window_.get(), QStringLiteral("views-analysis-progress"));
  const int seen = bar->value();
  ASSERT_TRUE(wait_until([&] { return !analysis->busy() || bar->value() > seen; }, 60'000));
  analysis->cancelButton()->click();
  ASSERT_TRUE(wait_until([&] { return !analysis->busy(); }, 20'000));
}

// --- the verdict panel --------------------------------------------------------------------------

TEST_F(ViewsTest, VerdictPanelSpeaksPlainWordsWithTheEmulatedBannerFirst) {
  ResultsView* validation = window_->validationView();
  window_->tabs()->setCurrentWidget(validation);
  compute(validation);
  const QString text = validation->summaryPanel()->toPlainText().trimmed();
  EXPECT_TRUE(text.startsWith(QStringLiteral("Emulated lab data. 15 of the 15 lab runs")))
      << text.toStdString();
  const qsizetype overall = text.indexOf(QStringLiteral("Overall: "));
  const qsizetype setup = text.indexOf(QStringLiteral("Setup 4×0.01: "));
  EXPECT_GT(overall, 0);
  EXPECT_GT(setup, overall);
  // Each reason is a list item of its own, never cut off in a table cell.
  const QString html = validation->summaryPanel()->toHtml();
  int items = 0;
  for (const auto& verdict : validation->validationResult()->verdicts)
    items += static_cast<int>(verdict.reasons.size() + verdict.notes.size());
  EXPECT_EQ(html.count(QStringLiteral("<li")), items);
  validation->showFigure(validation->figureIndex("sim_vs_real_4x0.01"));
  save_screenshot(window_.get(), QStringLiteral("views-validation"));
}

// --- exports equal the CLI's --------------------------------------------------------------------

QByteArray read_all(const QString& path) {
  QFile file(path);
  return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

TEST_F(ViewsTest, ExportedFigureEqualsTheCliOutputWithTheSameOptions) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  analysis->sourceBox()->setCurrentIndex(analysis->sourceBox()->findData(QStringLiteral("sim")));
  analysis->binWidth()->setValue(25.0);
  analysis->rangeHigh()->setValue(800.0);
  analysis->seed()->setValue(7);
  compute(analysis, 2000);
  // The same options on the command line.
  const QString out = scratch_->filePath(QStringLiteral("cli-analyze"));
  QProcess cli;
  cli.start(QStringLiteral(PREYLAB_CLI),
            {QStringLiteral("analyze"), QStringLiteral("--study"), study_, QStringLiteral("--out"),
             out, QStringLiteral("--source"), QStringLiteral("sim"), QStringLiteral("--seed"),
             QStringLiteral("7"), QStringLiteral("--resamples"), QStringLiteral("2000"),
             QStringLiteral("--bin-width"), QStringLiteral("25"), QStringLiteral("--range-max"),
             QStringLiteral("800")});
  ASSERT_TRUE(cli.waitForFinished(120'000));
  ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  int compared = 0;
  for (const std::string stem :
       {"specialization_sim_4x0.01", "efficiency_sim", "specialization_sim_strategy2"}) {
    const int index = analysis->figureIndex(stem);
    ASSERT_GE(index, 0) << stem;
    // SVG, PNG and the figure's CSV (report::figure_table through core::Table, as the CLI's
    // figures/NAME.csv).
    for (const QString& extension :
         {QStringLiteral(".svg"), QStringLiteral(".png"), QStringLiteral(".csv")}) {
      const QString gui =
          scratch_->filePath(QString::fromStdString(stem) + QStringLiteral("-gui") + extension);
      ASSERT_EQ(analysis->exportFigure(index, gui), QString());
      const QByteArray cli_bytes =
          read_all(out + QStringLiteral("/figures/") + QString::fromStdString(stem) + extension);
      ASSERT_FALSE(cli_bytes.isEmpty()) << stem;
      QByteArray gui_bytes = read_all(gui);
      if (extension == QStringLiteral(".svg")) {
        // A standalone SVG export (as `preylab histogram` writes) starts with the XML
        // declaration the report's figures/*.svg leave out; from <svg on they are the same.
        ASSERT_TRUE(gui_bytes.startsWith("<?xml"));
        gui_bytes = gui_bytes.mid(gui_bytes.indexOf("<svg"));
      }
      EXPECT_EQ(gui_bytes, cli_bytes) << stem << extension.toStdString();
      ++compared;
    }
  }
  EXPECT_EQ(compared, 9);
  // The figure CSVs follow the tables' conventions: source with emulated beside it, units in
  // the column names (docs/formats.md, "Tidy tables").
  const QByteArray boxes = read_all(out + QStringLiteral("/figures/efficiency_sim.csv"));
  EXPECT_TRUE(
      boxes.startsWith("source,emulated,setup,colony_size,prey_probability_per_s,strategy,"
                       "runs,q1_efficiency_prey_per_duty_h,"))
      << boxes.left(200).toStdString();
  const QByteArray bins = read_all(out + QStringLiteral("/figures/specialization_sim_4x0.01.csv"));
  EXPECT_TRUE(
      bins.startsWith("source,emulated,setup,colony_size,prey_probability_per_s,strategy,"
                      "bin_low_s,bin_high_s,count,robots,runs\n"))
      << bins.left(200).toStdString();
  // The tables equal tables/*.csv byte for byte too.
  for (const auto& [name, table] : analysis->report().tables) {
    EXPECT_EQ(QByteArray::fromStdString(core::csv_text(table)),
              read_all(out + QStringLiteral("/tables/") + QString::fromStdString(name)))
        << name;
  }
}

// `preylab histogram` with these arguments plus --out `out`; returns the file's bytes.
QByteArray cli_histogram(const QString& study, const QStringList& arguments, const QString& out) {
  QProcess cli;
  cli.start(QStringLiteral(PREYLAB_CLI),
            QStringList{QStringLiteral("histogram"), QStringLiteral("--study"), study,
                        QStringLiteral("--out"), out} +
                arguments);
  EXPECT_TRUE(cli.waitForFinished(60'000));
  EXPECT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  return read_all(out);
}

TEST_F(ViewsTest, HistogramExportEqualsPreylabHistogramWithTheSameOptions) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  analysis->sourceBox()->setCurrentIndex(analysis->sourceBox()->findData(QStringLiteral("sim")));
  analysis->binWidth()->setValue(25.0);
  analysis->rangeHigh()->setValue(800.0);
  analysis->strategyList()->item(0)->setCheckState(Qt::Unchecked);  // alliance left out
  compute(analysis);
  const int index = analysis->figureIndex("histogram_4x0.01_sim");
  ASSERT_GE(index, 0);
  EXPECT_FALSE(
      analysis->figureList()
          ->findItems(QStringLiteral("Specialization histogram, 4×0.01, sim (for a paper)"),
                      Qt::MatchExactly)
          .isEmpty());
  const QStringList same_options{
      QStringLiteral("--setup"),    QStringLiteral("4x0.01"),      QStringLiteral("--source"),
      QStringLiteral("sim"),        QStringLiteral("--strategy"),  QStringLiteral("labella"),
      QStringLiteral("--strategy"), QStringLiteral("li"),          QStringLiteral("--bin-width"),
      QStringLiteral("25"),         QStringLiteral("--range-max"), QStringLiteral("800")};
  for (const QString& extension :
       {QStringLiteral(".svg"), QStringLiteral(".png"), QStringLiteral(".csv")}) {
    const QString gui = scratch_->filePath(QStringLiteral("histogram-gui") + extension);
    ASSERT_EQ(analysis->exportFigure(index, gui), QString());
    const QByteArray cli = cli_histogram(
        study_, same_options, scratch_->filePath(QStringLiteral("histogram-cli") + extension));
    ASSERT_FALSE(cli.isEmpty());
    EXPECT_EQ(read_all(gui), cli) << extension.toStdString();  // byte for byte
  }
  // The axis spans every strategy of the setup (alliance too), as the CLI's does.
  const auto& figure = std::get<report::HistogramFigure>(*analysis->figureAt(index));
  EXPECT_EQ(figure.panels.size(), 2U);
  EXPECT_DOUBLE_EQ(figure.axis.bin_width_s, 25.0);
  EXPECT_DOUBLE_EQ(figure.axis.high_s, 800.0);
}

TEST_F(ViewsTest, AWindowWithLowNotBelowHighIsAUsageError) {
  const QString out = scratch_->filePath(QStringLiteral("bad-window.svg"));
  QProcess cli;
  cli.start(QStringLiteral(PREYLAB_CLI),
            {QStringLiteral("histogram"), QStringLiteral("--study"), study_,
             QStringLiteral("--setup"), QStringLiteral("4x0.01"), QStringLiteral("--out"), out,
             QStringLiteral("--time-window"), QStringLiteral("300"), QStringLiteral("100")});
  ASSERT_TRUE(cli.waitForFinished(60'000));
  EXPECT_EQ(cli.exitCode(), 1);  // usage error (docs/formats.md, "Figure windows")
  EXPECT_TRUE(cli.readAllStandardError().contains("--time-window wants LOW HIGH with LOW < HIGH"));
  EXPECT_FALSE(QFile::exists(out));  // nothing written
}

TEST_F(ViewsTest, ZoomedValidationFigureExportsAsValidateDrawsIt) {
  ResultsView* validation = window_->validationView();
  window_->tabs()->setCurrentWidget(validation);
  compute(validation);  // --resamples 2000 --power-replicates 20, seed 1
  const int index = validation->figureIndex("sim_vs_real_4x0.01");
  ASSERT_GE(index, 0);
  validation->showFigure(index);
  FigureView* view = validation->figureView();
  view->setZoom(3.0, QPointF(view->width() * 0.5, view->height() * 0.5));
  ASSERT_TRUE(view->window().has_value());
  const QString gui = scratch_->filePath(QStringLiteral("sim-vs-lab-zoomed.png"));
  ASSERT_EQ(validation->exportFigure(index, gui), QString());
  const QString out = scratch_->filePath(QStringLiteral("cli-validate-zoomed"));
  QProcess cli;
  cli.start(QStringLiteral(PREYLAB_CLI),
            QStringList{QStringLiteral("validate"), QStringLiteral("--study"), study_,
                        QStringLiteral("--out"), out, QStringLiteral("--resamples"),
                        QStringLiteral("2000"), QStringLiteral("--power-replicates"),
                        QStringLiteral("20"), QStringLiteral("--quiet")} +
                view->windowOption().split(QLatin1Char(' ')));
  ASSERT_TRUE(cli.waitForFinished(120'000));
  ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  const QByteArray cli_png = read_all(out + QStringLiteral("/figures/sim_vs_real_4x0.01.png"));
  ASSERT_FALSE(cli_png.isEmpty());
  EXPECT_EQ(read_all(gui), cli_png) << view->windowOption().toStdString();
}

// --- interactive figure -------------------------------------------------------------------------

// A point in the middle of the first non-empty bar of the first panel, just above the plot's
// bottom (every bar starts there, whatever the y axis' scale).
std::optional<QPointF> point_over_first_bar(const FigureView* view) {
  const auto& figure = std::get<report::HistogramFigure>(*view->figure());
  const QString title = QString::fromStdString(figure.panels[0].title);
  for (int x = 0; x < view->width(); ++x) {
    for (int y = view->height() - 1; y >= 0; --y) {
      if (!view->valueAt(QPointF(x, y)).startsWith(title))
        continue;
      const QString bar = view->valueAt(QPointF(x, y));
      int right = x;
      while (view->valueAt(QPointF(right + 1, y)) == bar)
        ++right;
      return QPointF((x + right) / 2.0, y - 1.0);
    }
  }
  return std::nullopt;
}

TEST_F(ViewsTest, FigureZoomsItsAxisPansAndShowsValuesUnderThePointer) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  compute(analysis);
  const int index = analysis->figureIndex("specialization_sim_4x0.01");
  ASSERT_GE(index, 0);
  analysis->showFigure(index);
  FigureView* view = analysis->figureView();
  // Hover: a pixel over a bar names its bin and count.
  const std::optional<QPointF> over_bar = point_over_first_bar(view);
  ASSERT_TRUE(over_bar.has_value());
  const QString value = view->valueAt(*over_bar);
  EXPECT_TRUE(value.contains(QStringLiteral(" robots"))) << value.toStdString();
  EXPECT_TRUE(value.contains(QStringLiteral(" s, "))) << value.toStdString();
  QTest::mouseMove(view, over_bar->toPoint());
  EXPECT_EQ(view->hoverText(), value);
  EXPECT_TRUE(view->valueAt(QPointF(1, 1)).isEmpty());  // the margin shows nothing
  // The wheel zooms the time axis about the pointer: the figure is redrawn with a narrower
  // window (not magnified), and the bin under the pointer stays under it.
  QWheelEvent wheel(*over_bar, view->mapToGlobal(*over_bar), QPoint(), QPoint(0, 240), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view, &wheel);
  EXPECT_NEAR(view->zoom(), 1.5625, 0.01);  // two notches of 1.25 (edges rounded to 0.1 s)
  ASSERT_TRUE(view->window().has_value());
  const auto& full = std::get<report::HistogramFigure>(*analysis->figureAt(index));
  EXPECT_GT(view->window()->low, full.axis.low_s);
  EXPECT_LT(view->window()->high, full.axis.high_s);
  EXPECT_EQ(std::get<report::HistogramFigure>(*view->figure()).time_window, view->window());
  EXPECT_TRUE(view->windowOption().startsWith(QStringLiteral("--time-window ")));
  EXPECT_EQ(view->valueAt(*over_bar), value);
  // Dragging pans the window: the bar moves with the pointer.
  const report::AxisWindow before_drag = *view->window();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, over_bar->toPoint());
  QTest::mouseMove(view, over_bar->toPoint() + QPoint(30, 0));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, over_bar->toPoint() + QPoint(30, 0));
  EXPECT_LT(view->window()->low, before_drag.low);  // earlier times come into view
  EXPECT_EQ(view->valueAt(*over_bar + QPointF(30, 0)), value);
  save_screenshot(window_.get(), QStringLiteral("views-figure-zoomed"));
  // Live options keep the view: a new bin width redraws the same window.
  const report::AxisWindow zoomed = *view->window();
  QSignalSpy finished(analysis, &ResultsView::finished);
  analysis->binWidth()->setValue(50.0);
  ASSERT_TRUE(finished.wait(60'000));
  const auto& rebinned = std::get<report::HistogramFigure>(*view->figure());
  EXPECT_DOUBLE_EQ(rebinned.axis.bin_width_s, 50.0);
  ASSERT_TRUE(view->window().has_value());
  EXPECT_EQ(*view->window(), zoomed);
  EXPECT_EQ(rebinned.time_window, view->window());
  view->setFocus();
  QTest::keyClick(view, Qt::Key_0);
  EXPECT_DOUBLE_EQ(view->zoom(), 1.0);
  EXPECT_FALSE(view->window().has_value());
  // Box plots zoom their value axis (y); the hover readout follows the new figure.
  QTest::mouseMove(view, over_bar->toPoint());
  ASSERT_FALSE(view->hoverText().isEmpty());
  analysis->showFigure(analysis->figureIndex("efficiency_sim"));
  EXPECT_EQ(view->hoverText(), view->valueAt(*over_bar));
  QTest::keyClick(view, Qt::Key_Plus);
  ASSERT_TRUE(view->window().has_value());
  EXPECT_TRUE(view->windowOption().startsWith(QStringLiteral("--efficiency-window ")));
  const report::AxisWindow before_key = *view->window();
  QTest::keyClick(view, Qt::Key_Up);
  EXPECT_GT(view->window()->low, before_key.low);  // higher values
  save_screenshot(window_.get(), QStringLiteral("views-boxplot-zoomed"));
}

// "--time-window 150 420" → {"--time-window", "150", "420"}.
QStringList option_arguments(const QString& option) {
  return option.split(QLatin1Char(' '), Qt::SkipEmptyParts);
}

TEST_F(ViewsTest, ZoomedFigureExportsExactlyTheViewAsTheCliDrawsIt) {
  ResultsView* analysis = window_->analysisView();
  window_->tabs()->setCurrentWidget(analysis);
  analysis->sourceBox()->setCurrentIndex(analysis->sourceBox()->findData(QStringLiteral("sim")));
  analysis->binWidth()->setValue(25.0);
  analysis->seed()->setValue(7);
  compute(analysis, 2000);
  FigureView* view = analysis->figureView();
  // Zoom two figures programmatically, as the wheel does, and export them as shown.
  struct Zoomed {
    std::string stem;
    QString option;  // the CLI option the view names
    QString svg, png;
  };
  std::vector<Zoomed> zoomed;
  for (const std::string stem : {"specialization_sim_4x0.01", "efficiency_sim"}) {
    analysis->showFigure(analysis->figureIndex(stem));
    view->setZoom(2.5, QPointF(view->width() * 0.4, view->height() * 0.45));
    ASSERT_TRUE(view->window().has_value()) << stem;
    Zoomed z{stem, view->windowOption(), {}, {}};
    z.svg = scratch_->filePath(QString::fromStdString(stem) + QStringLiteral("-zoomed.svg"));
    z.png = scratch_->filePath(QString::fromStdString(stem) + QStringLiteral("-zoomed.png"));
    ASSERT_EQ(analysis->exportFigure(analysis->currentFigure(), z.svg), QString());
    ASSERT_EQ(analysis->exportFigure(analysis->currentFigure(), z.png), QString());
    zoomed.push_back(z);
  }
  // The same options on the command line, with the views' windows as options.
  QStringList arguments{
      QStringLiteral("analyze"),     QStringLiteral("--study"),     study_,
      QStringLiteral("--source"),    QStringLiteral("sim"),         QStringLiteral("--seed"),
      QStringLiteral("7"),           QStringLiteral("--resamples"), QStringLiteral("2000"),
      QStringLiteral("--bin-width"), QStringLiteral("25"),          QStringLiteral("--quiet")};
  for (const Zoomed& z : zoomed)
    arguments += option_arguments(z.option);
  const QString windowed = scratch_->filePath(QStringLiteral("cli-zoomed"));
  const QString whole = scratch_->filePath(QStringLiteral("cli-whole"));
  for (const QString& out : {windowed, whole}) {
    QStringList with_out = out == windowed ? arguments : arguments.mid(0, 12);
    with_out << QStringLiteral("--out") << out;
    QProcess cli;
    cli.start(QStringLiteral(PREYLAB_CLI), with_out);
    ASSERT_TRUE(cli.waitForFinished(120'000));
    ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  }
  for (const Zoomed& z : zoomed) {
    const QString stem = QString::fromStdString(z.stem);
    QByteArray gui_svg = read_all(z.svg);
    gui_svg = gui_svg.mid(gui_svg.indexOf("<svg"));  // the report's SVGs omit the declaration
    const QByteArray cli_svg = read_all(windowed + QStringLiteral("/figures/") + stem + ".svg");
    const QByteArray cli_png = read_all(windowed + QStringLiteral("/figures/") + stem + ".png");
    ASSERT_FALSE(cli_svg.isEmpty());
    EXPECT_EQ(gui_svg, cli_svg) << z.stem << " " << z.option.toStdString();
    EXPECT_EQ(read_all(z.png), cli_png) << z.stem << " " << z.option.toStdString();
    // An export that ignored the zoom would be the whole figure: it is not.
    EXPECT_NE(read_all(z.png), read_all(whole + QStringLiteral("/figures/") + stem + ".png"))
        << z.stem;
    EXPECT_NE(gui_svg, read_all(whole + QStringLiteral("/figures/") + stem + ".svg")) << z.stem;
  }
  // The figure for a paper: `preylab histogram --time-window` draws the zoomed view.
  const int paper = analysis->figureIndex("histogram_4x0.01_sim");
  ASSERT_GE(paper, 0);
  analysis->showFigure(paper);
  view->setWindow(report::AxisWindow{150, 420});
  ASSERT_EQ(view->windowOption(), QStringLiteral("--time-window 150 420"));
  const QStringList same_options{QStringLiteral("--setup"),     QStringLiteral("4x0.01"),
                                 QStringLiteral("--source"),    QStringLiteral("sim"),
                                 QStringLiteral("--bin-width"), QStringLiteral("25")};
  for (const QString& extension : {QStringLiteral(".svg"), QStringLiteral(".png")}) {
    const QString gui = scratch_->filePath(QStringLiteral("paper-zoomed-gui") + extension);
    ASSERT_EQ(analysis->exportFigure(paper, gui), QString());
    const QByteArray cli =
        cli_histogram(study_, same_options + option_arguments(view->windowOption()),
                      scratch_->filePath(QStringLiteral("paper-zoomed-cli") + extension));
    EXPECT_EQ(read_all(gui), cli) << extension.toStdString();
    const QByteArray cli_whole = cli_histogram(
        study_, same_options, scratch_->filePath(QStringLiteral("paper-whole-cli") + extension));
    EXPECT_NE(read_all(gui), cli_whole) << extension.toStdString();
  }
}

// --- browser ------------------------------------------------------------------------------------

TEST_F(ViewsTest, BrowserRunPanelAlwaysFollowsTheSelection) {
  StudyBrowser* browser = window_->browser();
  // Opening a study shows its first run, never "No study open".
  EXPECT_FALSE(browser->shownRun().isEmpty());
  EXPECT_FALSE(browser->runSummaryLabel()->text().contains(QStringLiteral("No study open")));
  // A matrix cell: the run panel shows a run of that cell (labella, lab, 4x0.01).
  browser->matrixTable()->setCurrentCell(1, 3);
  emit browser->matrixTable()->cellClicked(1, 3);
  ASSERT_EQ(browser->runTable()->rowCount(), 5);
  const QString shown = browser->shownRun();
  EXPECT_TRUE(shown.startsWith(QStringLiteral("real:4x0.01:labella"))) << shown.toStdString();
  EXPECT_TRUE(browser->runSummaryLabel()->text().contains(shown.toHtmlEscaped()));
  // Keyboard: Down in the run list shows the next run; Left in the matrix goes to the sim cell.
  browser->runTable()->setFocus();
  QTest::keyClick(browser->runTable(), Qt::Key_Down);
  EXPECT_NE(browser->shownRun(), shown);
  EXPECT_TRUE(browser->shownRun().startsWith(QStringLiteral("real:4x0.01:labella")));
  browser->matrixTable()->setFocus();
  QTest::keyClick(browser->matrixTable(), Qt::Key_Left);
  EXPECT_EQ(browser->sourceFilter()->currentText(), QStringLiteral("sim"));
  EXPECT_EQ(browser->runTable()->rowCount(), 40);
  EXPECT_TRUE(browser->shownRun().startsWith(QStringLiteral("sim:4x0.01:labella")))
      << browser->shownRun().toStdString();
  // Filters: emulated only, discarded only, with warnings.
  browser->sourceFilter()->setCurrentIndex(0);
  browser->setupFilter()->setCurrentIndex(0);
  browser->strategyFilter()->setCurrentIndex(0);
  browser->emulatedFilter()->setCurrentIndex(1);
  EXPECT_EQ(browser->runTable()->rowCount(), 15);
  for (int r = 0; r < browser->runTable()->rowCount(); ++r)
    EXPECT_TRUE(browser->runTable()->item(r, 0)->text().contains(QStringLiteral("emulated")));
  browser->emulatedFilter()->setCurrentIndex(2);
  EXPECT_EQ(browser->runTable()->rowCount(), 240);
  browser->emulatedFilter()->setCurrentIndex(0);
  browser->statusFilter()->setCurrentIndex(2);  // the sample study has no discarded run
  EXPECT_EQ(browser->runTable()->rowCount(), 0);
  EXPECT_EQ(browser->runSummaryLabel()->text(), QStringLiteral("No run matches the filters"));
  EXPECT_TRUE(browser->shownRun().isEmpty());
  browser->statusFilter()->setCurrentIndex(0);
  browser->warningsFilter()->setChecked(true);  // nor runs with warnings
  EXPECT_EQ(browser->runTable()->rowCount(), 0);
  browser->warningsFilter()->setChecked(false);
  EXPECT_EQ(browser->runTable()->rowCount(), 255);
}

TEST_F(ViewsTest, ColumnChooserShowsAndHidesColumnsAndRemembersThem) {
  StudyBrowser* browser = window_->browser();
  QAction* run_id = nullptr;
  for (QAction* action : browser->columnMenu()->actions()) {
    if (action->text() == QStringLiteral("Run id"))
      run_id = action;
  }
  ASSERT_NE(run_id, nullptr);
  EXPECT_FALSE(run_id->isChecked());
  EXPECT_TRUE(browser->runTable()->isColumnHidden(8));
  run_id->setChecked(true);
  EXPECT_FALSE(browser->runTable()->isColumnHidden(8));
  EXPECT_EQ(browser->runTable()->item(0, 8)->text(),
            browser->runTable()->item(0, 0)->data(Qt::UserRole + 1).toString());
  // A new window (the next start) shows the same columns.
  MainWindow second;
  EXPECT_FALSE(second.browser()->runTable()->isColumnHidden(8));
}

// Selects the study's first lab run in the Browser; its Run dock's timeline, or null.
RunTimelineWidget* show_first_lab_run(MainWindow& window) {
  const auto runs = window.store()->list_runs(core::RunFilter{core::RunSource::real, {}, {}, true});
  if (runs.empty() || !window.browser()->selectRun(QString::fromStdString(runs.front().id)))
    return nullptr;
  return window.browser()->timeline();
}

TEST_F(ViewsTest, TimelineCursorTogglesAndZoom) {
  StudyBrowser* browser = window_->browser();
  RunTimelineWidget* timeline = show_first_lab_run(*window_);
  ASSERT_NE(timeline, nullptr);
  ASSERT_EQ(timeline->timelines().size(), 4U);
  const core::Millis end = timeline->viewEnd();
  ASSERT_TRUE(timeline->isVisible()) << timeline->width() << "x" << timeline->height();
  // The cursor reads every robot's state and parameter at one time, in both plots.
  const QPointF at(timeline->xAtTime(end / 2), 40);
  QMouseEvent move(QEvent::MouseMove, at, timeline->mapToGlobal(at), Qt::NoButton, Qt::NoButton,
                   Qt::NoModifier);
  QApplication::sendEvent(timeline, &move);
  ASSERT_TRUE(timeline->cursorTime().has_value());
  EXPECT_NEAR(static_cast<double>(*timeline->cursorTime()), static_cast<double>(end) / 2.0,
              static_cast<double>(end) / 100.0);
  QString text = timeline->cursorText();
  for (const RobotTimeline& robot : timeline->timelines())
    EXPECT_TRUE(text.contains(QStringLiteral("robot %1: ").arg(robot.robot))) << text.toStdString();
  EXPECT_TRUE(browser->findChild<QLabel*>(QStringLiteral("cursorReadout"))->text() == text);
  // Hovering robot 1's strip at the cursor names the interval painted there: the readout's state.
  timeline->repaint();  // the marks are those of the last paint
  const QString robot1 = QStringLiteral("robot %1: ").arg(timeline->timelines()[0].robot);
  const QString state =
      text.section(robot1, 1).section(QLatin1Char(','), 0, 0).section(QLatin1Char(';'), 0, 0);
  const QString hovered = timeline->markAt(QPointF(at.x(), timeline->stripRect(0).center().y()));
  EXPECT_TRUE(hovered.startsWith(robot1 + state + QLatin1Char(' ')))
      << hovered.toStdString() << " / " << text.toStdString();
  EXPECT_TRUE(timeline->markAt(QPointF(at.x(), 1.0)).isEmpty());  // above the strips: none
  // Robot 1 hidden by a click on its key entry: left out of the readout; a second click shows it.
  timeline->repaint();  // the key's places are those of the last paint
  const QRectF key = timeline->keyRect(0);
  ASSERT_FALSE(key.isEmpty());
  QTest::mouseClick(timeline, Qt::LeftButton, Qt::NoModifier, key.center().toPoint());
  EXPECT_FALSE(timeline->robotVisible(0));
  EXPECT_TRUE(timeline->robotVisible(1));
  QTest::mouseClick(timeline, Qt::LeftButton, Qt::NoModifier, key.center().toPoint());
  EXPECT_TRUE(timeline->robotVisible(0));
  timeline->setRobotVisible(0, false);
  EXPECT_FALSE(timeline->cursorText().contains(
      QStringLiteral("robot %1: ").arg(timeline->timelines()[0].robot)));
  timeline->setRobotVisible(0, true);
  // The arrow keys move the cursor; +/- zoom about it; 0 shows the whole run again.
  timeline->setFocus();
  const core::Millis before = *timeline->cursorTime();
  QTest::keyClick(timeline, Qt::Key_Right);
  EXPECT_GT(*timeline->cursorTime(), before);
  QTest::keyClick(timeline, Qt::Key_Plus);
  EXPECT_LT(timeline->viewEnd() - timeline->viewBegin(), end);
  EXPECT_LE(timeline->viewBegin(), *timeline->cursorTime());
  EXPECT_GE(timeline->viewEnd(), *timeline->cursorTime());
  save_screenshot(window_.get(), QStringLiteral("views-browser-timeline"));
  QTest::keyClick(timeline, Qt::Key_0);
  EXPECT_EQ(timeline->viewBegin(), 0);
  EXPECT_EQ(timeline->viewEnd(), end);
}

TEST_F(ViewsTest, ZoomedTimelineWithAHiddenRobotExportsAsTheCliDrawsIt) {
  RunTimelineWidget* timeline = show_first_lab_run(*window_);
  ASSERT_NE(timeline, nullptr);
  ASSERT_GE(timeline->timelines().size(), 2U);
  const QString whole_png = scratch_->filePath(QStringLiteral("timeline-whole.png"));
  ASSERT_EQ(timeline->exportTo(whole_png), QString());
  // Zoomed about a third of the run (as +/- do) and robot 2 of the key hidden.
  timeline->zoomTime(3.0, timeline->viewEnd() / 3);
  ASSERT_TRUE(timeline->figure().time_window.has_value());
  timeline->setRobotVisible(1, false);
  const report::AxisWindow window = *timeline->figure().time_window;
  QStringList shown;
  for (std::size_t i = 0; i < timeline->timelines().size(); ++i) {
    if (timeline->robotVisible(i))
      shown << QString::number(timeline->timelines()[i].robot);
  }
  std::map<QString, QString> gui_files;
  for (const char* extension : {"png", "csv"}) {
    const QString path = scratch_->filePath(QStringLiteral("timeline-zoomed.") + extension);
    ASSERT_EQ(timeline->exportTo(path), QString()) << extension;
    gui_files[extension] = path;
  }
  // The SVG as a researcher exports it: File › Export Figure… with the Browser on screen.
  window_->tabs()->setCurrentWidget(window_->browser());
  gui_files["svg"] = scratch_->filePath(QStringLiteral("timeline-zoomed.svg"));
  answer_next_file_dialog(gui_files["svg"]);
  auto* export_action = window_->findChild<QAction*>(QStringLiteral("exportFigureAction"));
  ASSERT_NE(export_action, nullptr);
  export_action->trigger();
  ASSERT_TRUE(QFile::exists(gui_files["svg"]));
  // The same view on the command line: --time-window (s, all digits) and --robot.
  for (const auto& [extension, gui_path] : gui_files) {
    const QString cli_path = scratch_->filePath(QStringLiteral("timeline-cli.") + extension);
    QProcess cli;
    cli.start(QStringLiteral(PREYLAB_CLI),
              {QStringLiteral("timeline"), QStringLiteral("--study"), study_,
               QString::fromStdString(timeline->figure().run_id), QStringLiteral("--time-window"),
               QString::number(window.low, 'g', 17), QString::number(window.high, 'g', 17),
               QStringLiteral("--robot"), shown.join(QLatin1Char(',')), QStringLiteral("--out"),
               cli_path, QStringLiteral("--quiet")});
    ASSERT_TRUE(cli.waitForFinished(60'000));
    ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
    ASSERT_FALSE(read_all(cli_path).isEmpty()) << extension.toStdString();
    EXPECT_EQ(read_all(gui_path), read_all(cli_path)) << extension.toStdString();
  }
  // An export that ignored the zoom or the hidden robot would be the whole figure: it is not.
  EXPECT_NE(read_all(gui_files["png"]), read_all(whole_png));
  // The table lists the shown robots only (robot, record, ..., start_s, end_s).
  const QString csv = QString::fromUtf8(read_all(gui_files["csv"]));
  const QString hidden = QString::number(timeline->timelines()[1].robot);
  EXPECT_FALSE(csv.contains(QStringLiteral(",") + hidden + QStringLiteral(",state,")));
  EXPECT_TRUE(csv.contains(QStringLiteral(",") + shown.front() + QStringLiteral(",state,")));
}

// --- desktop conventions ------------------------------------------------------------------------

TEST_F(ViewsTest, DockLayoutIsSavedAndRestored) {
  QDockWidget* run_dock = window_->browser()->runDock();
  EXPECT_TRUE(run_dock->isVisible());
  EXPECT_FALSE(window_->validationView()->resultsDock()->isFloating());
  run_dock->hide();
  window_->validationView()->resultsDock()->setFloating(true);
  window_->close();  // saves the layout
  MainWindow next;
  next.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&next));
  EXPECT_TRUE(next.browser()->runDock()->isHidden());  // hidden by the restored state
  EXPECT_TRUE(next.validationView()->resultsDock()->isFloating());
}

TEST_F(ViewsTest, PreferencesSetTheDefaultsAndThePngExport) {
  Preferences preferences;
  preferences.seed = 42;
  preferences.resamples = 5000;
  preferences.png_scale = 3;
  preferences.png_dpi = 300;
  preferences.save();
  window_->applyPreferences();
  EXPECT_EQ(window_->analysisView()->seed()->value(), 42);
  EXPECT_EQ(window_->validationView()->resamples()->value(), 5000);
  ResultsView* analysis = window_->analysisView();
  compute(analysis);
  const int index = analysis->figureIndex("efficiency_sim");
  const QString png = scratch_->filePath(QStringLiteral("pref.png"));
  ASSERT_EQ(analysis->exportFigure(index, png), QString());
  const QImage image(png);
  const auto [w, h] =
      report::figure_size(analysis->figures()[static_cast<std::size_t>(index)].figure);
  EXPECT_EQ(image.size(), QSize(w * 3, h * 3));
  EXPECT_NEAR(image.dotsPerMeterX() * 0.0254, 300.0, 0.5);
  QSettings().clear();
}

TEST_F(ViewsTest, HelpMenuOpensTheDocuments) {
  QList<QUrl> opened;
  window_->setUrlOpener([&](const QUrl& url) {
    opened << url;
    return true;
  });
  int documents = 0;
  for (QAction* action : window_->helpMenu()->actions()) {
    const QString name = action->data().toString();
    if (name.isEmpty())
      continue;
    ++documents;
    EXPECT_FALSE(MainWindow::documentPath(name).isEmpty()) << name.toStdString();
    action->trigger();
  }
  EXPECT_GE(documents, 4);
  ASSERT_EQ(opened.size(), documents);
  EXPECT_TRUE(opened.front().toLocalFile().endsWith(QStringLiteral("docs/gui.md")));
  EXPECT_TRUE(QFile::exists(opened.front().toLocalFile()));
}

}  // namespace
}  // namespace preylab::gui
