// load_inputs / assemble_lab_run over the fixture session and small temp folders.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/run_checks.hpp"
#include "core/sha256.hpp"
#include "core/study_store.hpp"
#include "parsers/load_inputs.hpp"
#include "test_support.hpp"

namespace preylab::parsers {
namespace {

namespace fs = std::filesystem;
using namespace preylab::parsers::testing;

const std::string kFixtures = PREYLAB_PARSERS_FIXTURES;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A fresh folder with a copy of the fixture session, removed at the end of the test.
class LoadInputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device device;
    dir_ = fs::temp_directory_path() / ("preylab-parsers-test-" + std::to_string(device()));
    fs::create_directories(dir_ / "session");
    for (const auto& entry : fs::directory_iterator(fs::path(kFixtures) / "session")) {
      fs::copy_file(entry.path(), dir_ / "session" / entry.path().filename());
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& relative) const { return (dir_ / relative).string(); }
  void write(const std::string& relative, const std::string& text) const {
    fs::create_directories((dir_ / relative).parent_path());
    std::ofstream(dir_ / relative, std::ios::binary) << text;
  }
  std::string instance_hash() const {
    std::ifstream in(dir_ / "session/p0.01-s0001.instance");
    return parse_instance(in, "i")->content_hash;
  }

  fs::path dir_;
};

TEST_F(LoadInputsTest, FixtureSessionBecomesOneEmulatedRealRun) {
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  ASSERT_FALSE(core::has_errors(batch.diagnostics)) << all_messages(batch.diagnostics);
  EXPECT_TRUE(batch.diagnostics.empty()) << all_messages(batch.diagnostics);
  ASSERT_EQ(batch.runs.size(), 1u);
  ASSERT_EQ(batch.instances.size(), 1u);
  EXPECT_EQ(batch.files.size(), 4u);  // manifest, instance and two RCX downloads read once each
  const auto& run = batch.runs[0];
  EXPECT_EQ(run.source, core::RunSource::real);
  EXPECT_TRUE(run.emulated);
  EXPECT_EQ(run.setup, (core::Setup{2, 0.01}));
  EXPECT_EQ(run.strategy, "labella");
  EXPECT_EQ(run.parameter_kind, core::ParameterKind::leave_probability_per_s);
  EXPECT_EQ(run.instance_id, "p0.01-s0001");
  EXPECT_EQ(run.instance_hash, batch.instances[0].content_hash);
  EXPECT_EQ(run.session_date, "2005-03-14");
  EXPECT_EQ(run.operator_name, "lab operator");
  EXPECT_EQ(run.notes, "emulated fixture");
  EXPECT_EQ(run.run_index, 1);
  EXPECT_FALSE(run.seed.has_value());
  ASSERT_EQ(run.robots.size(), 2u);
  // 6 + 5 records in robot1.rcx / robot2.rcx, merged and sorted by (t_ms, robot).
  ASSERT_EQ(run.events.size(), 11u);
  EXPECT_EQ(run.events[0].t_ms, 0);
  EXPECT_EQ(run.events[0].robot, 1);
  EXPECT_EQ(run.events[1].robot, 2);
  for (std::size_t i = 1; i < run.events.size(); ++i)
    EXPECT_LE(run.events[i - 1].t_ms, run.events[i].t_ms);
  EXPECT_DOUBLE_EQ(run.events[0].value, 0.033);  // 330 / SCALE 10000 in robot1.rcx
  ASSERT_EQ(run.provenance.files.size(), 4u);
  EXPECT_EQ(run.provenance.files[0].format, "manifest");
  EXPECT_EQ(run.provenance.files[1].format, "instance");
  EXPECT_EQ(run.provenance.files[2].format, "rcx");
  EXPECT_EQ(run.provenance.files[2].sha256,
            core::sha256_hex(read_text(dir_ / "session/robot1.rcx")));
  EXPECT_EQ(run.provenance.files[2].size_bytes,
            static_cast<std::int64_t>(fs::file_size(dir_ / "session/robot1.rcx")));
  EXPECT_EQ(run.provenance.importer_version.rfind("preylab ", 0), 0u);
  EXPECT_NE(run.provenance.importer_version.find("(git "), std::string::npos);
  EXPECT_EQ(run.id, core::run_key(run));
}

// "-" is stdin: the caller's bytes, kept under stdin_name, against whose folder a manifest's
// relative paths are resolved.
TEST_F(LoadInputsTest, ManifestFromStdinUnderItsName) {
  LoadOptions options;
  options.manifests = {kStdinPath};
  options.stdin_bytes = read_text(dir_ / "session/session.toml");
  options.stdin_name = path("session/session.toml");
  const auto batch = load_inputs(options);
  ASSERT_FALSE(core::has_errors(batch.diagnostics)) << all_messages(batch.diagnostics);
  ASSERT_EQ(batch.runs.size(), 1u);
  EXPECT_EQ(batch.files.size(), 4u);
  EXPECT_EQ(batch.files[0].path, options.stdin_name);
  EXPECT_EQ(batch.files[0].format, "manifest");
  EXPECT_EQ(batch.files[0].bytes, *options.stdin_bytes);
  EXPECT_EQ(batch.files[0].sha256, core::sha256_hex(*options.stdin_bytes));
  EXPECT_EQ(batch.runs[0].provenance.files[0].path, options.stdin_name);
}

TEST_F(LoadInputsTest, StdinErrorsNameStdinAndALine) {
  // Without a name the manifest's files are looked for in the current folder: not there.
  LoadOptions manifest;
  manifest.manifests = {kStdinPath};
  manifest.stdin_bytes = read_text(dir_ / "session/session.toml");
  const auto unresolved = load_inputs(manifest);
  const auto* missing = find_diagnostic(unresolved.diagnostics, "missing-file");
  ASSERT_NE(missing, nullptr) << all_messages(unresolved.diagnostics);
  EXPECT_EQ(missing->where.file, "<stdin>");
  EXPECT_GT(missing->where.line, 0);

  std::string instance = read_text(dir_ / "session/p0.01-s0001.instance");
  instance.replace(instance.find("prey_probability 0.01"), 20, "prey_probability high");
  LoadOptions options;
  options.paths = {kStdinPath};
  options.stdin_bytes = instance;
  const auto batch = load_inputs(options);
  ASSERT_TRUE(core::has_errors(batch.diagnostics));
  for (const auto& d : batch.diagnostics)
    EXPECT_EQ(d.where.file, "<stdin>") << d.to_string();
  EXPECT_EQ(batch.diagnostics.front().where.line, 3) << all_messages(batch.diagnostics);
  EXPECT_EQ(batch.diagnostics.front().to_string().rfind("<stdin>:3:", 0), 0u)
      << batch.diagnostics.front().to_string();

  LoadOptions unread;  // "-" given but nothing read: an error, never an empty file
  unread.paths = {kStdinPath};
  EXPECT_TRUE(has_error(load_inputs(unread).diagnostics, "missing-file"));
}

TEST_F(LoadInputsTest, ManifestFoundInAWalkedFolderCountsToo) {
  LoadOptions options;
  options.paths = {path("session")};
  const auto batch = load_inputs(options);
  ASSERT_FALSE(core::has_errors(batch.diagnostics)) << all_messages(batch.diagnostics);
  EXPECT_EQ(batch.runs.size(), 1u);
  EXPECT_EQ(batch.files.size(), 4u);
  EXPECT_FALSE(has_warning(batch.diagnostics, "duplicate-input"));
  // Folder order is sorted: p0.01-s0001.instance, robot1.rcx, robot2.rcx, session.toml.
  EXPECT_EQ(fs::path(batch.files[0].path).filename(), "p0.01-s0001.instance");
  EXPECT_EQ(fs::path(batch.files[3].path).filename(), "session.toml");
}

TEST_F(LoadInputsTest, WrongRobotCountAgainstTheManifest) {
  std::string manifest = read_text(dir_ / "session/session.toml");
  manifest = manifest.substr(0, manifest.rfind("[[runs.robots]]"));  // drop robot 2
  write("session/session.toml", manifest);
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  options.paths = {path("session/robot1.rcx")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "robot-count")) << all_messages(batch.diagnostics);
  EXPECT_TRUE(batch.runs.empty());
  EXPECT_EQ(find_diagnostic(batch.diagnostics, "robot-count")->where.line, 9);  // the [[runs]] line
}

TEST_F(LoadInputsTest, RobotIdInTheRcxFileMustMatchTheManifest) {
  std::string rcx = read_text(dir_ / "session/robot2.rcx");
  rcx.replace(rcx.find("ROBOT 2"), 7, "ROBOT 5");
  write("session/robot2.rcx", rcx);
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  const auto* d = find_diagnostic(batch.diagnostics, "robot-mismatch");
  ASSERT_NE(d, nullptr) << all_messages(batch.diagnostics);
  EXPECT_EQ(d->severity, core::Severity::error);
  EXPECT_EQ(fs::path(d->where.file).filename(), "robot2.rcx");
  EXPECT_EQ(d->where.line, 2);
  EXPECT_NE(d->message.find("session.toml:22"), std::string::npos)
      << d->message;  // robot 2's table
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, SimlogInstanceHashMustMatchTheInstanceInTheBatch) {
  write("sim/run.simlog", simlog_with_events("0 1 L\n", "end 1\n"));  // hash "aaa...a"
  LoadOptions options;
  options.paths = {path("session/p0.01-s0001.instance"), path("sim/run.simlog")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "instance-hash-mismatch"))
      << all_messages(batch.diagnostics);
  EXPECT_TRUE(batch.runs.empty());

  // With the right hash the run is accepted and its provenance names both files.
  std::string good = simlog_with_events("0 1 L\n", "end 1\n");
  good.replace(good.find(std::string(64, 'a')), 64, instance_hash());
  write("sim/run.simlog", good);
  const auto fixed = load_inputs(options);
  ASSERT_FALSE(core::has_errors(fixed.diagnostics)) << all_messages(fixed.diagnostics);
  ASSERT_EQ(fixed.runs.size(), 1u);
  EXPECT_EQ(fixed.runs[0].source, core::RunSource::sim);
  ASSERT_EQ(fixed.runs[0].provenance.files.size(), 2u);
  EXPECT_EQ(fixed.runs[0].provenance.files[1].format, "instance");
}

TEST_F(LoadInputsTest, EmptyFileAndBinaryJunkAreRejected) {
  write("in/empty.simlog", "");
  write("in/junk.bin", std::string("\x7f"
                                   "ELF\x02\x01\x01\x00\x00\x00\xff\xfe",
                                   13));
  LoadOptions options;
  options.paths = {path("in")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "empty-file")) << all_messages(batch.diagnostics);
  const auto* junk = find_diagnostic(batch.diagnostics, "unknown-format");
  ASSERT_NE(junk, nullptr);
  EXPECT_EQ(fs::path(junk->where.file).filename(), "junk.bin");
}

TEST_F(LoadInputsTest, AJobArrayWorkFolderInAWalkedFolderIsSkipped) {
  write("out/slurm/.preylab-not-input", "marker\n");
  write("out/slurm/simulate.sh", "#!/bin/bash\nsrun preylab simulate\n");
  write("out/slurm/logs/task-1.out", "done\n");
  write("out/junk.txt", "not a preylab format\n");
  LoadOptions options;
  options.paths = {path("out")};
  const auto batch = load_inputs(options);
  for (const auto& d : batch.diagnostics)
    EXPECT_EQ(d.where.file.find("/slurm/"), std::string::npos) << d.where.file;
  const auto* junk = find_diagnostic(batch.diagnostics, "unknown-format");
  ASSERT_NE(junk, nullptr);  // the rest of the folder is still read
  EXPECT_EQ(fs::path(junk->where.file).filename(), "junk.txt");
}

TEST_F(LoadInputsTest, DuplicatedInputIsReadOnceWithAWarning) {
  std::string good = simlog_with_events("0 1 L\n", "end 1\n");
  good.replace(good.find(std::string(64, 'a')), 64, instance_hash());
  write("sim/run.simlog", good);
  LoadOptions options;
  options.paths = {path("sim/run.simlog"), path("sim/../sim/run.simlog"),
                   path("session/p0.01-s0001.instance")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_warning(batch.diagnostics, "duplicate-input")) << all_messages(batch.diagnostics);
  EXPECT_FALSE(core::has_errors(batch.diagnostics));
  EXPECT_EQ(batch.runs.size(), 1u);
  EXPECT_EQ(batch.files.size(), 2u);
}

TEST_F(LoadInputsTest, RcxFileWithoutAManifestIsAnError) {
  LoadOptions options;
  options.paths = {path("session/robot1.rcx")};
  const auto batch = load_inputs(options);
  const auto* d = find_diagnostic(batch.diagnostics, "unreferenced-rcx");
  ASSERT_NE(d, nullptr) << all_messages(batch.diagnostics);
  EXPECT_NE(d->message.find("robot1.rcx"), std::string::npos);
}

TEST_F(LoadInputsTest, MissingInstanceOfAManifestRunIsAnError) {
  fs::remove(dir_ / "session/p0.01-s0001.instance");
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "missing-file")) << all_messages(batch.diagnostics);
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, RcxNotesAreKeptInTheAssembledRun) {
  std::string rcx = read_text(dir_ / "session/robot2.rcx");
  rcx.replace(rcx.find("END 5 OK"), 8, "END 5 FULL");
  write("session/robot2.rcx", rcx);
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  ASSERT_FALSE(core::has_errors(batch.diagnostics)) << all_messages(batch.diagnostics);
  ASSERT_EQ(batch.runs.size(), 1u);
  ASSERT_EQ(batch.runs[0].warnings.size(), 1u);
  EXPECT_EQ(batch.runs[0].warnings[0].code, "log-full");
  EXPECT_EQ(batch.runs[0].warnings[0].severity, core::Severity::note);
  EXPECT_TRUE(has_note(batch.diagnostics, "log-full"));
  EXPECT_TRUE(core::accept_import(batch.diagnostics, /*lenient=*/false).accepted());
}

TEST_F(LoadInputsTest, CsvRunsTakeTheirInstanceFromTheBatch) {
  write("csv/other.csv",
        "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,seed,"
        "duration_s,t_ms,"
        "robot,event,value\n"
        "a,sim,2,0.01,li,NA,p0.01-s0001,5,3600,0,1,left_nest,NA\n"
        "b,sim,2,0.01,li,NA,p0.01-s0009,5,3600,0,1,left_nest,NA\n");
  LoadOptions options;
  options.paths = {path("csv/other.csv"), path("session/p0.01-s0001.instance")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "instance-missing"));  // run b: p0.01-s0009 absent
  ASSERT_EQ(batch.runs.size(), 1u);
  EXPECT_EQ(batch.runs[0].instance_hash, instance_hash());
  EXPECT_EQ(batch.runs[0].parameters.at("source_run_id"), "a");
}

// ---- Semantic and file rules reported by load_inputs (docs/formats.md, "Semantic rules") ----

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos)
    text.replace(at, from.size(), to);
  return text;
}

TEST_F(LoadInputsTest, ProgramOnTheBrickMustBeTheManifestStrategy) {
  write("session/robot2.rcx",
        replaced(read_text(dir_ / "session/robot2.rcx"), "PROGRAM labella", "PROGRAM li"));
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  const auto* d = find_diagnostic(batch.diagnostics, "program-mismatch");
  ASSERT_NE(d, nullptr) << all_messages(batch.diagnostics);
  EXPECT_EQ(d->severity, core::Severity::error);
  EXPECT_EQ(d->where.file, path("session/robot2.rcx"));
  EXPECT_EQ(d->where.line, 3);
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, OneRcxFileServesOneRobotOfOneRun) {
  // A second run reuses robot 1's and robot 2's downloads.
  const std::string manifest = read_text(dir_ / "session/session.toml");
  const auto runs_at = manifest.find("[[runs]]");
  ASSERT_NE(runs_at, std::string::npos);
  write("session/session.toml",
        manifest + "\n" + replaced(manifest.substr(runs_at), "run_index = 1", "run_index = 2"));
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  const auto* d = find_diagnostic(batch.diagnostics, "rcx-reused");
  ASSERT_NE(d, nullptr) << all_messages(batch.diagnostics);
  EXPECT_EQ(d->where.file, path("session/session.toml"));
  EXPECT_GT(d->where.line, 20);  // the second run's robot table
  EXPECT_NE(d->message.find("already used at"), std::string::npos) << d->message;
  EXPECT_FALSE(core::accept_import(batch.diagnostics, true).accepted());
}

TEST_F(LoadInputsTest, SpecialFilesAreRefusedWithoutBlocking) {
  const std::string fifo = path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  LoadOptions options;
  options.paths = {fifo, "/dev/null"};
  auto batch = load_inputs(options);  // would block forever reading the FIFO
  const auto refused =
      std::count_if(batch.diagnostics.begin(), batch.diagnostics.end(),
                    [](const core::Diagnostic& d) { return d.code == "not-a-regular-file"; });
  // Some containers bind-mount a regular empty file over /dev/null: then only the FIFO counts.
  struct stat null_status {};
  const bool null_is_device =
      ::stat("/dev/null", &null_status) == 0 && S_ISCHR(null_status.st_mode);
  EXPECT_EQ(refused, null_is_device ? 2 : 1) << all_messages(batch.diagnostics);

  // A manifest naming a folder or a FIFO as a robot's download.
  fs::create_directories(dir_ / "session/robot2-folder");
  write("session/session.toml",
        replaced(read_text(dir_ / "session/session.toml"), "\"robot2.rcx\"", "\"robot2-folder\""));
  options = {};
  options.manifests = {path("session/session.toml")};
  batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "not-a-regular-file"))
      << all_messages(batch.diagnostics);
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, FileNamesMustBeUtf8) {
  write("sim/bad\xFF.simlog", simlog_with_events("0 1 L\n", "end 1\n"));
  LoadOptions options;
  options.paths = {path("sim")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "path-invalid-utf8")) << all_messages(batch.diagnostics);
  for (const auto& d : batch.diagnostics)
    EXPECT_TRUE(core::is_valid_utf8(d.to_string())) << "diagnostics are printable UTF-8";
}

TEST_F(LoadInputsTest, TextMustBeUtf8AtFileLineColumn) {
  write("sim/run.simlog", replaced(simlog_with_events("0 1 L\n", "end 1\n"), "strategy labella",
                                   "strategy lab\xC3(ella"));
  LoadOptions options;
  options.paths = {path("sim/run.simlog")};
  const auto batch = load_inputs(options);
  const auto* d = find_diagnostic(batch.diagnostics, "text-invalid-utf8");
  ASSERT_NE(d, nullptr) << all_messages(batch.diagnostics);
  EXPECT_EQ(d->severity, core::Severity::error);
  EXPECT_EQ(d->where.line, 3);
  EXPECT_EQ(d->where.column, 13);
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, NegativeSecondsAreNotMilliseconds) {
  write("sim/run.simlog",
        replaced(simlog_with_events("0 1 L\n", "end 1\n"), "duration_s 3600", "duration_s -0.5"));
  LoadOptions options;
  options.paths = {path("sim/run.simlog")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(core::has_errors(batch.diagnostics));
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, SemanticFindingsNameTheEventsLine) {
  // Line 11 is "events"; the event at 4000 s (past the 3600 s run) is on line 13.
  write("sim/run.simlog", replaced(simlog_with_events("0 1 L\n4000000 1 B\n", "end 2\n"),
                                   std::string(64, 'a'), instance_hash()));
  LoadOptions options;
  options.paths = {path("session/p0.01-s0001.instance"), path("sim/run.simlog")};
  const auto batch = load_inputs(options);
  const auto* d = find_diagnostic(batch.diagnostics, "event-after-end");
  ASSERT_NE(d, nullptr) << all_messages(batch.diagnostics);
  EXPECT_EQ(d->where.file, path("sim/run.simlog"));
  EXPECT_EQ(d->where.line, 13);
  EXPECT_TRUE(batch.runs.empty());
}

TEST_F(LoadInputsTest, RunsAreCheckedAgainstAStoredInstance) {
  // The instance is not among the inputs but in the study: the run is checked against it.
  std::ifstream in(dir_ / "session/p0.01-s0001.instance");
  const core::Instance stored = parse_instance(in, "i").value();
  write("sim/run.simlog", replaced(replaced(simlog_with_events("0 1 L\n", "end 1\n"),
                                            std::string(64, 'a'), instance_hash()),
                                   "prey_probability 0.01", "prey_probability 0.02"));
  LoadOptions options;
  options.paths = {path("sim/run.simlog")};
  auto batch = load_inputs(options);
  EXPECT_TRUE(has_error(batch.diagnostics, "instance-missing")) << all_messages(batch.diagnostics);
  options.stored_instance = [&](const std::string& id) -> std::optional<core::Instance> {
    if (id == stored.id)
      return stored;
    return std::nullopt;
  };
  batch = load_inputs(options);
  EXPECT_FALSE(has_error(batch.diagnostics, "instance-missing"));
  EXPECT_TRUE(has_error(batch.diagnostics, "setup-mismatch")) << all_messages(batch.diagnostics);
}

TEST_F(LoadInputsTest, AFileReachedThroughAManifestIsNeverQuoted) {
  write("secret.txt", "TOPSECRET: the first line of some other file\n");
  write("session/session.toml",
        replaced(read_text(dir_ / "session/session.toml"), "\"robot2.rcx\"", "\"../secret.txt\""));
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  EXPECT_TRUE(core::has_errors(batch.diagnostics));
  for (const auto& d : batch.diagnostics)
    EXPECT_EQ(d.to_string().find("TOPSECRET"), std::string::npos) << d.to_string();
}

TEST_F(LoadInputsTest, LostRecordsAreANoteAndPassStrict) {
  // Record 3 of robot 2 was lost in the download.
  write("session/robot2.rcx",
        replaced(read_text(dir_ / "session/robot2.rcx"), "3 231000 4 0\n", ""));
  LoadOptions options;
  options.manifests = {path("session/session.toml")};
  const auto batch = load_inputs(options);
  ASSERT_TRUE(has_note(batch.diagnostics, "sequence-gap")) << all_messages(batch.diagnostics);
  EXPECT_TRUE(core::accept_import(batch.diagnostics, /*lenient=*/false).accepted())
      << all_messages(batch.diagnostics);
  ASSERT_EQ(batch.runs.size(), 1u);
  ASSERT_EQ(batch.runs[0].robots.size(), 2u);
  EXPECT_FALSE(batch.runs[0].robots[0].records_lost);
  EXPECT_TRUE(batch.runs[0].robots[1].records_lost);
  EXPECT_TRUE(std::any_of(batch.runs[0].warnings.begin(), batch.runs[0].warnings.end(),
                          [](const auto& w) { return w.code == "sequence-gap"; }));
}

TEST(AssembleLabRun, ChecksCountsIdsAndSortsEvents) {
  LabSession session;
  session.date = "2005-03-14";
  session.emulated = false;
  LabRun run;
  run.setup = {2, 0.01};
  run.strategy = "alliance";
  run.line = 9;
  run.robots = {{1, "a.rcx", 19}, {2, "b.rcx", 23}};
  core::Instance instance;
  instance.id = "i";
  instance.prey_probability = 0.01;
  instance.duration_ms = 3'600'000;
  RcxDownload a;
  a.robot = 1;
  a.program = "alliance";
  a.parameter_scale = 10;
  a.records = {{1, 500, 1, 0}, {2, 900, 6, 2280}};
  RcxDownload b;
  b.robot = 2;
  b.program = "alliance";
  b.records = {{1, 500, 1, 0}, {2, 100, 5, 0}};
  auto result = assemble_lab_run(session, run, instance, {a, b}, "m.toml");
  ASSERT_TRUE(result.ok()) << all_messages(result.diagnostics());
  EXPECT_EQ(result->source, core::RunSource::real);
  EXPECT_FALSE(result->emulated);
  EXPECT_EQ(result->parameter_kind, core::ParameterKind::rest_time_s);
  ASSERT_EQ(result->events.size(), 4u);
  EXPECT_EQ(result->events[0].t_ms, 100);
  EXPECT_EQ(result->events[1].robot, 1);             // (500, 1) before (500, 2)
  EXPECT_DOUBLE_EQ(result->events[3].value, 228.0);  // 2280 / SCALE 10 seconds

  auto too_few = assemble_lab_run(session, run, instance, {a}, "m.toml");
  EXPECT_TRUE(has_error(too_few.diagnostics(), "robot-count"));
  b.robot = 3;
  auto wrong = assemble_lab_run(session, run, instance, {a, b}, "m.toml");
  EXPECT_TRUE(has_error(wrong.diagnostics(), "robot-mismatch"));
}

// A file above LoadOptions::stream_above_bytes is parsed as it is read (its bytes never held
// whole), stored byte for byte by copying it again, and refused when it changed in between.
TEST_F(LoadInputsTest, LargeFileIsParsedAsReadAndStoredByteForByte) {
  std::string text = simlog_with_events("0 1 L\n13000 1 G 0\n14000 1 D 0\n15000 1 B\n", "end 4\n");
  text.replace(text.find(std::string(64, 'a')), 64, instance_hash());
  write("sim/run.simlog", text);
  LoadOptions options;
  options.paths = {path("session/p0.01-s0001.instance"), path("sim/run.simlog")};
  const auto in_memory = load_inputs(options);
  options.stream_above_bytes = 0;  // every file is streamed
  const auto streamed = load_inputs(options);
  ASSERT_FALSE(core::has_errors(streamed.diagnostics)) << all_messages(streamed.diagnostics);
  ASSERT_EQ(streamed.runs.size(), 1u);
  ASSERT_EQ(in_memory.runs.size(), 1u);
  EXPECT_EQ(streamed.runs[0].events.size(), in_memory.runs[0].events.size());
  ASSERT_EQ(streamed.files.size(), 2u);
  const core::RawFile& log = streamed.files[1];
  EXPECT_TRUE(log.bytes.empty());
  EXPECT_EQ(log.stream_from, path("sim/run.simlog"));
  EXPECT_EQ(log.size(), static_cast<std::int64_t>(text.size()));
  EXPECT_EQ(log.sha256, core::sha256_hex(text));
  EXPECT_EQ(streamed.runs[0].provenance.files[0].sha256, core::sha256_hex(text));

  const std::string study = path("study.db");
  {
    auto imported = core::StudyStore::import_into(study, streamed, core::ImportPolicy{});
    ASSERT_TRUE(imported.ok()) << imported.errors().front().to_string();
    bool found = false;
    for (const auto& raw : imported->store->raw_files())
      found = found || (raw.path == path("sim/run.simlog") && raw.bytes == text);
    EXPECT_TRUE(found);
    EXPECT_EQ(imported->store->content_hash(), [&] {
      const std::string other = path("memory.db");
      auto again = core::StudyStore::import_into(other, in_memory, core::ImportPolicy{});
      return again.ok() ? again->store->content_hash() : std::string("failed");
    }());
  }

  // Changed on disk between parsing and storing (same size): refused, no study created.
  const auto changed_later = load_inputs(options);
  std::string changed = text;
  changed[changed.find("status valid")] = 'S';
  write("sim/run.simlog", changed);
  const std::string fresh = path("fresh.db");
  auto refused = core::StudyStore::import_into(fresh, changed_later, core::ImportPolicy{});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.errors().front().code, "raw-file-changed")
      << refused.errors().front().to_string();
  EXPECT_FALSE(fs::exists(fresh));
}

}  // namespace
}  // namespace preylab::parsers
