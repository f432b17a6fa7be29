// usecases::check_inputs and import_inputs (`preylab check`, `preylab import`, the import
// wizard): the check writes nothing and says what an import would refuse, also against a study;
// a lab session given in memory imports like its manifest file.
#include "usecases/check_inputs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/study_store.hpp"
#include "parsers/formats.hpp"
#include "usecases/import_inputs.hpp"

namespace preylab::usecases {
namespace {

namespace fs = std::filesystem;

// The emulated two-robot lab session of the parser tests (one run, its instance).
const fs::path kSession = fs::path(PREYLAB_SOURCE_DIR) / "tests/parsers/fixtures/session";

class CheckInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("preylab-check-inputs-" +
               std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
    fs::copy(kSession, folder_ / "session");
    study_ = (folder_ / "s.db").string();
  }
  void TearDown() override { fs::remove_all(folder_); }

  parsers::LoadOptions session_inputs() const {
    parsers::LoadOptions load;
    load.manifests = {(folder_ / "session/session.toml").string()};
    return load;
  }
  void import_session() const {
    ImportOptions options;
    options.study = study_;
    options.load = session_inputs();
    auto outcome = import_inputs(std::move(options));
    ASSERT_TRUE(outcome.ok());
    ASSERT_TRUE(outcome->stored && outcome->stored->ok());
    ASSERT_EQ(outcome->stored->value().runs_added, 1);
  }
  void replace_in(const std::string& file, const std::string& from, const std::string& to) const {
    const fs::path path = folder_ / "session" / file;
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    ASSERT_NE(s.find(from), std::string::npos) << from;
    s.replace(s.find(from), from.size(), to);
    std::ofstream(path) << s;
  }
  std::unique_ptr<core::StudyStore> open_study() const {
    auto opened = core::StudyStore::open(study_, core::StudyStore::OpenMode::existing_only);
    EXPECT_TRUE(opened.ok());
    return opened.ok() ? std::move(opened.value()) : nullptr;
  }

  fs::path folder_;
  std::string study_;
};

bool has_code(const core::ImportBatch& batch, const std::string& code) {
  for (const auto& d : batch.diagnostics) {
    if (d.code == code && d.severity == core::Severity::error)
      return true;
  }
  return false;
}

TEST_F(CheckInputs, WithoutAStudyItAcceptsTheSessionAndWritesNothing) {
  const CheckResult result = check_inputs(session_inputs(), nullptr, {});
  EXPECT_TRUE(result.acceptance.accepted());
  EXPECT_EQ(result.batch.runs.size(), 1u);
  ASSERT_EQ(result.run_states.size(), 1u);
  EXPECT_EQ(result.run_states[0], RunState::new_run);
  EXPECT_FALSE(fs::exists(study_));
}

TEST_F(CheckInputs, ABrokenTrialIsRefusedByItsRule) {
  // Robot 1's return (record 6, 91 s) becomes a second leave: a leave without return.
  replace_in("robot1.rcx", "6 91000 5 0", "6 91000 1 0");
  const CheckResult result = check_inputs(session_inputs(), nullptr, {});
  EXPECT_FALSE(result.acceptance.accepted());
  EXPECT_TRUE(has_code(result.batch, "leave-while-out"));
}

TEST_F(CheckInputs, AgainstTheStudyTheSameSessionIsUnchanged) {
  import_session();
  const auto study = open_study();
  const CheckResult result = check_inputs(session_inputs(), study.get(), {});
  EXPECT_TRUE(result.acceptance.accepted());
  ASSERT_EQ(result.run_states.size(), 1u);
  EXPECT_EQ(result.run_states[0], RunState::unchanged);
  EXPECT_EQ(result.conflicts, 0);
}

TEST_F(CheckInputs, AgainstTheStudyOtherContentIsAConflictUnlessReplaced) {
  import_session();
  // One more parameter update after robot 2's return at 260 s.
  replace_in("robot2.rcx", "END 5 OK", "6 261000 6 400\nEND 6 OK");
  const auto study = open_study();
  CheckResult result = check_inputs(session_inputs(), study.get(), {});
  ASSERT_EQ(result.run_states.size(), 1u);
  EXPECT_EQ(result.run_states[0], RunState::changed);
  EXPECT_TRUE(has_code(result.batch, "run-conflict"));
  EXPECT_FALSE(result.acceptance.accepted());
  CheckPolicy replace;
  replace.replace = true;
  result = check_inputs(session_inputs(), study.get(), replace);
  EXPECT_TRUE(result.acceptance.accepted());
  EXPECT_EQ(result.conflicts, 0);
}

TEST_F(CheckInputs, AgainstTheStudyAnInstanceWithOtherPreyIsAConflict) {
  import_session();
  replace_in("p0.01-s0001.instance", "95 60.5 12.0", "95 60.5 13.0");
  const auto study = open_study();
  const CheckResult result = check_inputs(session_inputs(), study.get(), {});
  EXPECT_TRUE(has_code(result.batch, "instance-conflict"));
  EXPECT_FALSE(result.acceptance.accepted());
}

TEST_F(CheckInputs, ALabSessionInMemoryImportsLikeItsManifest) {
  std::ifstream in(folder_ / "session/session.toml");
  auto session = parsers::parse_manifest(in, "session.toml");
  ASSERT_TRUE(session.ok());
  // Absolute paths, as the wizard writes them (a memory manifest has no folder of its own).
  for (auto& run : session->runs) {
    run.instance_file = (folder_ / "session" / run.instance_file).string();
    for (auto& robot : run.robots)
      robot.file = (folder_ / "session" / robot.file).string();
  }
  ImportOptions options;
  options.study = study_;
  options.sessions = {*session};
  auto outcome = import_inputs(std::move(options));
  ASSERT_TRUE(outcome.ok());
  ASSERT_TRUE(outcome->stored && outcome->stored->ok());
  EXPECT_EQ(outcome->stored->value().runs_added, 1);
  // The same session from its file is then unchanged: the same run.
  const auto study = open_study();
  const CheckResult again = check_inputs(session_inputs(), study.get(), {});
  ASSERT_EQ(again.run_states.size(), 1u);
  EXPECT_EQ(again.run_states[0], RunState::unchanged);
}

}  // namespace
}  // namespace preylab::usecases
