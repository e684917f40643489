// rostest: the operator tool (episode_operator + episode_ctl) drives the
// recorder like a real robot's operator would; bad event sequences and
// ids on the episode topic are refused without a crash or a false bag.
#include <gtest/gtest.h>
#include <oril_msgs/EpisodeEvent.h>
#include <ros/ros.h>

#include <filesystem>
#include <string>

#include "bag_checks.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/episode_summary.h"
#include "stream_publisher.h"

namespace oril_recorder {
namespace {

constexpr double kWaitS = 15.0;

std::string Dir() {
  std::string dir;
  ros::param::get("~dir", dir);
  return dir;
}

int Ctl(const std::string& args, std::string* out) {
  return RunCommand("rosrun oril_recorder episode_ctl " + args, out);
}

// The final summary of `id`, waiting for the episode to close.
EpisodeSummary WaitClosed(const std::string& id) {
  const std::string path = EpisodeSummaryPath(Dir(), id);
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(kWaitS);
  while (ros::WallTime::now() < deadline) {
    if (std::filesystem::exists(EpisodeBagPath(Dir(), id))) {
      try {
        const EpisodeSummary s = ReadSummaryFile(path);
        if (s.status != EpisodeStatus::kRecording) return s;
      } catch (const SummaryError&) {
      }
    }
    ros::WallDuration(0.1).sleep();
  }
  ADD_FAILURE() << "episode " << id << " never closed";
  return EpisodeSummary();
}

oril_msgs::EpisodeEvent Event(uint8_t kind, const std::string& id) {
  oril_msgs::EpisodeEvent e;
  e.header.stamp = ros::Time::now();
  e.event = kind;
  e.episode_id = id;
  e.source = "teleop";
  e.outcome = oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN;
  return e;
}

TEST(Operator, CommandLineStartsAndEndsEpisodesWithSourceAndOutcome) {
  ros::NodeHandle nh;
  StreamOptions options;
  options.between = 5;
  StreamPublisher stream(nh, options);
  ASSERT_TRUE(stream.WaitForSubscribers(1, kWaitS));

  std::string out;
  EXPECT_EQ(Ctl("end --outcome success", &out), 1) << out;
  EXPECT_NE(out.find("no episode is running"), std::string::npos) << out;
  ASSERT_EQ(Ctl("start --task lift --source teleop", &out), 0) << out;
  EXPECT_NE(out.find("episode_0"), std::string::npos) << out;
  ros::WallDuration(0.3).sleep();
  stream.PublishBetween();  // 5 images + 5 joint states inside the episode
  EXPECT_EQ(Ctl("start --source teleop", &out), 1) << out;
  EXPECT_NE(out.find("is running"), std::string::npos) << out;
  EXPECT_NE(Ctl("end --outcome great", &out), 0);
  ASSERT_EQ(Ctl("end --outcome success", &out), 0) << out;

  const EpisodeSummary s = WaitClosed("episode_0");
  EXPECT_EQ(s.status, EpisodeStatus::kComplete);
  EXPECT_EQ(s.source, "teleop");
  EXPECT_EQ(s.task, "lift");
  EXPECT_EQ(s.outcome, kOutcomeSuccess);
  EXPECT_EQ(s.topics.at("/camera/image_raw").count, 5u);
  EXPECT_EQ(s.topics.at("/joint_states").count, 5u);
  // A configured topic nobody publishes is listed, empty and unresolved.
  ASSERT_EQ(s.topics.count("/never_published"), 1u);
  EXPECT_EQ(s.topics.at("/never_published").count, 0u);
  EXPECT_EQ(s.topics.at("/never_published").datatype, "");
}

TEST(Operator, StartWaitsForTheActorsAndNamesWhoIsMissing) {
  // operator.test's /operator_waiting waits 1 s for an actor that never
  // comes: the START is refused naming it, and no episode begins.
  std::string out;
  EXPECT_EQ(Ctl("--operator /operator_waiting start --source teleop", &out), 1)
      << out;
  EXPECT_NE(out.find("actor /teleop_nobody has not advertised"),
            std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(EpisodeBagPath(Dir(), "waiting_0")));
}

TEST(Operator, BadEventSequencesAreRefusedAndTheRecorderGoesOn) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<oril_msgs::EpisodeEvent>("episode", 10);
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(kWaitS);
  while (pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(pub.getNumSubscribers(), 0u);
  ros::WallDuration(0.3).sleep();
  pub.publish(Event(oril_msgs::EpisodeEvent::END, "ghost"));
  pub.publish(Event(oril_msgs::EpisodeEvent::START, "bad id!"));
  pub.publish(Event(oril_msgs::EpisodeEvent::START, "dup"));
  ros::WallDuration(0.1).sleep();
  pub.publish(Event(oril_msgs::EpisodeEvent::END, "dup"));
  ros::WallDuration(1.0).sleep();  // past the post-roll: dup is closed
  pub.publish(Event(oril_msgs::EpisodeEvent::START, "dup"));  // repeated id
  ros::WallDuration(0.2).sleep();
  pub.publish(Event(oril_msgs::EpisodeEvent::END, "dup"));

  EXPECT_EQ(WaitClosed("dup").status, EpisodeStatus::kComplete);
  EXPECT_EQ(CountByTopic(EpisodeBagPath(Dir(), "dup"))["/episode"], 2)
      << "the repeated START must not reopen or overwrite the bag";
  EXPECT_FALSE(std::filesystem::exists(EpisodeBagPath(Dir(), "ghost")));
  EXPECT_TRUE(FindActiveBags(Dir()).empty());

  // Still recording after all that.
  std::string out;
  ASSERT_EQ(Ctl("start --id after_errors --source teleop", &out), 0) << out;
  ros::WallDuration(0.2).sleep();
  ASSERT_EQ(Ctl("end --outcome failure", &out), 0) << out;
  const EpisodeSummary s = WaitClosed("after_errors");
  EXPECT_EQ(s.status, EpisodeStatus::kComplete);
  EXPECT_EQ(s.outcome, kOutcomeFailure);
}

}  // namespace
}  // namespace oril_recorder

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "operator_test");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  // Bags of a failed run stay for inspection.
  if (result == 0) std::filesystem::remove_all(oril_recorder::Dir());
  return result;
}
