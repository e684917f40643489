// The one multi-robot naming rule the simulator, recorder, converter and
// policy node share.
#include "oril_msgs/robot_frames.h"

#include <gtest/gtest.h>

namespace oril_msgs {
namespace {

TEST(RobotFrames, IdIsTheNamespaceWithoutSlashes) {
  EXPECT_EQ(RobotId("/robot_1"), "robot_1");
  EXPECT_EQ(RobotId("/robot_1/"), "robot_1");
  EXPECT_EQ(RobotId("/lab/robot_2"), "lab/robot_2");
  EXPECT_EQ(RobotId("/"), "");
  EXPECT_EQ(RobotId(""), "");
}

TEST(RobotFrames, FramesCarryTheIdAsPrefix) {
  EXPECT_EQ(RobotFrame("", "base_link"), "base_link");
  EXPECT_EQ(RobotFrame("/", "base_link"), "base_link");
  EXPECT_EQ(RobotFrame("robot_1", "base_link"), "robot_1/base_link");
  EXPECT_EQ(RobotFrame("/robot_1/", "base_link"), "robot_1/base_link");
  EXPECT_EQ(RobotFrame("/robot_1", "/base_link"), "robot_1/base_link");
}

TEST(RobotFrames, TopicsAndFramesBelongToTheirRobotOnly) {
  EXPECT_TRUE(IsRobotTopic("/robot_1", "/robot_1/joint_states"));
  EXPECT_FALSE(IsRobotTopic("/robot_1", "/robot_10/joint_states"));
  EXPECT_FALSE(IsRobotTopic("/robot_1", "/robot_1"));
  EXPECT_FALSE(IsRobotTopic("/", "/joint_states"));
  EXPECT_TRUE(IsRobotFrame("robot_1", "robot_1/base_link"));
  EXPECT_TRUE(IsRobotFrame("/robot_1", "/robot_1/base_link"));
  EXPECT_FALSE(IsRobotFrame("robot_1", "robot_10/base_link"));
  EXPECT_FALSE(IsRobotFrame("robot_1", "world"));
  EXPECT_FALSE(IsRobotFrame("", "base_link"));
  // What the simulator names, the recorder routes back to the robot.
  EXPECT_TRUE(IsRobotFrame("/robot_2", RobotFrame("/robot_2", "tool_frame")));
}

}  // namespace
}  // namespace oril_msgs
