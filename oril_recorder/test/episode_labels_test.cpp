// Labels after recording: the file round-trips, bad files and values are
// refused naming them, and selection by role and outcome.
#include "oril_recorder/episode_labels.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "oril_recorder/episode_summary.h"

namespace oril_recorder {
namespace {

namespace fs = std::filesystem;

class EpisodeLabelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("oril_labels_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& text) {
    std::ofstream(LabelsPath(dir_.string())) << text;
  }
  fs::path dir_;
};

TEST_F(EpisodeLabelsTest, NoFileMeansNoLabels) {
  EXPECT_TRUE(EpisodeLabels::Load(dir_.string()).all().empty());
}

TEST_F(EpisodeLabelsTest, SavedLabelsLoadBack) {
  EpisodeLabels labels;
  labels.Set("jaco_1", {kRoleDemonstration, std::nullopt});
  labels.Set("jaco_2", {kRoleDiscard, std::nullopt});
  labels.Set("jaco_3", {"", kOutcomeFailure});
  labels.Set("jaco_4", {"", kOutcomeSuccess});
  labels.Set("jaco_4", {});  // an empty label removes it
  labels.Save(dir_.string());
  EXPECT_FALSE(fs::exists(LabelsPath(dir_.string()) + ".tmp"));
  const EpisodeLabels back = EpisodeLabels::Load(dir_.string());
  ASSERT_EQ(back.all().size(), 3u);
  EXPECT_EQ(back.Find("jaco_1")->role, kRoleDemonstration);
  EXPECT_TRUE(back.Find("jaco_2")->discarded());
  EXPECT_EQ(back.Find("jaco_3")->outcome, kOutcomeFailure);
  EXPECT_EQ(back.Find("jaco_4"), nullptr);
}

TEST_F(EpisodeLabelsTest, BadFilesAndValuesAreRefusedNamingThem) {
  const std::string path = LabelsPath(dir_.string());
  for (const std::string& text :
       {std::string("[a, b]"), std::string("jaco_1: {role: demo}"),
        std::string("jaco_1: {outcome: maybe}"),
        std::string("jaco_1: {colour: red}"),
        std::string("../x: {role: discard}"),
        std::string("jaco_1: {role: [")}) {
    Write(text);
    try {
      EpisodeLabels::Load(dir_.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const LabelsError& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos)
          << error.what();
    }
  }
  EpisodeLabels labels;
  EXPECT_THROW(labels.Set("jaco_1", {"expert", std::nullopt}), LabelsError);
  EXPECT_THROW(labels.Set("jaco_1", {"", 7}), LabelsError);
}

TEST(LabelSelection, SelectableNamesAreTheOutcomeNames) {
  const std::vector<std::string> expected = {
      kRoleDemonstration, OutcomeName(kOutcomeSuccess),
      OutcomeName(kOutcomeFailure), OutcomeName(kOutcomeUnknown)};
  EXPECT_EQ(SelectableLabels(), expected);
}

TEST(LabelSelection, PicksByRoleOrOutcomeAndNeverADiscardedEpisode) {
  const EpisodeLabel demo{kRoleDemonstration, std::nullopt};
  const EpisodeLabel discarded{kRoleDiscard, std::nullopt};
  const EpisodeLabel now_failed{"", kOutcomeFailure};
  EXPECT_TRUE(LabelSelected({}, nullptr, kOutcomeUnknown));
  EXPECT_FALSE(LabelSelected({}, &discarded, kOutcomeSuccess));
  EXPECT_TRUE(LabelSelected({"demonstration"}, &demo, kOutcomeUnknown));
  EXPECT_FALSE(LabelSelected({"demonstration"}, nullptr, kOutcomeSuccess));
  EXPECT_TRUE(LabelSelected({"success"}, nullptr, kOutcomeSuccess));
  // The label's outcome overrides the END's.
  EXPECT_FALSE(LabelSelected({"success"}, &now_failed, kOutcomeSuccess));
  EXPECT_TRUE(LabelSelected({"failure"}, &now_failed, kOutcomeSuccess));
  EXPECT_TRUE(
      LabelSelected({"demonstration", "success"}, nullptr, kOutcomeSuccess));
}

}  // namespace
}  // namespace oril_recorder
