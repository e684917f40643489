// rostest: N published episodes give N bags holding exactly the expected
// steps (distinct stamps) per topic and what their summaries count, each
// complete, lossless, passing `rosbag check`, readable by Python rosbag, and
// playable. The publishing side is a launch argument (our stream_publisher, or
// the simulator).
#include <gtest/gtest.h>
#include <oril_msgs/EpisodeEvent.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/UInt32.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bag_checks.h"
#include "oril_episodes/acks_topic.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/episode_summary.h"

namespace oril_recorder {
namespace {

struct Params {
  std::string dir;
  int episodes = 0;
  std::vector<std::string> topics;
  std::vector<int> counts;
  double timeout_s = 60.0;
  std::string recorder = "/recorder";  // node name of the recorder
};

Params Load() {
  ros::NodeHandle pnh("~");
  Params p;
  pnh.getParam("dir", p.dir);
  pnh.getParam("episodes", p.episodes);
  pnh.getParam("expected_topics", p.topics);
  pnh.getParam("expected_counts", p.counts);
  pnh.param("timeout", p.timeout_s, p.timeout_s);
  pnh.param("recorder", p.recorder, p.recorder);
  return p;
}

// Waits for `n` closed episodes (final summaries) in `dir`.
std::vector<EpisodeSummary> WaitForEpisodes(const std::string& dir, int n,
                                            double timeout_s) {
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(timeout_s);
  std::vector<EpisodeSummary> done;
  while (ros::ok() && ros::WallTime::now() < deadline) {
    done.clear();
    for (const std::string& bag : FindBags(dir)) {
      try {
        const EpisodeSummary s =
            ReadSummaryFile(EpisodeSummaryPath(dir, EpisodeIdOfBag(bag)));
        if (s.status != EpisodeStatus::kRecording) done.push_back(s);
      } catch (const SummaryError&) {
      }
    }
    if (static_cast<int>(done.size()) >= n) break;
    ros::WallDuration(0.1).sleep();
  }
  return done;
}

TEST(RecordEpisodes, EveryEpisodeGivesOneExactBag) {
  const Params p = Load();
  ASSERT_FALSE(p.dir.empty());
  ASSERT_GT(p.episodes, 0);
  ASSERT_EQ(p.topics.size(), p.counts.size());
  const std::vector<EpisodeSummary> episodes =
      WaitForEpisodes(p.dir, p.episodes, p.timeout_s);
  ASSERT_EQ(static_cast<int>(episodes.size()), p.episodes)
      << "closed episodes in " << p.dir;
  EXPECT_TRUE(FindActiveBags(p.dir).empty());
  EXPECT_EQ(static_cast<int>(FindBags(p.dir).size()), p.episodes);

  for (const EpisodeSummary& s : episodes) {
    SCOPED_TRACE(s.episode_id);
    const std::string bag = EpisodeBagPath(p.dir, s.episode_id);
    EXPECT_EQ(s.status, EpisodeStatus::kComplete);
    EXPECT_TRUE(s.problems.empty());
    EXPECT_EQ(s.TotalDropped(), 0u);
    EXPECT_EQ(s.TotalSeqMissing(), 0u);
    EXPECT_GT(s.end_ns, s.start_ns);
    EXPECT_FALSE(s.source.empty());
    // Expected counts are steps in [START, END). A lockstep simulator
    // re-sends a step nobody answered yet (same stamp), and an END that
    // arrives after the next episode's first step leaves that step in this
    // bag too, with a warning: on a loaded machine both happen. The
    // recorder's own promise is exact: the bag holds what its summary says.
    // The summary file keeps its stamps in seconds (a double: ~0.2 us at
    // wall-clock times); steps are 50 ms apart.
    const int64_t slack_ns = 1000;
    const auto stamps =
        StampsByTopic(bag, s.start_ns - slack_ns, s.end_ns - slack_ns);
    int total = 0;
    for (size_t i = 0; i < p.topics.size(); ++i) {
      const std::string& topic = p.topics[i];
      const auto it = stamps.find(topic);
      const TopicStamps found = it == stamps.end() ? TopicStamps{} : it->second;
      // The events: START and END (stamped at END, outside the window).
      const bool events = topic == "/episode";
      // A count < 0: any (e.g. commands of a real-time agent, which may
      // skip a step); the coverage rule (status complete) still holds.
      if (p.counts[i] >= 0) {
        EXPECT_EQ(events ? found.messages : found.distinct_inside, p.counts[i])
            << topic << (events ? " (events)" : " (steps)");
      }
      EXPECT_EQ(s.topics.count(topic) ? s.topics.at(topic).count : 0u,
                static_cast<uint64_t>(found.messages))
          << "summary of " << topic;
      if (found.outside > 0 && !events) {
        EXPECT_FALSE(s.warnings.empty())
            << topic << ": messages outside [START, END) without a warning";
      }
      if (found.messages > found.distinct_inside) {
        std::cout << s.episode_id << " " << topic << ": "
                  << found.messages - found.distinct_inside - found.outside
                  << " re-sent step(s), " << found.outside
                  << " outside [START, END)\n";
      }
    }
    for (const auto& [topic, t] : stamps) total += t.messages;
    EXPECT_EQ(static_cast<uint64_t>(total), s.TotalMessages());
    std::string out;
    EXPECT_TRUE(RosbagCheckPasses(bag, &out)) << out;
    EXPECT_EQ(PythonRosbagCount(bag), total);
  }
}

// Warnings of an episode runner that the recorder did not acknowledge an
// END (collected from start-up on: main subscribes).
struct RunnerWarnings {
  std::mutex mutex;
  std::vector<std::string> texts;
  ros::CallbackQueue queue;  // its own, spun from start-up on
  ros::Subscriber sub;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  void Start() {
    ros::NodeHandle nh;
    nh.setCallbackQueue(&queue);
    sub = nh.subscribe<rosgraph_msgs::Log>(
        "/rosout", 1000, [this](const rosgraph_msgs::Log::ConstPtr& log) {
          if (log->msg.find("has not acknowledged") == std::string::npos &&
              log->msg.find("acknowledging END") == std::string::npos) {
            return;
          }
          std::lock_guard<std::mutex> lock(mutex);
          texts.push_back(log->name + ": " + log->msg);
        });
    spinner = std::make_unique<ros::AsyncSpinner>(1, &queue);
    spinner->start();
  }
  void Stop() {
    if (spinner) spinner->stop();
    sub.shutdown();
  }
};
RunnerWarnings g_runner_warnings;

// ~acks is latched: whoever connects after the last episode gets the
// recorder's acknowledgement of its END (what an episode runner waits for);
// a runner driving the episodes (publisher:=) never waited in vain.
TEST(RecordEpisodes, RecorderAcknowledgesTheLastEnd) {
  const Params p = Load();
  std::vector<EpisodeSummary> episodes =
      WaitForEpisodes(p.dir, p.episodes, p.timeout_s);
  ASSERT_FALSE(episodes.empty());
  const EpisodeSummary& last =
      *std::max_element(episodes.begin(), episodes.end(),
                        [](const EpisodeSummary& a, const EpisodeSummary& b) {
                          return a.start_ns < b.start_ns;
                        });
  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<oril_msgs::EpisodeEvent> acks;
  ros::Subscriber sub = nh.subscribe<oril_msgs::EpisodeEvent>(
      ros::names::append(p.recorder, oril_episodes::kAcksTopic), 10,
      [&](const oril_msgs::EpisodeEvent::ConstPtr& ack) {
        std::lock_guard<std::mutex> lock(mutex);
        acks.push_back(*ack);
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!acks.empty()) break;
    }
    ros::WallDuration(0.05).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(acks.empty()) << "nothing on " << p.recorder << "/acks";
  EXPECT_EQ(acks.back().event, oril_msgs::EpisodeEvent::END);
  EXPECT_EQ(acks.back().episode_id, last.episode_id);
  EXPECT_EQ(static_cast<int>(acks.back().outcome), last.outcome);
  std::lock_guard<std::mutex> warnings_lock(g_runner_warnings.mutex);
  for (const std::string& text : g_runner_warnings.texts) {
    ADD_FAILURE() << text;
  }
}

TEST(RecordEpisodes, BagPlaysBack) {
  const Params p = Load();
  const std::vector<EpisodeSummary> episodes =
      WaitForEpisodes(p.dir, p.episodes, p.timeout_s);
  ASSERT_FALSE(episodes.empty());
  const std::string bag = EpisodeBagPath(p.dir, episodes.front().episode_id);
  const int expected = CountByTopic(bag)["/camera/image_raw"];
  ASSERT_GT(expected, 0);

  ros::NodeHandle nh;
  std::atomic<int> received{0};
  ros::Subscriber sub = nh.subscribe<sensor_msgs::Image>(
      "/playback/camera/image_raw", 1000,
      [&received](const sensor_msgs::ImageConstPtr&) { ++received; });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  std::string out;
  const int rc = RunCommand(
      "/usr/bin/rosbag play -q --immediate --wait-for-subscribers '" + bag +
          "' --topics /camera/image_raw "
          "/camera/image_raw:=/playback/camera/image_raw",
      &out);
  EXPECT_EQ(rc, 0) << out;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(5);
  while (received < expected && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(received, expected);
}

}  // namespace
}  // namespace oril_recorder

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "record_episodes_test");
  ros::NodeHandle nh;  // keeps the node up between tests
  oril_recorder::g_runner_warnings.Start();
  const int result = RUN_ALL_TESTS();
  oril_recorder::g_runner_warnings.Stop();
  // Bags of a failed run stay for inspection.
  if (result == 0) std::filesystem::remove_all(oril_recorder::Load().dir);
  return result;
}
