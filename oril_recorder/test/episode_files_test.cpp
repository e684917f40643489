#include "oril_recorder/episode_files.h"

#include <gtest/gtest.h>
#include <oril_msgs/EpisodeEvent.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace oril_recorder {
namespace {

TEST(EpisodeBagPath, JoinsDirectoryAndId) {
  EXPECT_EQ(EpisodeBagPath("/data/bags", "insertion_0007"),
            "/data/bags/insertion_0007.bag");
  EXPECT_EQ(EpisodeBagPath("/data/bags/", "ep-1.2"), "/data/bags/ep-1.2.bag");
  EXPECT_EQ(EpisodeSummaryPath("/d", "ep"), "/d/ep.yaml");
}

TEST(CheckEpisodeId, RejectsIdsThatAreNotPlainFileNames) {
  const std::vector<std::string> bad_ids = {
      "",        "../etc/passwd",      "a/b", ".hidden", "ep.bag.active",
      "tab\tid", std::string(201, 'x')};
  for (const std::string& bad : bad_ids) {
    EXPECT_THROW(CheckEpisodeId(bad), InvalidEpisodeId) << "'" << bad << "'";
  }
}

TEST(CheckEpisodeId, ErrorNamesTheOffendingCharacter) {
  try {
    CheckEpisodeId("robot 1");
    FAIL() << "expected InvalidEpisodeId";
  } catch (const InvalidEpisodeId& error) {
    EXPECT_NE(std::string(error.what()).find("robot 1"), std::string::npos);
  }
}

// The toolchain check of this package: an EpisodeEvent written to the
// episode's bag path reads back unchanged through rosbag's C++ API.
TEST(EpisodeBagPath, EpisodeEventRoundTripsThroughABag) {
  char dir_template[] = "/tmp/oril_recorder_test_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string path = EpisodeBagPath(dir_template, "ep_1");

  oril_msgs::EpisodeEvent start;
  start.header.stamp = ros::Time(5, 0);
  start.event = oril_msgs::EpisodeEvent::START;
  start.episode_id = "ep_1";
  start.source = "teleop";
  start.outcome = oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN;
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("episode", start.header.stamp, start);
  }

  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  ASSERT_EQ(view.size(), 1u);
  const auto read = view.begin()->instantiate<oril_msgs::EpisodeEvent>();
  ASSERT_NE(read, nullptr);
  EXPECT_EQ(read->episode_id, "ep_1");
  EXPECT_EQ(read->source, "teleop");
  EXPECT_EQ(view.begin()->getTopic(), "episode");
  bag.close();
  std::remove(path.c_str());
  rmdir(dir_template);
}

}  // namespace
}  // namespace oril_recorder
