// load_inputs / assemble_lab_run over the fixture session and small temp folders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/sha256.hpp"
#include "core/run_checks.hpp"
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
    return parse_instance(in, "i").value->content_hash;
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
  EXPECT_TRUE(core::accept_import(batch.diagnostics, /*lenient=*/false).accepted);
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
  ASSERT_TRUE(result.ok()) << all_messages(result.diagnostics);
  EXPECT_EQ(result.value->source, core::RunSource::real);
  EXPECT_FALSE(result.value->emulated);
  EXPECT_EQ(result.value->parameter_kind, core::ParameterKind::rest_time_s);
  ASSERT_EQ(result.value->events.size(), 4u);
  EXPECT_EQ(result.value->events[0].t_ms, 100);
  EXPECT_EQ(result.value->events[1].robot, 1);             // (500, 1) before (500, 2)
  EXPECT_DOUBLE_EQ(result.value->events[3].value, 228.0);  // 2280 / SCALE 10 seconds

  auto too_few = assemble_lab_run(session, run, instance, {a}, "m.toml");
  EXPECT_TRUE(has_error(too_few.diagnostics, "robot-count"));
  b.robot = 3;
  auto wrong = assemble_lab_run(session, run, instance, {a, b}, "m.toml");
  EXPECT_TRUE(has_error(wrong.diagnostics, "robot-mismatch"));
}

}  // namespace
}  // namespace preylab::parsers
