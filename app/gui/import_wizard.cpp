#include "app/gui/import_wizard.hpp"

#include "app/gui/source_viewer.hpp"
#include "app/gui/widget_helpers.hpp"
#include "core/run_checks.hpp"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDateEdit>
#include <QDir>
#include <QDirIterator>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace preylab::gui {

namespace {

// A line edit with a "Browse…" button; `pick` opens the dialog and returns the chosen path.
QWidget* with_browse(QLineEdit* edit, const QString& button_text,
                     const std::function<QString()>& pick) {
  auto* row = new QWidget;
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* button = new QPushButton(button_text);
  layout->addWidget(edit, 1);
  layout->addWidget(button);
  QObject::connect(button, &QPushButton::clicked, edit, [edit, pick] {
    const QString chosen = pick();
    if (!chosen.isEmpty())
      edit->setText(QDir::toNativeSeparators(chosen));
  });
  return row;
}

std::string read_whole_file(const QString& path, bool* ok) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  *ok = static_cast<bool>(in) || in.eof();
  return bytes.str();
}

// Bytes `options` will read, for the progress bar's total: named files, folders walked (as
// load_inputs walks them), plus `extra_files` (files a manifest names; folders not walked).
std::uint64_t total_input_bytes(const parsers::LoadOptions& options,
                                const std::vector<QString>& extra_files) {
  std::uint64_t total = 0;
  auto add = [&](const QString& path, bool walk) {
    const QFileInfo info(path);
    if (info.isFile()) {
      total += static_cast<std::uint64_t>(info.size());
    } else if (info.isDir()) {
      QDirIterator it(path, QDir::Files,
                      walk ? QDirIterator::Subdirectories : QDirIterator::NoIteratorFlags);
      while (it.hasNext()) {
        it.next();
        total += static_cast<std::uint64_t>(it.fileInfo().size());
      }
    }
  };
  for (const std::string& path : options.manifests)
    add(q(path), false);
  for (const std::string& path : options.paths)
    add(q(path), true);
  for (const QString& path : extra_files)
    add(path, false);
  return total;
}

}  // namespace

std::vector<ScannedFile> scan_session_folder(const QString& folder) {
  std::vector<ScannedFile> files;
  const QFileInfoList entries =
      QDir(folder).entryInfoList(QDir::Files | QDir::Readable, QDir::Name);
  for (const QFileInfo& entry : entries) {
    ScannedFile file;
    file.path = entry.absoluteFilePath();
    bool ok = false;
    const std::string bytes = read_whole_file(file.path, &ok);
    if (!ok) {
      file.problem = QObject::tr("cannot be read");
      files.push_back(file);
      continue;
    }
    file.format = parsers::detect_format(std::string_view(bytes).substr(0, 4096));
    if (file.format == parsers::FileFormat::rcx) {
      std::istringstream in(bytes);
      const auto parsed = parsers::parse_rcx(in, file.path.toStdString());
      if (parsed.ok()) {
        file.robot = parsed->robot;
        file.program = q(parsed->program);
        file.records = static_cast<int>(parsed->records.size());
      }
      for (const core::Diagnostic& d : parsed.diagnostics()) {
        if (d.severity == core::Severity::error) {
          file.problem = q(d.to_string());
          break;
        }
      }
    }
    files.push_back(file);
  }
  return files;
}

// ---------------------------------------------------------------------------------------------
SourcePage::SourcePage(ImportWizard* wizard) : QWizardPage(wizard) {
  setTitle(tr("Lab session files"));
  setSubTitle(
      tr("Choose the folder of RCX downloads of one run and its instance file, or a lab-session "
         "manifest that lists the runs of a session."));
  folder_mode = new QRadioButton(tr("&Folder of RCX downloads and an instance file"));
  manifest_mode = new QRadioButton(tr("Lab-session &manifest (TOML)"));
  files_mode = new QRadioButton(
      tr("Every file of the folder as it is: simulator &logs, event CSV, instances, manifests"));
  folder_mode->setChecked(true);
  auto* group = new QButtonGroup(this);
  group->addButton(folder_mode);
  group->addButton(manifest_mode);
  group->addButton(files_mode);

  folder_edit = new QLineEdit;
  folder_edit->setObjectName(QStringLiteral("folderEdit"));
  instance_edit = new QLineEdit;
  instance_edit->setObjectName(QStringLiteral("instanceEdit"));
  manifest_edit = new QLineEdit;
  manifest_edit->setObjectName(QStringLiteral("manifestEdit"));
  hint = new QLabel;
  hint->setWordWrap(true);

  auto* form = new QFormLayout;
  auto* folder_row = with_browse(folder_edit, tr("&Browse…"), [this] {
    return QFileDialog::getExistingDirectory(this, tr("Folder of RCX downloads"),
                                             folder_edit->text());
  });
  auto* instance_row = with_browse(instance_edit, tr("Bro&wse…"), [this] {
    return QFileDialog::getOpenFileName(this, tr("Instance file"), folder_edit->text());
  });
  auto* manifest_row = with_browse(manifest_edit, tr("Brow&se…"), [this] {
    return QFileDialog::getOpenFileName(this, tr("Lab-session manifest"), folder_edit->text(),
                                        tr("Manifests (*.toml);;All files (*)"));
  });
  auto* folder_label = new QLabel(tr("RCX &downloads:"));
  folder_label->setBuddy(folder_edit);
  auto* instance_label = new QLabel(tr("&Instance file:"));
  instance_label->setBuddy(instance_edit);
  auto* manifest_label = new QLabel(tr("Mani&fest file:"));
  manifest_label->setBuddy(manifest_edit);
  form->addRow(folder_label, folder_row);
  form->addRow(instance_label, instance_row);
  form->addRow(manifest_label, manifest_row);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(folder_mode);
  layout->addWidget(manifest_mode);
  layout->addWidget(files_mode);
  layout->addLayout(form);
  layout->addWidget(hint);
  layout->addStretch();

  auto changed = [this] {
    const bool manifest = manifestMode();
    folder_edit->setEnabled(!manifest);
    instance_edit->setEnabled(folder_mode->isChecked());
    manifest_edit->setEnabled(manifest);
    updateHint();
    emit completeChanged();
  };
  connect(folder_mode, &QRadioButton::toggled, this, changed);
  connect(manifest_mode, &QRadioButton::toggled, this, changed);
  connect(folder_edit, &QLineEdit::textChanged, this, [this, changed] {
    // Pre-fill the instance file and notice a manifest in the folder.
    const QString folder = folder_edit->text();
    if (QFileInfo(folder).isDir()) {
      for (const QFileInfo& entry : QDir(folder).entryInfoList(QDir::Files, QDir::Name)) {
        QFile file(entry.absoluteFilePath());
        if (!file.open(QIODevice::ReadOnly))
          continue;
        const QByteArray head = file.read(4096);
        const auto format = parsers::detect_format(
            std::string_view(head.constData(), static_cast<std::size_t>(head.size())));
        if (format == parsers::FileFormat::instance && instance_edit->text().isEmpty()) {
          instance_edit->setText(QDir::toNativeSeparators(entry.absoluteFilePath()));
        } else if (format == parsers::FileFormat::manifest && manifest_edit->text().isEmpty()) {
          manifest_edit->setText(QDir::toNativeSeparators(entry.absoluteFilePath()));
        }
      }
    }
    changed();
  });
  connect(instance_edit, &QLineEdit::textChanged, this, changed);
  connect(manifest_edit, &QLineEdit::textChanged, this, changed);
  changed();
}

bool SourcePage::manifestMode() const {
  return manifest_mode->isChecked();
}

bool SourcePage::filesMode() const {
  return files_mode->isChecked();
}

void SourcePage::updateHint() {
  if (filesMode()) {
    hint->setText(QFileInfo(folder_edit->text()).isDir()
                      ? tr("Every file of the folder and its subfolders is read; the format of "
                           "each is detected from its content.")
                      : tr("Choose an existing folder."));
  } else if (manifestMode()) {
    hint->setText(QFileInfo(manifest_edit->text()).isFile()
                      ? tr("The manifest names each run's instance file and RCX downloads.")
                      : tr("Choose an existing manifest file."));
  } else if (!QFileInfo(folder_edit->text()).isDir()) {
    hint->setText(tr("Choose an existing folder."));
  } else if (!QFileInfo(instance_edit->text()).isFile()) {
    hint->setText(tr("Choose the instance file the run was played on."));
  } else if (!manifest_edit->text().isEmpty()) {
    hint->setText(
        tr("This folder also holds a manifest: choose \"Lab-session manifest\" to "
           "import every run it lists."));
  } else {
    hint->setText(tr("Next: map each download to its robot."));
  }
}

bool SourcePage::isComplete() const {
  if (filesMode())
    return QFileInfo(folder_edit->text()).isDir();
  if (manifestMode())
    return QFileInfo(manifest_edit->text()).isFile();
  return QFileInfo(folder_edit->text()).isDir() && QFileInfo(instance_edit->text()).isFile();
}

int SourcePage::nextId() const {
  return folder_mode->isChecked() ? ImportWizard::kSessionPage : ImportWizard::kPreviewPage;
}

// ---------------------------------------------------------------------------------------------
SessionPage::SessionPage(ImportWizard* wizard) : QWizardPage(wizard), wizard_(wizard) {
  setTitle(tr("Run description"));
  setSubTitle(
      tr("Check which robot each download belongs to (read from the bricks) and describe the "
         "run."));
  robot_table = new QTableWidget(0, 5);
  robot_table->setObjectName(QStringLiteral("robotTable"));
  robot_table->setAccessibleName(tr("Downloads and their robots"));
  robot_table->setHorizontalHeaderLabels(
      {tr("File"), tr("Robot"), tr("Program on brick"), tr("Records"), tr("Problem")});
  robot_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  robot_table->horizontalHeader()->setStretchLastSection(true);
  robot_table->verticalHeader()->setVisible(false);
  robot_table->setToolTip(tr("Edit the Robot column to change the mapping; 0 leaves a file out"));

  strategy = new QComboBox;
  strategy->setEditable(true);
  strategy->addItems({QStringLiteral("labella"), QStringLiteral("alliance"), QStringLiteral("li"),
                      QStringLiteral("fixed")});
  parameter_kind = new QComboBox;
  parameter_kind->addItem(tr("leave probability (per s)"),
                          q(core::to_string(core::ParameterKind::leave_probability_per_s)));
  parameter_kind->addItem(tr("rest time (s)"),
                          q(core::to_string(core::ParameterKind::rest_time_s)));
  colony_size = new QSpinBox;
  colony_size->setRange(1, 64);
  prey_probability = new QDoubleSpinBox;
  prey_probability->setDecimals(4);
  prey_probability->setRange(0.0001, 1.0);
  prey_probability->setSingleStep(0.005);
  prey_probability->setSuffix(tr(" per s"));
  duration_s = new QSpinBox;
  duration_s->setRange(1, 24 * 3600);
  duration_s->setSuffix(tr(" s"));
  duration_s->setValue(3600);
  run_index = new QSpinBox;
  run_index->setRange(0, 10000);
  run_index->setSpecialValueText(tr("unknown"));
  status = new QComboBox;
  status->addItem(tr("valid"), QStringLiteral("valid"));
  status->addItem(tr("discarded"), QStringLiteral("discarded"));
  discard_reason = new QLineEdit;
  discard_reason->setPlaceholderText(tr("e.g. robot 3 lost a track"));
  session_date = new QDateEdit(QDate::currentDate());
  session_date->setDisplayFormat(QStringLiteral("yyyy-MM-dd"));
  session_date->setCalendarPopup(true);
  operator_name = new QLineEdit;
  notes = new QPlainTextEdit;
  notes->setTabChangesFocus(true);
  notes->setMaximumHeight(notes->fontMetrics().height() * 4);
  emulated =
      new QCheckBox(tr("&Emulated: generated by the simulator's lab profile, not real robots"));
  problem = new QLabel;
  problem->setObjectName(QStringLiteral("sessionProblem"));
  problem->setWordWrap(true);

  auto* form = new QFormLayout;
  auto add = [form](const QString& text, QWidget* field) {
    auto* label = new QLabel(text);
    label->setBuddy(field);
    form->addRow(label, field);
  };
  add(tr("&Strategy:"), strategy);
  add(tr("&Parameter:"), parameter_kind);
  add(tr("&Colony size:"), colony_size);
  add(tr("Prey pro&bability:"), prey_probability);
  add(tr("D&uration:"), duration_s);
  add(tr("Run inde&x:"), run_index);
  add(tr("S&tatus:"), status);
  add(tr("Discard &reason:"), discard_reason);
  add(tr("Session &date:"), session_date);
  add(tr("&Operator:"), operator_name);
  add(tr("&Notes:"), notes);
  form->addRow(emulated);

  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  auto* table_label = new QLabel(tr("Downloads (&mapping):"));
  table_label->setBuddy(robot_table);
  left->addWidget(table_label);
  left->addWidget(robot_table, 1);
  left->addWidget(problem);
  layout->addLayout(left, 3);
  layout->addLayout(form, 2);

  connect(strategy, &QComboBox::currentTextChanged, this, [this](const QString& text) {
    if (const auto kind = parsers::default_parameter_kind(text.toStdString())) {
      parameter_kind->setCurrentIndex(parameter_kind->findData(q(core::to_string(*kind))));
    }
    emit completeChanged();
  });
  connect(status, &QComboBox::currentIndexChanged, this, [this] {
    discard_reason->setEnabled(status->currentData().toString() == QStringLiteral("discarded"));
    emit completeChanged();
  });
  connect(discard_reason, &QLineEdit::textChanged, this, &SessionPage::completeChanged);
  connect(robot_table, &QTableWidget::itemChanged, this, &SessionPage::completeChanged);
  discard_reason->setEnabled(false);
}

void SessionPage::initializePage() {
  const SourcePage* source = wizard_->sourcePage();
  const QString folder = QFileInfo(source->folder_edit->text()).absoluteFilePath();
  const QString instance = QFileInfo(source->instance_edit->text()).absoluteFilePath();
  if (folder == scanned_folder_ && instance == instance_path_)
    return;  // keep the user's edits
  scanned_folder_ = folder;
  instance_path_ = instance;

  const QSignalBlocker block(robot_table);  // no completeChanged on half-filled rows
  robot_table->setRowCount(0);
  std::map<QString, int> program_votes;
  int rcx_files = 0;
  for (const ScannedFile& file : scan_session_folder(folder)) {
    if (file.format != parsers::FileFormat::rcx)
      continue;
    const int row = robot_table->rowCount();
    robot_table->insertRow(row);
    auto* name = read_only_item(QDir(folder).relativeFilePath(file.path));
    name->setData(Qt::UserRole, file.path);
    robot_table->setItem(row, 0, name);
    auto* robot = new QTableWidgetItem;
    robot->setData(Qt::EditRole, file.robot);
    robot_table->setItem(row, 1, robot);
    robot_table->setItem(row, 2, read_only_item(file.program));
    robot_table->setItem(row, 3, read_only_item(QString::number(file.records)));
    robot_table->setItem(row, 4, read_only_item(file.problem));
    if (!file.program.isEmpty())
      ++program_votes[file.program];
    ++rcx_files;
  }
  colony_size->setValue(std::max(rcx_files, 1));
  if (!program_votes.empty()) {
    const auto best =
        std::max_element(program_votes.begin(), program_votes.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    strategy->setCurrentText(best->first);
  }
  // Prey probability and duration from the instance file (the parser does the reading).
  std::ifstream in(instance.toStdString(), std::ios::binary);
  const auto parsed = parsers::parse_instance(in, instance.toStdString());
  if (parsed.ok()) {
    prey_probability->setValue(parsed->prey_probability);
    duration_s->setValue(static_cast<int>(parsed->duration_ms / 1000));
  }
  emit completeChanged();
}

int SessionPage::robotAt(int row) const {
  const QTableWidgetItem* item = robot_table->item(row, 1);
  return item != nullptr ? item->data(Qt::EditRole).toInt() : 0;
}

bool SessionPage::isComplete() const {
  QString why;
  std::set<int> robots;
  int mapped = 0;
  for (int row = 0; row < robot_table->rowCount(); ++row) {
    const int robot = robotAt(row);
    if (robot == 0)
      continue;  // left out
    ++mapped;
    if (!robots.insert(robot).second)
      why = tr("Robot %1 is mapped to two files.").arg(robot);
  }
  if (robot_table->rowCount() == 0) {
    why = tr("The folder holds no RCX download.");
  } else if (mapped == 0) {
    why = tr("Map at least one download to a robot.");
  }
  if (strategy->currentText().trimmed().isEmpty())
    why = tr("Name the strategy.");
  if (status->currentData().toString() == QStringLiteral("discarded") &&
      discard_reason->text().trimmed().isEmpty()) {
    why = tr("Give the reason the run was discarded.");
  }
  problem->setText(why);
  return why.isEmpty();
}

bool SessionPage::validatePage() {
  if (colony_size->value() != [this] {
        int mapped = 0;
        for (int row = 0; row < robot_table->rowCount(); ++row) {
          if (robotAt(row) != 0)
            ++mapped;
        }
        return mapped;
      }()) {
    // Not an error here: load_inputs checks robot counts against the setup and says so.
    problem->setText(
        tr("Colony size and number of mapped downloads differ; the preview will "
           "show what the importer makes of it."));
  }
  return true;
}

parsers::LabSession SessionPage::session() const {
  parsers::LabSession session;
  session.date = session_date->date().toString(Qt::ISODate).toStdString();
  session.operator_name = operator_name->text().trimmed().toStdString();
  session.emulated = emulated->isChecked();
  parsers::LabRun run;
  run.setup.colony_size = colony_size->value();
  run.setup.prey_probability = prey_probability->value();
  run.strategy = strategy->currentText().trimmed().toStdString();
  run.parameter_kind =
      core::parameter_kind_from_string(parameter_kind->currentData().toString().toStdString());
  // Absolute paths: the manifest lives in a temporary folder, and load_inputs takes absolute
  // entries as they are (relative ones are resolved against the manifest's folder).
  run.instance_file = instance_path_.toStdString();
  run.duration_ms = static_cast<core::Millis>(duration_s->value()) * 1000;
  if (run_index->value() > 0)
    run.run_index = run_index->value();
  run.status = core::run_status_from_string(status->currentData().toString().toStdString())
                   .value_or(core::RunStatus::valid);
  if (run.status == core::RunStatus::discarded) {
    run.discard_reason = discard_reason->text().trimmed().toStdString();
  }
  run.notes = notes->toPlainText().trimmed().toStdString();
  for (int row = 0; row < robot_table->rowCount(); ++row) {
    const int robot = robotAt(row);
    if (robot == 0)
      continue;
    const QString path =
        robot_table->item(row, 0)->data(Qt::UserRole).toString();  // set with the row
    run.robots.push_back({robot, path.toStdString()});
  }
  std::sort(run.robots.begin(), run.robots.end(),
            [](const parsers::LabRobotFile& a, const parsers::LabRobotFile& b) {
              return a.robot < b.robot;
            });
  session.runs.push_back(std::move(run));
  return session;
}

// ---------------------------------------------------------------------------------------------
PreviewPage::PreviewPage(ImportWizard* wizard) : QWizardPage(wizard), wizard_(wizard) {
  setTitle(tr("Preview"));
  setSubTitle(tr("Every file is parsed and checked; nothing is written to the study yet."));
  setButtonText(QWizard::NextButton, tr("&Import"));
  progress = new QProgressBar;
  progress->setObjectName(QStringLiteral("previewProgress"));
  progress->setFormat(tr("%p % read"));
  cancel_button = new QPushButton(tr("&Cancel reading"));
  status = new QLabel;
  status->setObjectName(QStringLiteral("previewStatus"));
  status->setWordWrap(true);
  diagnostics = new QTreeWidget;
  diagnostics->setObjectName(QStringLiteral("diagnosticsTree"));
  diagnostics->setAccessibleName(tr("Parse warnings and errors, grouped by rule"));
  diagnostics->setColumnCount(3);
  diagnostics->setHeaderLabels({tr("Rule / severity"), tr("Where"), tr("Message")});
  diagnostics->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  diagnostics->header()->setStretchLastSection(true);
  diagnostics->setToolTip(tr("Double-click or Enter on a row opens the file at that line"));
  runs = new QTableWidget(0, 6);
  runs->setObjectName(QStringLiteral("previewRuns"));
  runs->setAccessibleName(tr("Runs to import"));
  runs->setHorizontalHeaderLabels(
      {tr("Run"), tr("Robots"), tr("Events"), tr("Status"), tr("In the study"), tr("Choice")});
  runs->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  runs->horizontalHeader()->setStretchLastSection(true);
  runs->verticalHeader()->setVisible(false);
  runs->setEditTriggers(QAbstractItemView::NoEditTriggers);
  accept_warnings = new QCheckBox(tr("Import despite &warnings (they are kept with the runs)"));
  replace_changed =
      new QCheckBox(tr("&Replace every run whose content changed (old versions are kept)"));
  connect(replace_changed, &QCheckBox::toggled, this, [this](bool replace) {
    for (int row = 0; row < runs->rowCount(); ++row) {
      if (row < static_cast<int>(states_.size()) &&
          states_[static_cast<std::size_t>(row)] == RunState::changed)
        setChoice(row, replace ? Choice::replace : Choice::skip);
    }
  });
  connect(diagnostics, &QTreeWidget::itemActivated, this,
          [this](QTreeWidgetItem* item) { openDiagnostic(item); });

  auto* progress_row = new QHBoxLayout;
  progress_row->addWidget(progress, 1);
  progress_row->addWidget(cancel_button);
  auto* runs_label = new QLabel(tr("R&uns found:"));
  runs_label->setBuddy(runs);
  auto* diagnostics_label = new QLabel(tr("&Diagnostics:"));
  diagnostics_label->setBuddy(diagnostics);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(progress_row);
  layout->addWidget(status);
  layout->addWidget(runs_label);
  layout->addWidget(runs, 1);
  layout->addWidget(diagnostics_label);
  layout->addWidget(diagnostics, 2);
  layout->addWidget(accept_warnings);
  layout->addWidget(replace_changed);

  poll_ = new QTimer(this);
  poll_->setInterval(50);
  connect(poll_, &QTimer::timeout, this, [this] {
    if (!job_)
      return;
    if (total_bytes_ > 0) {
      const double done = static_cast<double>(job_->bytes_done.load());
      progress->setValue(
          static_cast<int>(std::min(1000.0, 1000.0 * done / static_cast<double>(total_bytes_))));
    }
    if (future_.isFinished())
      finish();
  });
  connect(cancel_button, &QPushButton::clicked, this, &PreviewPage::cancel);
  connect(accept_warnings, &QCheckBox::toggled, this, &PreviewPage::completeChanged);
}

PreviewPage::~PreviewPage() {
  cancel();
  future_.waitForFinished();
}

bool PreviewPage::busy() const {
  return job_ != nullptr && !future_.isFinished();
}

void PreviewPage::cancel() {
  if (job_)
    job_->cancelled = true;
}

void PreviewPage::initializePage() {
  loaded_ = false;
  wizard_->batch_.reset();
  diagnostics->clear();
  runs->setRowCount(0);
  states_.clear();
  accept_warnings->setChecked(false);
  accept_warnings->setEnabled(false);
  const std::optional<parsers::LoadOptions> options = wizard_->loadOptions();
  std::vector<QString> extra;
  if (wizard_->sourcePage()->filesMode()) {
    // options.paths holds the folder; total_input_bytes walks it.
  } else if (!wizard_->sourcePage()->manifestMode()) {
    for (int row = 0; row < wizard_->sessionPage()->robot_table->rowCount(); ++row) {
      extra.push_back(
          wizard_->sessionPage()->robot_table->item(row, 0)->data(Qt::UserRole).toString());
    }
    extra.push_back(wizard_->sourcePage()->instance_edit->text());
  } else {
    // A manifest names files next to it; the folder's size is a fair upper bound.
    extra.push_back(QFileInfo(wizard_->sourcePage()->manifest_edit->text()).absolutePath());
  }
  total_bytes_ = total_input_bytes(*options, extra);
  progress->setRange(0, 1000);
  progress->setValue(0);
  cancel_button->setEnabled(true);
  status->setText(tr("Reading and checking files…"));

  job_ = std::make_shared<Job>();
  parsers::LoadOptions job_options = *options;
  std::shared_ptr<Job> job = job_;
  job_options.progress = [job](std::uint64_t bytes_done) {
    job->bytes_done = bytes_done;
    return !job->cancelled.load();
  };
  // The check of `preylab check`: every import rule, runs whose instance is already in the
  // study checked against it. Warnings are shown (accepting them is the page's choice) and
  // conflicts become the choices of the runs table.
  const core::StudyStore* store = wizard_->store();
  future_ = QtConcurrent::run([job, job_options, store] {
    usecases::CheckPolicy policy;
    policy.lenient = true;
    policy.conflicts = false;
    job->batch = usecases::check_inputs(job_options, store, policy).batch;
  });
  poll_->start();
  emit completeChanged();
}

void PreviewPage::finish() {
  poll_->stop();
  cancel_button->setEnabled(false);
  progress->setValue(1000);
  const bool was_cancelled = job_->cancelled.load();
  core::ImportBatch batch = std::move(job_->batch);
  job_.reset();

  // The same acceptance rule as `preylab import` (core/run_checks.hpp).
  const core::ImportAcceptance counts = core::accept_import(batch.diagnostics, true);
  const int errors = counts.errors;
  const int warnings = counts.warnings;
  // Grouped by rule: one parent per diagnostic code, in the order the codes first appear.
  diagnostics->clear();
  std::map<std::string, QTreeWidgetItem*> groups;
  for (const core::Diagnostic& d : batch.diagnostics) {
    const bool is_error = d.severity == core::Severity::error;
    const bool is_note = d.severity == core::Severity::note;
    QTreeWidgetItem*& group = groups[d.code];
    if (group == nullptr) {
      group = new QTreeWidgetItem(diagnostics);
      group->setFirstColumnSpanned(false);
      group->setData(0, Qt::UserRole, q(d.code));
    }
    QString where = q(d.where.file);
    if (d.where.line > 0)
      where += QStringLiteral(":%1").arg(d.where.line);
    if (d.where.column > 0)
      where += QStringLiteral(":%1").arg(d.where.column);
    auto* item = new QTreeWidgetItem(group);
    item->setText(0, is_error ? tr("error") : is_note ? tr("note") : tr("warning"));
    item->setForeground(0, is_error  ? QColor(0xB0, 0x20, 0x20)
                           : is_note ? QColor(0x50, 0x50, 0x50)
                                     : QColor(0x9A, 0x6A, 0x00));
    item->setText(1, where);
    item->setText(2, q(d.message));
    item->setToolTip(2, q(d.to_string()));
    item->setData(1, Qt::UserRole, q(d.where.file));
    item->setData(1, Qt::UserRole + 1, d.where.line);
  }
  for (auto& [code, group] : groups) {
    group->setText(0, q(code));
    group->setText(2, count_text(static_cast<std::size_t>(group->childCount()), "diagnostic"));
    QFont bold = group->font(0);
    bold.setBold(true);
    group->setFont(0, bold);
    group->setExpanded(true);
  }
  runs->setRowCount(static_cast<int>(batch.runs.size()));
  for (std::size_t i = 0; i < batch.runs.size(); ++i) {
    const core::Run& run = batch.runs[i];
    const int row = static_cast<int>(i);
    QString id = q(run.id.empty() ? core::run_key(run) : run.id);
    if (run.emulated)
      id += tr(" (emulated)");
    runs->setItem(row, 0, read_only_item(id));
    runs->setItem(row, 1, read_only_item(QString::number(run.robots.size())));
    runs->setItem(row, 2, read_only_item(QString::number(run.events.size())));
    QString run_status = q(core::to_string(run.status));
    if (!run.discard_reason.empty())
      run_status += QStringLiteral(": ") + q(run.discard_reason);
    runs->setItem(row, 3, read_only_item(run_status));
  }
  fillRunStates(batch);
  const bool has_errors = core::has_errors(batch.diagnostics);
  if (was_cancelled) {
    status->setText(
        tr("Reading was cancelled; nothing will be imported. Go Back and Next to "
           "read again."));
  } else if (has_errors) {
    status->setText(count_text(static_cast<std::size_t>(errors), "error") +
                    tr(" found: nothing can be imported until they are fixed."));
  } else if (batch.runs.empty()) {
    status->setText(tr("No run found in these files."));
  } else {
    status->setText(
        tr("%1 and %2 ready to import; %3; %4 (facts recorded with the runs, such as lost RCX "
           "records).")
            .arg(count_text(batch.runs.size(), "run"))
            .arg(count_text(batch.instances.size(), "instance"))
            .arg(count_text(static_cast<std::size_t>(warnings), "warning"))
            .arg(count_text(static_cast<std::size_t>(counts.notes), "note")));
  }
  const auto changed = std::count(states_.begin(), states_.end(), RunState::changed);
  const auto unchanged = std::count(states_.begin(), states_.end(), RunState::unchanged);
  if (!was_cancelled && !has_errors && (changed > 0 || unchanged > 0)) {
    status->setText(status->text() + QLatin1Char(' ') +
                    tr("%1 in the study already with the same content (left as they are); %2 from "
                       "the stored version: choose Skip or Replace for each.")
                        .arg(count_text(static_cast<std::size_t>(unchanged), "run is", "runs are"))
                        .arg(count_text(static_cast<std::size_t>(changed), "differs", "differ")));
  }
  accept_warnings->setEnabled(warnings > 0 && !has_errors);
  replace_changed->setEnabled(changed > 0);
  loaded_ = !was_cancelled;
  if (loaded_)
    wizard_->batch_ = std::move(batch);
  emit loadFinished();
  emit completeChanged();
}

void PreviewPage::fillRunStates(const core::ImportBatch& batch) {
  states_ = usecases::run_states(batch, wizard_->store());
  for (std::size_t i = 0; i < batch.runs.size(); ++i) {
    const int row = static_cast<int>(i);
    QString text = tr("new");
    if (states_[i] == RunState::repeated) {
      text = tr("duplicate: a second run with this key in these files");
    } else if (states_[i] == RunState::unchanged) {
      text = tr("duplicate: already in the study, unchanged");
    } else if (states_[i] == RunState::changed) {
      text = tr("conflict: the study holds this run with other content");
    }
    auto* item = read_only_item(text);
    if (states_[i] == RunState::changed || states_[i] == RunState::repeated)
      item->setForeground(QColor(0xB0, 0x20, 0x20));
    runs->setItem(row, 4, item);
    if (states_[i] == RunState::changed) {
      auto* choice = new QComboBox;
      choice->setObjectName(QStringLiteral("runChoice%1").arg(row));
      choice->addItem(tr("Skip (keep the stored run)"), static_cast<int>(Choice::skip));
      choice->addItem(tr("Replace (keep the old version)"), static_cast<int>(Choice::replace));
      choice->setCurrentIndex(replace_changed->isChecked() ? 1 : 0);
      runs->setCellWidget(row, 5, choice);
    } else {
      runs->setItem(
          row, 5,
          read_only_item(states_[i] == RunState::unchanged ? tr("left as is") : tr("import")));
    }
  }
}

PreviewPage::Choice PreviewPage::choiceAt(int row) const {
  if (auto* box = qobject_cast<QComboBox*>(runs->cellWidget(row, 5)))
    return static_cast<Choice>(box->currentData().toInt());
  return Choice::import;
}

void PreviewPage::setChoice(int row, Choice choice) {
  if (auto* box = qobject_cast<QComboBox*>(runs->cellWidget(row, 5)))
    box->setCurrentIndex(box->findData(static_cast<int>(choice)));
}

int PreviewPage::diagnosticCount() const {
  int count = 0;
  for (int i = 0; i < diagnostics->topLevelItemCount(); ++i)
    count += diagnostics->topLevelItem(i)->childCount();
  return count;
}

SourceViewer* PreviewPage::openDiagnostic(QTreeWidgetItem* item) {
  if (item == nullptr || item->parent() == nullptr)
    return nullptr;  // a rule's group row
  QString file = item->data(1, Qt::UserRole).toString();
  if (file.isEmpty())
    return nullptr;
  if (QFileInfo(file).isRelative() && wizard_->sourcePage()->manifestMode()) {
    // Manifest entries are relative to the manifest's folder.
    file = QFileInfo(wizard_->sourcePage()->manifest_edit->text()).absoluteDir().filePath(file);
  }
  auto* viewer = new SourceViewer(this);
  viewer->setAttribute(Qt::WA_DeleteOnClose);
  viewer->showFile(file, item->data(1, Qt::UserRole + 1).toInt());
  viewer->show();
  return viewer;
}

void PreviewPage::cleanupPage() {
  cancel();
  future_.waitForFinished();
  if (job_)
    finish();
  QWizardPage::cleanupPage();
}

bool PreviewPage::isComplete() const {
  if (!loaded_ || busy() || !wizard_->batch_)
    return false;
  const core::ImportBatch& batch = *wizard_->batch_;
  if (batch.runs.empty() && batch.instances.empty())
    return false;
  return core::accept_import(batch.diagnostics, accept_warnings->isChecked()).accepted();
}

// ---------------------------------------------------------------------------------------------
ResultPage::ResultPage(ImportWizard* wizard) : QWizardPage(wizard), wizard_(wizard) {
  setTitle(tr("Import"));
  setFinalPage(true);
  progress = new QProgressBar;
  progress->setObjectName(QStringLiteral("importProgress"));
  summary = new QLabel;
  summary->setObjectName(QStringLiteral("importSummary"));
  summary->setWordWrap(true);
  messages = new QPlainTextEdit;
  messages->setObjectName(QStringLiteral("importMessages"));
  messages->setReadOnly(true);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(progress);
  layout->addWidget(summary);
  layout->addWidget(messages, 1);
  poll_ = new QTimer(this);
  poll_->setInterval(50);
  connect(poll_, &QTimer::timeout, this, [this] {
    if (future_.isFinished())
      finish();
  });
}

ResultPage::~ResultPage() {
  future_.waitForFinished();
}

bool ResultPage::busy() const {
  return job_ != nullptr && !future_.isFinished();
}

void ResultPage::initializePage() {
  done_ = false;
  messages->clear();
  setTitle(tr("Importing…"));
  summary->setText(
      tr("Writing to the study in one transaction: either every run is stored or none is."));
  progress->setRange(0, 0);  // the transaction reports no progress: a busy indicator
  job_ = std::make_shared<Job>();
  std::shared_ptr<Job> job = job_;
  core::StudyStore* store = wizard_->store();
  core::ImportPolicy policy;
  wizard_->import_batch_ = wizard_->chosenBatch(&policy.replace);
  const core::ImportBatch* batch = &wizard_->import_batch_;  // kept by the wizard until done
  const std::string path = wizard_->studyPath().toStdString();
  future_ = QtConcurrent::run([job, store, batch, policy, path] {
    if (path.empty()) {
      job->result.emplace(store->import_batch(*batch, policy));
      return;
    }
    // The CLI's path: one transaction on a connection of its own (the window's stays open).
    auto into = core::StudyStore::import_into(path, *batch, policy);
    if (into.ok())
      job->result.emplace(std::move(into.value().report));
    else
      job->result.emplace(into.errors());
  });
  poll_->start();
  emit completeChanged();
}

void ResultPage::finish() {
  poll_->stop();
  progress->setRange(0, 1);
  progress->setValue(1);
  const core::Expected<core::ImportReport>& result = *job_->result;
  if (result.ok()) {
    const core::ImportReport& report = result.value();
    setTitle(tr("Imported"));
    summary->setText(
        tr("%1 added, %2 unchanged, %3 replaced; %4 added, %5 unchanged; %6 "
           "stored.")
            .arg(count_text(static_cast<std::size_t>(report.runs_added), "run"))
            .arg(report.runs_unchanged)
            .arg(report.runs_replaced)
            .arg(count_text(static_cast<std::size_t>(report.instances_added), "instance"))
            .arg(report.instances_unchanged)
            .arg(count_text(static_cast<std::size_t>(report.files_stored), "raw file")));
    for (const std::string& line : report.messages)
      messages->appendPlainText(q(line));
    wizard_->report_ = report;
    emit wizard_->studyChanged();
  } else {
    setTitle(tr("Nothing was imported"));
    summary->setText(tr("The study refused the batch; it is unchanged."));
    for (const core::Diagnostic& d : result.errors())
      messages->appendPlainText(q(d.to_string()));
  }
  job_.reset();
  done_ = true;
  emit importFinished(result.ok());
  emit completeChanged();
}

bool ResultPage::isComplete() const {
  return done_;
}

// ---------------------------------------------------------------------------------------------
ImportWizard::ImportWizard(core::StudyStore* store, QWidget* parent)
    : QWizard(parent), store_(store) {
  setWindowTitle(tr("Import a lab session"));
  setObjectName(QStringLiteral("importWizard"));
  setWizardStyle(QWizard::ClassicStyle);
  setOption(QWizard::NoBackButtonOnLastPage, true);
  setOption(QWizard::NoCancelButtonOnLastPage, true);
  source_page_ = new SourcePage(this);
  session_page_ = new SessionPage(this);
  preview_page_ = new PreviewPage(this);
  result_page_ = new ResultPage(this);
  setPage(kSourcePage, source_page_);
  setPage(kSessionPage, session_page_);
  setPage(kPreviewPage, preview_page_);
  setPage(kResultPage, result_page_);
  setStartId(kSourcePage);
  resize(1000, 680);
}

ImportWizard::~ImportWizard() = default;

core::ImportBatch ImportWizard::chosenBatch(bool* replace) const {
  core::ImportBatch chosen;
  *replace = false;
  if (!batch_)
    return chosen;
  chosen.files = batch_->files;
  chosen.instances = batch_->instances;
  chosen.diagnostics = batch_->diagnostics;
  for (std::size_t i = 0; i < batch_->runs.size(); ++i) {
    const PreviewPage::Choice choice = preview_page_->choiceAt(static_cast<int>(i));
    if (choice == PreviewPage::Choice::skip)
      continue;
    *replace = *replace || choice == PreviewPage::Choice::replace;
    chosen.runs.push_back(batch_->runs[i]);
  }
  return chosen;
}

std::optional<parsers::LoadOptions> ImportWizard::loadOptions() const {
  parsers::LoadOptions options;
  if (source_page_->filesMode()) {
    options.paths.push_back(
        QFileInfo(source_page_->folder_edit->text()).absoluteFilePath().toStdString());
    return options;
  }
  if (source_page_->manifestMode()) {
    options.manifests.push_back(
        QFileInfo(source_page_->manifest_edit->text()).absoluteFilePath().toStdString());
    return options;
  }
  // The run described in the wizard is a lab session in memory: written as a manifest text and
  // read by the same code as `preylab import --manifest`, with no temporary file.
  usecases::add_memory_sessions(options, {session_page_->session()});
  return options;
}

int ImportWizard::importedRuns() const {
  return report_ ? report_->runs_added + report_->runs_replaced : 0;
}

void ImportWizard::reject() {
  if (result_page_->busy()) {
    QMessageBox::information(this, windowTitle(),
                             tr("The import transaction is finishing; the wizard closes when it "
                                "is done."));
    return;
  }
  preview_page_->cancel();
  QWizard::reject();
}

}  // namespace preylab::gui
