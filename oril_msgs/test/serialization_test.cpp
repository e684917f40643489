// Round-trips every oril_msgs type through ROS serialization and checks the
// constants that other packages rely on. No master needed.
#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <vector>

#include "oril_msgs/ActionCommand.h"
#include "oril_msgs/EpisodeEvent.h"
#include "oril_msgs/ResetEpisode.h"
#include "oril_msgs/TaskStatus.h"

namespace {

template <typename M>
M RoundTrip(const M& in) {
  namespace ser = ros::serialization;
  std::vector<uint8_t> buffer(ser::serializationLength(in));
  ser::OStream out_stream(buffer.data(), buffer.size());
  ser::serialize(out_stream, in);
  M out;
  ser::IStream in_stream(buffer.data(), buffer.size());
  ser::deserialize(in_stream, out);
  return out;
}

TEST(EpisodeEvent, ConstantsMatchDesign) {
  EXPECT_EQ(oril_msgs::EpisodeEvent::START, 0);
  EXPECT_EQ(oril_msgs::EpisodeEvent::END, 1);
  EXPECT_EQ(oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN, -1);
  EXPECT_EQ(oril_msgs::EpisodeEvent::OUTCOME_FAILURE, 0);
  EXPECT_EQ(oril_msgs::EpisodeEvent::OUTCOME_SUCCESS, 1);
}

TEST(EpisodeEvent, RoundTrips) {
  oril_msgs::EpisodeEvent in;
  in.header.stamp = ros::Time(12, 345);
  in.header.frame_id = "world";
  in.event = oril_msgs::EpisodeEvent::END;
  in.episode_id = "insertion_0007";
  in.task = "insertion";
  in.source = "scripted/noisy_0.5";
  in.outcome = oril_msgs::EpisodeEvent::OUTCOME_SUCCESS;
  const auto out = RoundTrip(in);
  EXPECT_EQ(out.header.stamp, in.header.stamp);
  EXPECT_EQ(out.header.frame_id, "world");
  EXPECT_EQ(out.event, in.event);
  EXPECT_EQ(out.episode_id, in.episode_id);
  EXPECT_EQ(out.task, in.task);
  EXPECT_EQ(out.source, in.source);
  EXPECT_EQ(out.outcome, in.outcome);
}

TEST(ActionCommand, RoundTripsNamesAndVelocities) {
  oril_msgs::ActionCommand in;
  in.header.stamp = ros::Time(3, 0);
  in.name = {"j2n6s300_joint_1", "j2n6s300_joint_finger_3"};
  in.velocity = {-0.25, 1.5};
  const auto out = RoundTrip(in);
  EXPECT_EQ(out.name, in.name);
  EXPECT_EQ(out.velocity, in.velocity);
}

TEST(TaskStatus, RoundTrips) {
  oril_msgs::TaskStatus in;
  in.task = "lift";
  in.reward = 1.0f;
  in.success = true;
  const auto out = RoundTrip(in);
  EXPECT_EQ(out.task, "lift");
  EXPECT_FLOAT_EQ(out.reward, 1.0f);
  EXPECT_TRUE(out.success);
}

TEST(ResetEpisode, RequestAndResponseRoundTrip) {
  oril_msgs::ResetEpisode::Request request;
  request.task = "box";
  request.seed = 4294967295u;  // the whole uint32 range survives
  request.source = "policy/oril";
  const auto request_out = RoundTrip(request);
  EXPECT_EQ(request_out.task, "box");
  EXPECT_EQ(request_out.seed, 4294967295u);
  EXPECT_EQ(request_out.source, "policy/oril");

  oril_msgs::ResetEpisode::Response response;
  response.ok = false;
  response.message = "unknown task 'boxx'";
  const auto response_out = RoundTrip(response);
  EXPECT_FALSE(response_out.ok);
  EXPECT_EQ(response_out.message, response.message);
  EXPECT_TRUE(response_out.episode_id.empty());
}

}  // namespace
