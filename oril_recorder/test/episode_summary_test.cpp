#include "oril_recorder/episode_summary.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace oril_recorder {
namespace {

EpisodeSummary Example() {
  EpisodeSummary s;
  s.episode_id = "ep_1";
  s.task = "insertion";
  s.source = "scripted/noisy_0.5";
  s.robot = "robot_2";
  s.outcome = kOutcomeSuccess;
  s.status = EpisodeStatus::kIncomplete;
  s.problems = {"write failed: disk full"};
  s.warnings = {"END arrived late"};
  s.start_ns = 10500000000;
  s.end_ns = 12500000000;
  s.bag = "ep_1.bag";
  s.compression = "lz4";
  s.chunk_size = 65536;
  TopicStats& image = s.topics["camera/image_raw"];
  image.datatype = "sensor_msgs/Image";
  image.count = 101;
  image.first_ns = 10500000000;
  image.last_ns = 12500000000;
  image.dropped = 2;
  image.seq_missing = 3;
  image.seq_gaps = 1;
  s.topics["episode"].count = 2;
  return s;
}

TEST(EpisodeSummary, YamlRoundTripKeepsEveryField) {
  const EpisodeSummary s = Example();
  const EpisodeSummary back = SummaryFromYaml(SummaryToYaml(s), "test");
  EXPECT_EQ(back.episode_id, "ep_1");
  EXPECT_EQ(back.task, "insertion");
  EXPECT_EQ(back.source, "scripted/noisy_0.5");
  EXPECT_EQ(back.robot, "robot_2");
  EXPECT_EQ(back.outcome, kOutcomeSuccess);
  EXPECT_EQ(back.status, EpisodeStatus::kIncomplete);
  EXPECT_FALSE(back.complete());
  ASSERT_EQ(back.problems.size(), 1u);
  EXPECT_EQ(back.warnings, std::vector<std::string>{"END arrived late"});
  EXPECT_EQ(back.start_ns, s.start_ns);
  EXPECT_EQ(back.end_ns, s.end_ns);
  EXPECT_DOUBLE_EQ(back.DurationS(), 2.0);
  EXPECT_EQ(back.compression, "lz4");
  EXPECT_EQ(back.chunk_size, 65536u);
  ASSERT_EQ(back.topics.count("camera/image_raw"), 1u);
  const TopicStats& image = back.topics.at("camera/image_raw");
  EXPECT_EQ(image.count, 101u);
  EXPECT_EQ(image.dropped, 2u);
  EXPECT_EQ(image.seq_missing, 3u);
  EXPECT_EQ(back.TotalMessages(), 103u);
  EXPECT_EQ(back.TotalDropped(), 2u);
  EXPECT_NEAR(image.RateHz(), 50.0, 1e-9);
}

TEST(EpisodeSummary, SummaryWithoutRobotReadsAsSingleRobot) {
  EpisodeSummary s = Example();
  s.robot.clear();
  std::string yaml = SummaryToYaml(s);
  // Summaries written before the field existed have no `robot` key.
  const size_t at = yaml.find("robot: \"\"\n");
  ASSERT_NE(at, std::string::npos) << yaml;
  yaml.erase(at, std::string("robot: \"\"\n").size());
  EXPECT_EQ(SummaryFromYaml(yaml, "test").robot, "");
}

TEST(EpisodeSummary, YamlSaysCompleteOnlyForCompleteEpisodes) {
  EpisodeSummary s = Example();
  EXPECT_NE(SummaryToYaml(s).find("complete: false"), std::string::npos);
  s.status = EpisodeStatus::kComplete;
  EXPECT_NE(SummaryToYaml(s).find("complete: true"), std::string::npos);
}

TEST(EpisodeSummary, BadYamlNamesTheFile) {
  try {
    SummaryFromYaml("episode_id: [unclosed", "/data/ep.yaml");
    FAIL() << "expected SummaryError";
  } catch (const SummaryError& e) {
    EXPECT_NE(std::string(e.what()).find("/data/ep.yaml"), std::string::npos);
  }
  EXPECT_THROW(SummaryFromYaml("episode_id: a\nstatus: finished\n", "x"),
               SummaryError);
  EXPECT_THROW(OutcomeFromName("great"), std::invalid_argument);
}

TEST(EpisodeSummary, FileWriteIsAtomicAndReadable) {
  char dir[] = "/tmp/oril_summary_test_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/ep_1.yaml";
  WriteSummaryFile(Example(), path);
  EXPECT_EQ(ReadSummaryFile(path).topics.at("camera/image_raw").count, 101u);
  std::ifstream tmp(path + ".tmp");
  EXPECT_FALSE(tmp.good());
  EXPECT_THROW(WriteSummaryFile(Example(), "/nonexistent_dir/ep.yaml"),
               SummaryError);
  std::remove(path.c_str());
  rmdir(dir);
}

TEST(EpisodeSummary, LogTextNamesEpisodeAndLosses) {
  const std::string text = FormatSummary(Example());
  EXPECT_NE(text.find("ep_1"), std::string::npos);
  EXPECT_NE(text.find("incomplete"), std::string::npos);
  EXPECT_NE(text.find("disk full"), std::string::npos);
  EXPECT_NE(text.find("dropped 2"), std::string::npos);
}

}  // namespace
}  // namespace oril_recorder
