#include "oril_recorder/episode_operator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace oril_recorder {
namespace {

TEST(EpisodeOperator, StartThenEndCarriesSourceTaskAndOutcome) {
  EpisodeOperator op("lab", "insertion", "teleop", 3);
  const OperatorResult start = op.Start("", "", "", 100);
  ASSERT_TRUE(start.ok) << start.message;
  EXPECT_TRUE(start.event.start);
  EXPECT_EQ(start.event.episode_id, "lab_3");
  EXPECT_EQ(start.event.task, "insertion");
  EXPECT_EQ(start.event.source, "teleop");
  EXPECT_EQ(start.event.stamp_ns, 100);
  EXPECT_EQ(op.running(), "lab_3");
  const OperatorResult end = op.End(kOutcomeSuccess, "", 200);
  ASSERT_TRUE(end.ok);
  EXPECT_FALSE(end.event.start);
  EXPECT_EQ(end.event.episode_id, "lab_3");
  EXPECT_EQ(end.event.outcome, kOutcomeSuccess);
  EXPECT_EQ(end.event.source, "teleop");
  EXPECT_EQ(op.Start("", "", "scripted/expert", 300).event.episode_id, "lab_4");
}

TEST(EpisodeOperator, RefusesBadSequencesAndValues) {
  EpisodeOperator op("lab", "", "teleop", 0);
  EXPECT_FALSE(op.End(kOutcomeSuccess, "", 1).ok);  // nothing running
  EXPECT_FALSE(op.Start("bad id", "", "", 1).ok);
  ASSERT_TRUE(op.Start("mine", "", "", 1).ok);
  const OperatorResult twice = op.Start("other", "", "", 2);
  EXPECT_FALSE(twice.ok);
  EXPECT_NE(twice.message.find("'mine' is running"), std::string::npos);
  EXPECT_FALSE(op.End(7, "", 3).ok);
  EXPECT_EQ(op.running(), "mine");
  EpisodeOperator nobody("lab", "", "", 0);
  EXPECT_FALSE(nobody.Start("x", "", "", 1).ok) << "a source is required";
}

TEST(NextEpisodeNumber, ContinuesAfterTheLargestIdOnDisk) {
  char dir[] = "/tmp/oril_operator_test_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  EXPECT_EQ(NextEpisodeNumber(dir, "lab"), 0);
  for (const char* name : {"lab_2.bag", "lab_10.bag", "lab_x.bag", "oth_50.bag",
                           "lab_11.bag.active"}) {
    std::ofstream(std::string(dir) + "/" + name) << "";
  }
  EXPECT_EQ(NextEpisodeNumber(dir, "lab"), 11);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace oril_recorder
