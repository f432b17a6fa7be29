#include "app/gui/study_browser.hpp"

#include "app/gui/widget_helpers.hpp"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QSettings>
#include <QSplitter>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

#include "app/gui/run_timeline_widget.hpp"
#include "core/metrics.hpp"

namespace preylab::gui {

namespace {
constexpr int kRunIdRole = Qt::UserRole + 1;

QString format_number(double value, int decimals) {
  return std::isfinite(value) ? QString::number(value, 'f', decimals) : QStringLiteral("NA");
}
}  // namespace

StudyBrowser::StudyBrowser(QWidget* parent) : QMainWindow(parent) {
  setWindowFlags(Qt::Widget);  // a page of the main window's tabs, not a window
  // Left column: matrix above the filtered run list.
  QGroupBox* matrix_box = buildMatrixBox();
  auto* runs_box = new QGroupBox(tr("Runs"));
  QGridLayout* filters = buildFilters();
  buildRunTable();
  auto* runs_layout = new QVBoxLayout(runs_box);
  runs_layout->addLayout(filters);
  runs_layout->addWidget(run_table_);

  auto* left = new QSplitter(Qt::Vertical);
  left->addWidget(matrix_box);
  left->addWidget(runs_box);
  left->setStretchFactor(0, 1);
  left->setStretchFactor(1, 2);

  // Right column: the selected run.
  QWidget* run_box = buildRunPanel();
  setCentralWidget(left);
  run_dock_ = new QDockWidget(tr("Run"), this);
  run_dock_->setObjectName(QStringLiteral("runDock"));
  run_dock_->setWidget(run_box);
  addDockWidget(Qt::RightDockWidgetArea, run_dock_);

  setTabOrder(matrix_table_, source_filter_);
  setTabOrder(source_filter_, setup_filter_);
  setTabOrder(setup_filter_, strategy_filter_);
  setTabOrder(strategy_filter_, emulated_filter_);
  setTabOrder(emulated_filter_, status_filter_);
  setTabOrder(status_filter_, warnings_only_);
  setTabOrder(warnings_only_, columns_button_);
  setTabOrder(columns_button_, run_table_);

  connectFilters();
}

QGroupBox* StudyBrowser::buildMatrixBox() {
  auto* matrix_box = new QGroupBox(tr("Runs per setup × strategy × source"));
  matrix_table_ = new QTableWidget;
  matrix_table_->setObjectName(QStringLiteral("matrixTable"));
  matrix_table_->setAccessibleName(tr("Run counts per setup, strategy and source"));
  matrix_table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  matrix_table_->setSelectionMode(QAbstractItemView::SingleSelection);
  matrix_table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  matrix_table_->setToolTip(tr("Activate a cell to filter the run list to it"));
  auto* matrix_layout = new QVBoxLayout(matrix_box);
  matrix_layout->addWidget(matrix_table_);

  return matrix_box;
}

// The run list's filters, its count and its column chooser, in one grid.
QGridLayout* StudyBrowser::buildFilters() {
  source_filter_ = new QComboBox;
  source_filter_->setObjectName(QStringLiteral("sourceFilter"));
  setup_filter_ = new QComboBox;
  setup_filter_->setObjectName(QStringLiteral("setupFilter"));
  strategy_filter_ = new QComboBox;
  strategy_filter_->setObjectName(QStringLiteral("strategyFilter"));
  emulated_filter_ = new QComboBox;
  emulated_filter_->setObjectName(QStringLiteral("emulatedFilter"));
  emulated_filter_->addItems({tr("any"), tr("emulated only"), tr("not emulated")});
  status_filter_ = new QComboBox;
  status_filter_->setObjectName(QStringLiteral("statusFilter"));
  status_filter_->addItems({tr("any"), tr("valid only"), tr("discarded only")});
  warnings_only_ = new QCheckBox(tr("With &warnings"));
  warnings_only_->setObjectName(QStringLiteral("warningsFilter"));
  auto* source_label = new QLabel(tr("S&ource:"));
  source_label->setBuddy(source_filter_);
  auto* setup_label = new QLabel(tr("Se&tup:"));
  setup_label->setBuddy(setup_filter_);
  auto* strategy_label = new QLabel(tr("Str&ategy:"));
  strategy_label->setBuddy(strategy_filter_);
  auto* emulated_label = new QLabel(tr("&Emulated:"));
  emulated_label->setBuddy(emulated_filter_);
  auto* status_label = new QLabel(tr("Stat&us:"));
  status_label->setBuddy(status_filter_);
  auto* filters = new QGridLayout;
  filters->addWidget(source_label, 0, 0);
  filters->addWidget(source_filter_, 0, 1);
  filters->addWidget(setup_label, 0, 2);
  filters->addWidget(setup_filter_, 0, 3);
  filters->addWidget(strategy_label, 0, 4);
  filters->addWidget(strategy_filter_, 0, 5);
  filters->addWidget(emulated_label, 1, 0);
  filters->addWidget(emulated_filter_, 1, 1);
  filters->addWidget(status_label, 1, 2);
  filters->addWidget(status_filter_, 1, 3);
  filters->addWidget(warnings_only_, 1, 4, 1, 2);
  run_count_ = new QLabel;
  run_count_->setObjectName(QStringLiteral("runCount"));
  columns_button_ = new QToolButton;
  columns_button_->setObjectName(QStringLiteral("columnsButton"));
  columns_button_->setText(tr("&Columns"));
  columns_button_->setPopupMode(QToolButton::InstantPopup);
  column_menu_ = new QMenu(columns_button_);
  columns_button_->setMenu(column_menu_);
  filters->addWidget(run_count_, 0, 6);
  filters->addWidget(columns_button_, 1, 6);
  filters->setColumnStretch(7, 1);

  return filters;
}

void StudyBrowser::buildRunTable() {
  const QStringList headers{tr("Source"),   tr("Setup"), tr("Strategy"),
                            tr("Instance"), tr("Seed"),  tr("Status"),
                            tr("Warnings"), tr("Notes"), tr("Run id")};
  run_table_ = new QTableWidget(0, static_cast<int>(headers.size()));
  run_table_->setObjectName(QStringLiteral("runTable"));
  run_table_->setAccessibleName(tr("Run list"));
  run_table_->setHorizontalHeaderLabels(headers);
  run_table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  run_table_->setSelectionMode(QAbstractItemView::SingleSelection);
  run_table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  run_table_->verticalHeader()->setVisible(false);
  run_table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  run_table_->horizontalHeader()->setStretchLastSection(true);
  run_table_->horizontalHeader()->setSectionsMovable(true);
  run_table_->horizontalHeader()->setContextMenuPolicy(Qt::CustomContextMenu);
  run_table_->setSortingEnabled(true);
  // Column chooser: the header's context menu and the Columns button; kept in QSettings.
  const QStringList hidden_by_default{tr("Notes"), tr("Run id")};
  const QStringList hidden =
      QSettings().value(QStringLiteral("browser/hiddenColumns"), hidden_by_default).toStringList();
  for (int c = 0; c < headers.size(); ++c) {
    QAction* action = column_menu_->addAction(headers[c]);
    action->setCheckable(true);
    action->setChecked(!hidden.contains(headers[c]));
    run_table_->setColumnHidden(c, hidden.contains(headers[c]));
    connect(action, &QAction::toggled, this, [this, c](bool on) { setColumnShown(c, on); });
  }
  connect(run_table_->horizontalHeader(), &QHeaderView::customContextMenuRequested, this,
          [this](const QPoint& at) {
            column_menu_->popup(run_table_->horizontalHeader()->mapToGlobal(at));
          });
}

QWidget* StudyBrowser::buildRunPanel() {
  auto* run_box = new QWidget;  // the dock's title says "Run"
  run_panel_ = run_box;
  run_summary_ = new QLabel(tr("No run selected"));
  run_summary_->setObjectName(QStringLiteral("runSummary"));
  run_summary_->setWordWrap(true);  // session notes can be long
  run_summary_->setTextInteractionFlags(Qt::TextSelectableByMouse | Qt::TextSelectableByKeyboard);
  timeline_ = new RunTimelineWidget;
  timeline_->setObjectName(QStringLiteral("runTimeline"));
  auto* cursor_readout = new QLabel(
      tr("Point at the timeline for every robot's state and parameter at that time; wheel "
         "zooms, drag pans, 0 shows the whole run, click a robot in the key to hide it."));
  cursor_readout->setObjectName(QStringLiteral("cursorReadout"));
  cursor_readout->setWordWrap(true);
  cursor_readout->setTextInteractionFlags(Qt::TextSelectableByMouse);
  connect(timeline_, &RunTimelineWidget::cursorMoved, cursor_readout,
          [cursor_readout](const QString& text) {
            if (!text.isEmpty())
              cursor_readout->setText(text);
          });
  auto* run_layout = new QVBoxLayout(run_box);
  run_layout->addWidget(run_summary_);
  run_layout->addWidget(timeline_, 1);
  run_layout->addWidget(cursor_readout);

  return run_box;
}

// Every filter reloads the run list; the matrix filters it; a selected run is shown.
void StudyBrowser::connectFilters() {
  auto refilter = [this] {
    if (!rebuilding_)
      reloadRuns();
  };
  connect(source_filter_, &QComboBox::currentIndexChanged, this, refilter);
  connect(setup_filter_, &QComboBox::currentIndexChanged, this, refilter);
  connect(strategy_filter_, &QComboBox::currentIndexChanged, this, refilter);
  connect(emulated_filter_, &QComboBox::currentIndexChanged, this, refilter);
  connect(status_filter_, &QComboBox::currentIndexChanged, this, refilter);
  connect(warnings_only_, &QCheckBox::toggled, this, refilter);
  connect(matrix_table_, &QTableWidget::cellActivated, this, &StudyBrowser::applyMatrixCell);
  connect(matrix_table_, &QTableWidget::cellClicked, this, &StudyBrowser::applyMatrixCell);
  // Keyboard: arrow keys through the matrix filter the run list as clicks do.
  connect(matrix_table_, &QTableWidget::currentCellChanged, this,
          [this](int row, int column) { applyMatrixCell(row, column); });
  connect(run_table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const auto rows = run_table_->selectionModel()->selectedRows();
    if (rows.isEmpty())
      return;
    const QTableWidgetItem* item = run_table_->item(rows.front().row(), 0);
    if (item != nullptr)
      showRun(item->data(kRunIdRole).toString());
  });
}

void StudyBrowser::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (initial_layout_done_)
    return;
  initial_layout_done_ = true;
  resizeDocks({run_dock_}, {width() * 11 / 20}, Qt::Horizontal);  // the run a little wider
}

bool StudyBrowser::restoreLayout(const QByteArray& state) {
  const bool restored = !state.isEmpty() && restoreState(state);
  initial_layout_done_ = initial_layout_done_ || restored;
  return restored;
}

void StudyBrowser::setStore(const core::StudyStore* store) {
  store_ = store;
  reload();
}

void StudyBrowser::reload() {
  const std::vector<core::RunSummary> all =
      store_ != nullptr ? store_->list_runs() : std::vector<core::RunSummary>{};
  matrix_ = build_study_matrix(all);
  const QSignalBlocker block_matrix(matrix_table_);  // no currentCellChanged while rebuilding

  matrix_table_->clear();
  matrix_table_->setRowCount(static_cast<int>(matrix_.setups.size()));
  matrix_table_->setColumnCount(static_cast<int>(matrix_.columns.size()));
  QStringList column_labels;
  for (std::size_t c = 0; c < matrix_.columns.size(); ++c) {
    // Lab runs that are all emulated are named so; never "real" for the simulator's stand-ins.
    const MatrixColumn& column = matrix_.columns[c];
    QString source = tr("sim");
    if (column.source == core::RunSource::real) {
      bool all_emulated = true;
      for (std::size_t r = 0; r < matrix_.setups.size(); ++r) {
        const MatrixCell& cell = matrix_.at(r, c);
        all_emulated = all_emulated && cell.emulated_runs == cell.valid_runs + cell.discarded_runs;
      }
      source = all_emulated ? tr("emulated lab") : tr("lab");
    }
    column_labels << q(column.strategy) + QStringLiteral("\n") + source;
  }
  matrix_table_->setHorizontalHeaderLabels(column_labels);
  QStringList row_labels;
  for (const core::Setup& setup : matrix_.setups)
    row_labels << q(setup.key());
  matrix_table_->setVerticalHeaderLabels(row_labels);
  for (std::size_t r = 0; r < matrix_.setups.size(); ++r) {
    for (std::size_t c = 0; c < matrix_.columns.size(); ++c) {
      auto* item = read_only_item(q(cell_text(matrix_.at(r, c))));
      item->setTextAlignment(Qt::AlignCenter);
      matrix_table_->setItem(static_cast<int>(r), static_cast<int>(c), item);
    }
  }
  rebuildFilters();
  reloadRuns();
}

void StudyBrowser::rebuildFilters() {
  rebuilding_ = true;
  const QString source = source_filter_->currentData().toString();
  const QString setup = setup_filter_->currentText();
  const QString strategy = strategy_filter_->currentText();
  source_filter_->clear();
  source_filter_->addItem(tr("all"), QString());
  source_filter_->addItem(tr("sim"), QStringLiteral("sim"));
  source_filter_->addItem(tr("lab"), QStringLiteral("real"));  // real or emulated lab runs
  setup_filter_->clear();
  setup_filter_->addItem(tr("all"));
  for (const core::Setup& s : matrix_.setups)
    setup_filter_->addItem(q(s.key()));
  strategy_filter_->clear();
  strategy_filter_->addItem(tr("all"));
  QStringList strategies;
  for (const MatrixColumn& column : matrix_.columns) {
    if (!strategies.contains(q(column.strategy)))
      strategies << q(column.strategy);
  }
  strategy_filter_->addItems(strategies);
  source_filter_->setCurrentIndex(std::max(0, source_filter_->findData(source)));
  for (auto [combo, text] :
       {std::pair{setup_filter_, setup}, std::pair{strategy_filter_, strategy}}) {
    const int index = combo->findText(text);
    combo->setCurrentIndex(index >= 0 ? index : 0);
  }
  rebuilding_ = false;
}

core::RunFilter StudyBrowser::currentFilter() const {
  core::RunFilter filter;
  if (source_filter_->currentIndex() > 0) {
    filter.source =
        core::run_source_from_string(source_filter_->currentData().toString().toStdString());
  }
  if (setup_filter_->currentIndex() > 0) {
    filter.setup = core::Setup::from_key(setup_filter_->currentText().toStdString());
  }
  if (strategy_filter_->currentIndex() > 0) {
    filter.strategy = strategy_filter_->currentText().toStdString();
  }
  filter.include_discarded = status_filter_->currentIndex() != 1;
  return filter;
}

void StudyBrowser::reloadRuns() {
  std::vector<core::RunSummary> runs =
      store_ != nullptr ? store_->list_runs(currentFilter()) : std::vector<core::RunSummary>{};
  // Filters RunFilter has no field for, applied to the store's list.
  const int emulated = emulated_filter_->currentIndex();  // 0 any, 1 only, 2 none
  const bool discarded_only = status_filter_->currentIndex() == 2;
  const bool warnings_only = warnings_only_->isChecked();
  std::erase_if(runs, [&](const core::RunSummary& run) {
    return (emulated == 1 && !run.emulated) || (emulated == 2 && run.emulated) ||
           (discarded_only && run.status != core::RunStatus::discarded) ||
           (warnings_only && run.warning_count == 0);
  });
  const QString keep = shown_run_;
  const QSignalBlocker block(run_table_);
  run_table_->setSortingEnabled(false);
  run_table_->clearContents();
  run_table_->setRowCount(static_cast<int>(runs.size()));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const core::RunSummary& run = runs[i];
    const int row = static_cast<int>(i);
    const QString source = run.source == core::RunSource::sim ? tr("sim")
                           : run.emulated                     ? tr("emulated lab")
                                                              : tr("lab");
    auto* first = read_only_item(source);
    first->setData(kRunIdRole, q(run.id));
    first->setToolTip(q(run.id));
    run_table_->setItem(row, 0, first);
    run_table_->setItem(row, 1, read_only_item(q(run.setup.key())));
    run_table_->setItem(row, 2, read_only_item(q(run.strategy)));
    run_table_->setItem(row, 3, read_only_item(q(run.instance_id)));
    run_table_->setItem(row, 4,
                        read_only_item(run.seed ? QString::number(*run.seed) : QStringLiteral("")));
    QString status = q(core::to_string(run.status));
    if (run.status == core::RunStatus::discarded && !run.discard_reason.empty()) {
      status += QStringLiteral(": ") + q(run.discard_reason);
    }
    run_table_->setItem(row, 5, read_only_item(status));
    auto* warnings = new QTableWidgetItem;
    warnings->setData(Qt::DisplayRole, run.warning_count);
    warnings->setFlags(warnings->flags() & ~Qt::ItemIsEditable);
    run_table_->setItem(row, 6, warnings);
    auto* notes = new QTableWidgetItem;
    notes->setData(Qt::DisplayRole, run.note_count);
    notes->setFlags(notes->flags() & ~Qt::ItemIsEditable);
    run_table_->setItem(row, 7, notes);
    run_table_->setItem(row, 8, read_only_item(q(run.id)));
  }
  run_table_->setSortingEnabled(true);
  run_count_->setText(count_text(runs.size(), "run"));
  // The run panel always shows a run of the list: the one shown before when it is still
  // listed, else the first; an empty list says why.
  int select = -1;
  for (int row = 0; row < run_table_->rowCount(); ++row) {
    if (run_table_->item(row, 0)->data(kRunIdRole).toString() == keep)
      select = row;
  }
  if (select < 0 && run_table_->rowCount() > 0)
    select = 0;
  if (select >= 0) {
    run_table_->selectRow(select);
    showRun(run_table_->item(select, 0)->data(kRunIdRole).toString());
  } else if (store_ == nullptr) {
    showNoRun(tr("No study open"));
  } else if (matrix_.total_runs() == 0) {
    showNoRun(tr("The study holds no runs yet: import some (File › Import Lab Session…)"));
  } else {
    showNoRun(tr("No run matches the filters"));
  }
}

void StudyBrowser::showNoRun(const QString& text) {
  shown_run_.clear();
  run_summary_->setText(text);
  timeline_->clear();
}

void StudyBrowser::setColumnShown(int column, bool shown) {
  run_table_->setColumnHidden(column, !shown);
  QStringList hidden;
  for (int c = 0; c < run_table_->columnCount(); ++c) {
    if (run_table_->isColumnHidden(c))
      hidden << run_table_->horizontalHeaderItem(c)->text();
  }
  QSettings().setValue(QStringLiteral("browser/hiddenColumns"), hidden);
}

void StudyBrowser::applyMatrixCell(int row, int column) {
  if (row < 0 || column < 0 || static_cast<std::size_t>(row) >= matrix_.setups.size() ||
      static_cast<std::size_t>(column) >= matrix_.columns.size()) {
    return;
  }
  rebuilding_ = true;
  const MatrixColumn& cell = matrix_.columns[static_cast<std::size_t>(column)];
  setup_filter_->setCurrentIndex(
      setup_filter_->findText(q(matrix_.setups[static_cast<std::size_t>(row)].key())));
  strategy_filter_->setCurrentIndex(strategy_filter_->findText(q(cell.strategy)));
  source_filter_->setCurrentIndex(source_filter_->findData(q(core::to_string(cell.source))));
  rebuilding_ = false;
  reloadRuns();
}

bool StudyBrowser::selectRun(const QString& run_id) {
  auto find_row = [&]() {
    for (int row = 0; row < run_table_->rowCount(); ++row) {
      const QTableWidgetItem* item = run_table_->item(row, 0);
      if (item != nullptr && item->data(kRunIdRole).toString() == run_id)
        return row;
    }
    return -1;
  };
  int row = find_row();
  if (row < 0) {
    rebuilding_ = true;
    source_filter_->setCurrentIndex(0);
    setup_filter_->setCurrentIndex(0);
    strategy_filter_->setCurrentIndex(0);
    emulated_filter_->setCurrentIndex(0);
    status_filter_->setCurrentIndex(0);
    warnings_only_->setChecked(false);
    rebuilding_ = false;
    reloadRuns();
    row = find_row();
  }
  if (row < 0)
    return false;
  run_table_->selectRow(row);
  return true;
}

void StudyBrowser::showRun(const QString& run_id) {
  if (store_ == nullptr)
    return;
  const std::optional<core::Run> run = store_->load_run(run_id.toStdString());
  if (!run) {
    showNoRun(tr("Run %1 is no longer in the study").arg(run_id));
    return;
  }
  shown_run_ = run_id;
  QString text = QStringLiteral("<b>%1</b><br>").arg(run_id.toHtmlEscaped());
  text += tr("%1 run, %2 robots, %3 min, status %4")
              .arg(run->source == core::RunSource::sim ? tr("sim")
                   : run->emulated                     ? tr("emulated lab")
                                                       : tr("lab"))
              .arg(run->robots.size())
              .arg(static_cast<double>(run->duration_ms) / 60'000.0, 0, 'g', 4)
              .arg(q(core::to_string(run->status)));
  if (run->status == core::RunStatus::discarded) {
    text += QStringLiteral(" (") + q(run->discard_reason).toHtmlEscaped() + QStringLiteral(")");
  }
  if (const std::optional<core::Instance> instance = store_->load_instance(run->instance_id)) {
    const core::RunMetrics metrics = core::compute_run_metrics(*run, *instance);
    text += QStringLiteral("<br>") +
            tr("retrieved %1 of %2 prey (capture %3 %)<br>colony duty time %4 s, efficiency %5 "
               "prey per duty hour")
                .arg(metrics.retrieved_prey)
                .arg(metrics.appeared_prey)
                .arg(format_number(metrics.capture_ratio * 100.0, 1))
                .arg(format_number(metrics.colony_duty_time_s, 0))
                .arg(format_number(metrics.efficiency_prey_per_duty_h, 2));
  }
  if (!run->session_date.empty() || !run->notes.empty()) {
    text += QStringLiteral("<br>") + tr("session %1 %2 %3")
                                         .arg(q(run->session_date).toHtmlEscaped(),
                                              q(run->operator_name).toHtmlEscaped(),
                                              q(run->notes).toHtmlEscaped());
  }
  run_summary_->setText(text);
  timeline_->setRun(*run);
  emit runSelected(run_id);
}

}  // namespace preylab::gui
