#include "oril_recorder/dataset_report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace oril_recorder {
namespace {

constexpr int64_t kSecond = 1000000000;

EpisodeSummary Episode(const std::string& id, const std::string& source,
                       int outcome, EpisodeStatus status, double seconds,
                       int images) {
  EpisodeSummary s;
  s.episode_id = id;
  s.source = source;
  s.outcome = outcome;
  s.status = status;
  s.start_ns = 10 * kSecond;
  s.end_ns = s.start_ns + static_cast<int64_t>(seconds * kSecond);
  TopicStats& t = s.topics["/camera/image_raw"];
  t.count = static_cast<uint64_t>(images);
  t.first_ns = s.start_ns;
  t.last_ns = s.end_ns;
  if (status != EpisodeStatus::kComplete) s.problems = {"no END event"};
  return s;
}

TEST(DatasetReport, CountsBySourceAndOutcomeWithLengthsAndRates) {
  const std::vector<EpisodeSummary> episodes = {
      Episode("a", "teleop", kOutcomeSuccess, EpisodeStatus::kComplete, 2.0,
              101),
      Episode("b", "teleop", kOutcomeSuccess, EpisodeStatus::kComplete, 4.0,
              101),
      Episode("c", "scripted/noisy_0.5", kOutcomeFailure,
              EpisodeStatus::kComplete, 3.0, 61),
      Episode("d", "teleop", kOutcomeUnknown, EpisodeStatus::kRecovered, 1.0,
              11),
  };
  const DatasetReport r = BuildReport(episodes, {"/d/x.bag.active"});
  EXPECT_EQ(r.episodes, 4);
  EXPECT_EQ(r.complete, 3);
  EXPECT_EQ((r.by_source_outcome.at({"teleop", "success"})), 2);
  EXPECT_EQ((r.by_source_outcome.at({"scripted/noisy_0.5", "failure"})), 1);
  EXPECT_EQ((r.by_source_outcome.at({"teleop", "unknown"})), 1);
  EXPECT_DOUBLE_EQ(r.duration_s.min, 1.0);
  EXPECT_DOUBLE_EQ(r.duration_s.max, 4.0);
  EXPECT_DOUBLE_EQ(r.duration_s.mean, 2.5);
  const Spread& rate = r.topic_rate_hz.at("/camera/image_raw");
  EXPECT_DOUBLE_EQ(rate.min, 10.0);  // 10 intervals over 1 s
  EXPECT_DOUBLE_EQ(rate.max, 50.0);
  ASSERT_EQ(r.incomplete.size(), 1u);
  EXPECT_EQ(r.incomplete[0].first, "d");
  EXPECT_NE(r.incomplete[0].second.find("recovered"), std::string::npos);
  const std::string text = FormatReport(r, "/d");
  EXPECT_NE(text.find("4 episodes, 3 complete"), std::string::npos);
  EXPECT_NE(text.find("x.bag.active"), std::string::npos);
}

TEST(DatasetReport, CountsEpisodesPerRobot) {
  std::vector<EpisodeSummary> episodes = {
      Episode("r1_a", "teleop", kOutcomeSuccess, EpisodeStatus::kComplete, 2.0,
              11),
      Episode("r1_b", "teleop", kOutcomeSuccess, EpisodeStatus::kRecovered, 2.0,
              11),
      Episode("r2_a", "teleop", kOutcomeFailure, EpisodeStatus::kComplete, 2.0,
              11),
  };
  episodes[0].robot = episodes[1].robot = "robot_1";
  episodes[2].robot = "robot_2";
  const DatasetReport r = BuildReport(episodes, {});
  EXPECT_EQ(r.by_robot.at("robot_1"), std::make_pair(2, 1));
  EXPECT_EQ(r.by_robot.at("robot_2"), std::make_pair(1, 1));
  EXPECT_NE(FormatReport(r, "/d").find("episodes by robot"), std::string::npos);
  // Single-robot folders print no robot table.
  episodes[0].robot = episodes[1].robot = episodes[2].robot = "";
  EXPECT_EQ(FormatReport(BuildReport(episodes, {}), "/d").find("by robot"),
            std::string::npos);
}

TEST(DatasetReport, EmptyFolderIsAnEmptyReport) {
  const DatasetReport r = BuildReport({}, {});
  EXPECT_EQ(r.episodes, 0);
  EXPECT_NE(FormatReport(r, "/empty").find("0 episodes"), std::string::npos);
}

}  // namespace
}  // namespace oril_recorder
