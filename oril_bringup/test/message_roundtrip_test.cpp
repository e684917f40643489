// Sends every oril_msgs type to message_echo_node (another process) and
// checks that every field arrives intact, and calls its ResetEpisode service.
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/ResetEpisode.h>
#include <oril_msgs/TaskStatus.h>
#include <ros/ros.h>

#include <string>

namespace {

constexpr double kTimeoutSeconds = 10.0;

// Publishes `sent` on `topic` until its echo arrives on echo/<topic>, and
// returns the echo (or nullptr after the timeout).
template <typename M>
boost::shared_ptr<const M> SendAndReceive(const std::string& topic,
                                          const M& sent) {
  ros::NodeHandle nh;
  boost::shared_ptr<const M> received;
  ros::Subscriber sub = nh.subscribe<M>(
      "echo/" + topic, 1,
      [&received](const boost::shared_ptr<const M>& msg) { received = msg; });
  ros::Publisher pub = nh.advertise<M>(topic, 1);
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(kTimeoutSeconds);
  ros::WallRate rate(20.0);
  while (!received && ros::WallTime::now() < deadline) {
    pub.publish(sent);
    ros::spinOnce();
    rate.sleep();
  }
  return received;
}

TEST(MessageRoundTrip, EpisodeEvent) {
  oril_msgs::EpisodeEvent sent;
  sent.header.stamp = ros::Time(100, 250);
  sent.header.frame_id = "world";
  sent.event = oril_msgs::EpisodeEvent::END;
  sent.episode_id = "insertion_0042";
  sent.task = "insertion";
  sent.source = "scripted/noisy_0.5";
  sent.outcome = oril_msgs::EpisodeEvent::OUTCOME_FAILURE;
  const auto got = SendAndReceive("episode", sent);
  ASSERT_TRUE(got) << "no echo on echo/episode";
  EXPECT_EQ(got->header.stamp, sent.header.stamp);
  EXPECT_EQ(got->header.frame_id, "world");
  EXPECT_EQ(got->event, oril_msgs::EpisodeEvent::END);
  EXPECT_EQ(got->episode_id, sent.episode_id);
  EXPECT_EQ(got->task, sent.task);
  EXPECT_EQ(got->source, sent.source);
  EXPECT_EQ(got->outcome, oril_msgs::EpisodeEvent::OUTCOME_FAILURE);
}

TEST(MessageRoundTrip, ActionCommand) {
  oril_msgs::ActionCommand sent;
  sent.header.stamp = ros::Time(7, 500000000);
  for (int j = 1; j <= 6; ++j)
    sent.name.push_back("j2n6s300_joint_" + std::to_string(j));
  for (int f = 1; f <= 3; ++f)
    sent.name.push_back("j2n6s300_joint_finger_" + std::to_string(f));
  for (size_t i = 0; i < sent.name.size(); ++i)
    sent.velocity.push_back(0.1 * i - 0.3);
  const auto got = SendAndReceive("command", sent);
  ASSERT_TRUE(got) << "no echo on echo/command";
  EXPECT_EQ(got->header.stamp, sent.header.stamp);
  EXPECT_EQ(got->name, sent.name);
  EXPECT_EQ(got->velocity, sent.velocity);
}

TEST(MessageRoundTrip, TaskStatus) {
  oril_msgs::TaskStatus sent;
  sent.header.stamp = ros::Time(9, 0);
  sent.task = "stack";
  sent.reward = 1.0f;
  sent.success = true;
  const auto got = SendAndReceive("task_status", sent);
  ASSERT_TRUE(got) << "no echo on echo/task_status";
  EXPECT_EQ(got->header.stamp, sent.header.stamp);
  EXPECT_EQ(got->task, "stack");
  EXPECT_FLOAT_EQ(got->reward, 1.0f);
  EXPECT_TRUE(got->success);
}

TEST(MessageRoundTrip, ResetEpisodeService) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("reset_episode",
                                           ros::Duration(kTimeoutSeconds)));
  ros::ServiceClient client =
      nh.serviceClient<oril_msgs::ResetEpisode>("reset_episode");
  oril_msgs::ResetEpisode srv;
  srv.request.task = "box";
  srv.request.seed = 17;
  srv.request.source = "policy/oril";
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.ok);
  EXPECT_EQ(srv.response.message, "policy/oril");
  EXPECT_EQ(srv.response.episode_id, "box_17");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "message_roundtrip_test");
  ros::NodeHandle nh;  // keeps the node alive across tests
  return RUN_ALL_TESTS();
}
