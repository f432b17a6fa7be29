#include "usecases/validate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

namespace preylab::usecases {
namespace {

namespace fs = std::filesystem;
namespace v = analysis;

class ValidationOptionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() /
            ("preylab-usecases-validate-" + std::to_string(::getpid()) + ".db");
    fs::remove(path_);
    auto opened =
        core::StudyStore::open(path_.string(), core::StudyStore::OpenMode::create_or_open);
    ASSERT_TRUE(opened.ok());
    store_ = std::move(opened.value());
  }
  void TearDown() override {
    store_.reset();
    fs::remove(path_);
  }
  // Look 1, anytime, fixing efficiency levels at 10 % of sim's mean.
  void record_first_look() {
    core::ValidationLookRecord look;
    look.look = 1;
    look.design = "anytime";
    look.summary_json = "{}";
    const std::vector<core::ValidationMarginRecord> margins = {
        {"all|efficiency|level|*", 0.9, 1.0, 9.0, "10%", 1},
        {"4x0.01|efficiency|level|li", 0.9, 1.0, 9.0, "10%", 1}};
    auto recorded = store_->record_validation_look(look, margins);
    ASSERT_TRUE(recorded.ok()) << recorded.errors().front().to_string();
  }
  fs::path path_;
  std::unique_ptr<core::StudyStore> store_;
};

TEST_F(ValidationOptionsTest, AStudyWithoutLooksTakesTheRequestAsGiven) {
  ValidateRequest request;
  request.options.design = v::ValidationDesign::fixed;
  const auto options = validation_options(*store_, "S.db", request);
  ASSERT_TRUE(options.ok());
  EXPECT_TRUE(options->ledger.empty());
  EXPECT_TRUE(options->margins.empty());
}

TEST_F(ValidationOptionsTest, AMetricNotAskedKeepsTheMarginTheStudyFixed) {
  record_first_look();
  const auto options = validation_options(*store_, "S.db", ValidateRequest{});
  ASSERT_TRUE(options.ok());
  EXPECT_EQ(options->ledger.looks.size(), 1U);
  ASSERT_TRUE(options->margins.contains(v::Metric::efficiency));
  EXPECT_EQ(v::margin_text(options->margins.at(v::Metric::efficiency)), "10%");
  EXPECT_FALSE(options->margins.contains(v::Metric::captured_prey));
}

TEST_F(ValidationOptionsTest, ADifferentMarginOrAFixedDesignAfterALookIsRefused) {
  record_first_look();
  ValidateRequest request;
  request.options.margins[v::Metric::efficiency] = *v::margin_from_text("3");
  request.margins_given[v::Metric::efficiency] = "efficiency=3";
  const auto refused = validation_options(*store_, "S.db", request);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.errors().back().message.rfind("--margin efficiency=3 differs from the margin "
                                                  "this study fixed for efficiency levels at "
                                                  "look 1 (efficiency=10%)",
                                                  0),
            0U);
  request.options.margins[v::Metric::efficiency] = *v::margin_from_text("10%");
  EXPECT_TRUE(validation_options(*store_, "S.db", request).ok());
  request.options.design = v::ValidationDesign::fixed;
  const auto fixed = validation_options(*store_, "S.db", request);
  ASSERT_FALSE(fixed.ok());
  EXPECT_NE(fixed.errors().back().message.find("this study recorded 1 look"), std::string::npos);
}

}  // namespace
}  // namespace preylab::usecases
