#include "app/gui/results_view.hpp"

#include "app/gui/widget_helpers.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "app/gui/figure_export.hpp"
#include "app/gui/figure_view.hpp"

namespace preylab::gui {

namespace v = analysis;

namespace {

// Rows of an RFC 4180 CSV text (the tidy tables of analysis/results.hpp), to show them
// as they are exported.
std::vector<QStringList> parse_csv(const std::string& text) {
  std::vector<QStringList> rows;
  QStringList row;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row << q(cell);
      cell.clear();
    } else if (c == '\n') {
      row << q(cell);
      cell.clear();
      rows.push_back(row);
      row.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  if (!cell.empty() || !row.isEmpty()) {
    row << q(cell);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

ResultsView::ResultsView(Kind kind, QWidget* parent) : QWidget(parent), kind_(kind) {
  const bool validating = kind == Kind::validation;
  run_button_ = new QPushButton(validating ? tr("&Validate the simulator") : tr("&Run analysis"));
  run_button_->setObjectName(QStringLiteral("runButton"));
  cancel_button_ = new QPushButton(tr("Ca&ncel"));
  cancel_button_->setEnabled(false);
  export_figure_button_ = new QPushButton(tr("E&xport figure…"));
  export_figure_button_->setObjectName(QStringLiteral("exportFigureButton"));
  export_report_button_ = new QPushButton(tr("Export HTML re&port…"));
  seed_ = new QSpinBox;
  seed_->setRange(0, 2'000'000'000);
  seed_->setValue(1);  // the CLI's default --seed
  resamples_ = new QSpinBox;
  resamples_->setRange(100, 100'000'000);
  resamples_->setSingleStep(10'000);
  resamples_->setValue(100'000);  // the CLI's default --resamples
  power_replicates_ = new QSpinBox;
  power_replicates_->setRange(10, 100'000);
  power_replicates_->setValue(200);  // the CLI's default --power-replicates
  progress_ = new QProgressBar;
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setTextVisible(false);
  progress_->setMaximumWidth(160);
  progress_->setVisible(false);  // shown while a computation runs
  status_ = new QLabel(validating ? tr("Validation compares the real runs with the sim runs of "
                                       "the same instances.")
                                  : tr("Analysis runs Friedman and pairwise permutation tests "
                                       "with Holm on the study's blocks."));
  status_->setObjectName(QStringLiteral("resultsStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse | Qt::TextSelectableByKeyboard);

  auto* controls = new QHBoxLayout;
  auto add_labelled = [controls](const QString& text, QWidget* field) {
    auto* label = new QLabel(text);
    label->setBuddy(field);
    controls->addWidget(label);
    controls->addWidget(field);
  };
  controls->addWidget(run_button_);
  controls->addWidget(cancel_button_);
  controls->addWidget(progress_);
  add_labelled(tr("&Seed:"), seed_);
  add_labelled(tr("Resa&mples:"), resamples_);
  if (validating) {
    add_labelled(tr("Po&wer replicates:"), power_replicates_);
  } else {
    power_replicates_->hide();
  }
  controls->addStretch();
  controls->addWidget(export_figure_button_);
  controls->addWidget(export_report_button_);

  figure_list_ = new QListWidget;
  figure_list_->setObjectName(QStringLiteral("figureList"));
  figure_list_->setAccessibleName(tr("Figures"));
  figure_view_ = new FigureView;
  figure_view_->setObjectName(QStringLiteral("figureView"));
  tables_ = new QTabWidget;
  tables_->setObjectName(QStringLiteral("resultTables"));
  tables_->setDocumentMode(true);

  auto* figure_split = new QSplitter(Qt::Horizontal);
  figure_split->addWidget(figure_list_);
  figure_split->addWidget(figure_view_);
  figure_split->setStretchFactor(0, 1);
  figure_split->setStretchFactor(1, 4);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(figure_split);
  split->addWidget(tables_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  // Initial shares at 1280×800: figure list narrow, figure large, tables a third of the height.
  figure_split->setSizes({260, 1000});
  split->setSizes({460, 230});

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(controls);
  layout->addWidget(status_);
  layout->addWidget(split, 1);

  poll_ = new QTimer(this);
  poll_->setInterval(50);
  connect(poll_, &QTimer::timeout, this, [this] {
    if (future_.isFinished()) {
      finish();
      return;
    }
    if (job_ && job_->total > 0) {  // validation reports its progress; analysis stays busy
      progress_->setRange(0, job_->total);
      progress_->setValue(job_->done);
    }
  });
  connect(run_button_, &QPushButton::clicked, this, &ResultsView::run);
  connect(cancel_button_, &QPushButton::clicked, this, &ResultsView::cancel);
  connect(export_figure_button_, &QPushButton::clicked, this,
          &ResultsView::exportCurrentFigureInteractive);
  connect(export_report_button_, &QPushButton::clicked, this,
          &ResultsView::exportReportInteractive);
  connect(figure_list_, &QListWidget::currentRowChanged, this, &ResultsView::showFigure);
  export_figure_button_->setEnabled(false);
  export_report_button_->setEnabled(false);
  run_button_->setEnabled(false);
}

ResultsView::~ResultsView() {
  cancel();
  future_.waitForFinished();
}

void ResultsView::setStore(const core::StudyStore* store) {
  cancel();
  future_.waitForFinished();
  job_.reset();
  poll_->stop();
  store_ = store;
  report_ = report::Report{};
  has_report_ = false;
  figure_list_->clear();
  figure_view_->clear();
  tables_->clear();
  progress_->setRange(0, 1);
  progress_->setValue(0);
  cancel_button_->setEnabled(false);
  run_button_->setEnabled(store_ != nullptr);
  export_figure_button_->setEnabled(false);
  export_report_button_->setEnabled(false);
}

bool ResultsView::busy() const {
  return job_ != nullptr;
}

void ResultsView::cancel() {
  if (job_)
    job_->cancelled = true;
}

void ResultsView::run() {
  if (store_ == nullptr || busy())
    return;
  auto job = std::make_shared<Job>();
  // The store is read here, on the UI thread (it is not shared across threads); the tests run
  // on the worker.
  job->data = v::gather(store_->load_runs(), store_->load_instances());
  job->content_hash = store_->content_hash();
  job->analysis_options.seed = static_cast<std::uint64_t>(seed_->value());
  job->analysis_options.resamples = resamples_->value();
  job->validation_options.analysis = job->analysis_options;
  job->validation_options.power_replicates = power_replicates_->value();
  if (job->data.runs.empty()) {
    status_->setText(tr("The study holds no valid run to analyse."));
    return;
  }
  if (kind_ == Kind::validation && v::setups_of(job->data, core::RunSource::real).empty()) {
    status_->setText(tr("The study holds no valid real run: import a lab session first."));
    return;
  }
  job_ = job;
  const Kind kind = kind_;
  Job* raw = job.get();  // outlives the computation: finish() runs after it
  job->validation_options.progress = [raw](int done, int total) {
    raw->done = done;
    raw->total = total;
  };
  future_ = QtConcurrent::run([job, kind] {
    try {
      job->report = kind == Kind::analysis
                        ? report::build_analysis_report(std::move(job->data), job->content_hash,
                                                        job->analysis_options, "both",
                                                        job->validation_options.histogram)
                        : report::build_validation_report(std::move(job->data), job->content_hash,
                                                          job->validation_options);
    } catch (const std::exception& e) {
      job->error = e.what();
    }
  });
  run_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  progress_->setRange(0, 0);  // the tests report no progress: a busy indicator
  progress_->setVisible(true);
  status_->setText(kind_ == Kind::validation ? tr("Validating…") : tr("Analysing…"));
  poll_->start();
}

void ResultsView::finish() {
  poll_->stop();
  progress_->setRange(0, 1);
  progress_->setValue(1);
  progress_->setVisible(false);
  cancel_button_->setEnabled(false);
  run_button_->setEnabled(store_ != nullptr);
  std::shared_ptr<Job> job = std::move(job_);
  job_.reset();
  if (job->cancelled) {
    status_->setText(tr("Cancelled; the previous results (if any) are still shown."));
    emit finished(false);
    return;
  }
  if (!job->error.empty()) {
    status_->setText(tr("Failed: %1").arg(q(job->error)));
    emit finished(false);
    return;
  }
  report_ = std::move(*job->report);
  has_report_ = true;

  figure_list_->clear();
  for (const report::ReportFigure& figure : report_.figures) {
    auto* item = new QListWidgetItem(q(figure.name), figure_list_);
    item->setToolTip(q(figure.caption));
  }
  fillTables();
  QString text;
  if (kind_ == Kind::validation) {
    for (const v::ScopeVerdict& verdict : report_.validation->verdicts) {
      text += QStringLiteral("<b>%1</b>: %2<br>")
                  .arg(q(verdict.scope).toHtmlEscaped(), q(verdict.verdict_text).toHtmlEscaped());
    }
    if (report_.validation->unmatched_real_runs > 0) {
      text += tr("%1 lab run(s) have no sim run on their instance.")
                  .arg(report_.validation->unmatched_real_runs);
    }
  } else {
    for (const auto& result : report_.analyses) {
      for (const v::FriedmanRow& row : result.friedman) {
        if (row.scope != "all")
          continue;
        text += tr("%1 %2: Friedman X² = %3, df = %4, p = %5, %6 blocks<br>")
                    .arg(q(report::source_label(row.source, report_.data)),
                         q(v::metric_name(row.metric)))
                    .arg(row.statistic, 0, 'g', 6)
                    .arg(row.df)
                    .arg(row.p_value, 0, 'g', 4)
                    .arg(row.n_blocks);
      }
    }
  }
  int emulated = 0;
  for (const v::RunRecord& run : report_.data.runs)
    emulated += run.emulated ? 1 : 0;
  if (emulated > 0) {
    text += tr("%1 of the lab runs are <b>emulated</b> (simulator stand-ins, not robots).")
                .arg(emulated);
  }
  status_->setText(text);
  export_figure_button_->setEnabled(!report_.figures.empty());
  export_report_button_->setEnabled(true);
  if (!report_.figures.empty())
    figure_list_->setCurrentRow(0);
  emit finished(true);
}

void ResultsView::fillTables() {
  tables_->clear();
  for (const auto& [name, csv] : report_.tables) {
    const std::vector<QStringList> rows = parse_csv(csv);
    if (rows.empty())
      continue;
    auto* table =
        new QTableWidget(static_cast<int>(rows.size()) - 1, static_cast<int>(rows.front().size()));
    table->setObjectName(q(name));
    table->setHorizontalHeaderLabels(rows.front());
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table->verticalHeader()->setVisible(false);
    for (std::size_t r = 1; r < rows.size(); ++r) {
      for (int c = 0; c < rows[r].size() && c < table->columnCount(); ++c) {
        table->setItem(static_cast<int>(r) - 1, c, new QTableWidgetItem(rows[r][c]));
      }
    }
    table->resizeColumnsToContents();
    QString title = q(name);
    title.chop(4);  // ".csv"
    tables_->addTab(table, title);
  }
}

int ResultsView::currentFigure() const {
  return figure_list_->currentRow();
}

void ResultsView::showFigure(int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= report_.figures.size()) {
    figure_view_->clear();
    return;
  }
  figure_view_->setFigure(report_.figures[static_cast<std::size_t>(index)].figure);
  if (figure_list_->currentRow() != index)
    figure_list_->setCurrentRow(index);
}

QString ResultsView::exportFigure(int index, const QString& path) const {
  if (index < 0 || static_cast<std::size_t>(index) >= report_.figures.size()) {
    return tr("no figure to export");
  }
  return export_figure(report_.figures[static_cast<std::size_t>(index)].figure, path,
                       export_format_for(path));
}

QString ResultsView::exportReport(const QString& dir, bool pdf) const {
  if (!hasResults())
    return tr("nothing to export yet");
  return q(report::write_report(dir.toStdString(), report_, pdf));
}

void ResultsView::exportCurrentFigureInteractive() {
  const int index = currentFigure();
  if (index < 0)
    return;
  QString selected_filter;
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export figure"), q(report_.figures[static_cast<std::size_t>(index)].name) + ".svg",
      tr("SVG (*.svg);;PNG (*.png);;PDF (*.pdf);;CSV data (*.csv)"), &selected_filter);
  if (path.isEmpty())
    return;
  const QString error = exportFigure(index, path);
  if (!error.isEmpty())
    QMessageBox::warning(this, tr("Export figure"), error);
}

void ResultsView::exportReportInteractive() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Export HTML report to folder"));
  if (dir.isEmpty())
    return;
  const QString error = exportReport(dir, false);
  if (!error.isEmpty()) {
    QMessageBox::warning(this, tr("Export report"), error);
  } else {
    status_->setText(status_->text() + tr("<br>Report written to %1/index.html")
                                           .arg(QFileInfo(dir).absoluteFilePath().toHtmlEscaped()));
  }
}

}  // namespace preylab::gui
