#include "oril_learning/ros/msg_conversion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace oril_learning {
namespace {

sensor_msgs::Image Uniform(const std::string& encoding, int width, int height,
                           std::vector<uint8_t> pixel) {
  sensor_msgs::Image image;
  image.encoding = encoding;
  image.width = width;
  image.height = height;
  image.step = width * pixel.size();
  for (int i = 0; i < width * height; ++i) {
    image.data.insert(image.data.end(), pixel.begin(), pixel.end());
  }
  return image;
}

TEST(ImageToRgb, SwapsBgrAndResizesACameraFrame) {
  const auto rgb = ImageToRgb(Uniform("bgr8", 640, 480, {10, 20, 30}), 64, 64);
  ASSERT_EQ(rgb.size(), 64u * 64u * 3u);
  EXPECT_EQ(rgb[0], 30);
  EXPECT_EQ(rgb[1], 20);
  EXPECT_EQ(rgb[2], 10);
  EXPECT_EQ(rgb[rgb.size() - 1], 10);
}

TEST(ImageToRgb, KeepsRowOrderTopLeftFirst) {
  sensor_msgs::Image image = Uniform("rgb8", 2, 2, {0, 0, 0});
  image.data[0] = 255;  // top-left red
  const auto rgb = ImageToRgb(image, 2, 2);
  EXPECT_EQ(rgb[0], 255);
  EXPECT_EQ(rgb[9], 0);  // bottom-right red stays 0
}

TEST(ImageToRgb, AreaResizeAveragesBlocks) {
  // Left half black, right half white; 4x2 -> 2x1 gives one of each.
  sensor_msgs::Image image = Uniform("mono8", 4, 2, {0});
  for (int row = 0; row < 2; ++row)
    image.data[row * 4 + 2] = image.data[row * 4 + 3] = 255;
  const auto rgb = ImageToRgb(image, 2, 1);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[3], 255);
}

TEST(ImageToRgb, RejectsUnsupportedEncodingByName) {
  try {
    ImageToRgb(Uniform("16UC1", 4, 4, {0, 0}), 4, 4);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("16UC1"), std::string::npos);
  }
}

TEST(ImageToRgb, RejectsTruncatedData) {
  sensor_msgs::Image image = Uniform("rgb8", 4, 4, {1, 2, 3});
  image.data.resize(10);
  EXPECT_THROW(ImageToRgb(image, 4, 4), std::invalid_argument);
}

sensor_msgs::JointState TwoJoints() {
  sensor_msgs::JointState state;
  state.name = {"b", "a"};
  state.position = {2.0, 1.0};
  state.velocity = {-2.0, -1.0};
  state.effort = {0.0, 0.0};
  return state;
}

TEST(JointStateToVector, OrdersByConfiguredJointsFieldMajor) {
  const auto v =
      JointStateToVector(TwoJoints(), {"a", "b"}, {"position", "velocity"});
  EXPECT_EQ(v, (std::vector<float>{1.0f, 2.0f, -1.0f, -2.0f}));
}

TEST(JointStateToVector, MissingJointIsNamed) {
  try {
    JointStateToVector(TwoJoints(), {"a", "c"}, {"position"});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'c'"), std::string::npos);
  }
}

TEST(JointStateToVector, NanIsRejectedNamingTheJoint) {
  sensor_msgs::JointState state = TwoJoints();
  state.velocity[1] = std::numeric_limits<double>::quiet_NaN();
  try {
    JointStateToVector(state, {"a", "b"}, {"velocity"});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("velocity of a"),
              std::string::npos)
        << error.what();
  }
}

TEST(ActionFromCommand, MatchesNamesAndRejectsMismatch) {
  oril_msgs::ActionCommand command;
  command.name = {"j2", "j1"};
  command.velocity = {0.2, 0.1};
  EXPECT_EQ(ActionFromCommand(command, {"j1", "j2"}),
            (std::vector<float>{0.1f, 0.2f}));
  EXPECT_THROW(ActionFromCommand(command, {"j1", "j3"}), std::invalid_argument);
  command.velocity.pop_back();
  EXPECT_THROW(ActionFromCommand(command, {"j1"}), std::invalid_argument);
}

TEST(ActionFromMultiArray, LengthMustMatchTheJoints) {
  std_msgs::Float64MultiArray command;
  command.data = {1.0, 2.0};
  EXPECT_EQ(ActionFromMultiArray(command, {"a", "b"}),
            (std::vector<float>{1.0f, 2.0f}));
  EXPECT_THROW(ActionFromMultiArray(command, {"a"}), std::invalid_argument);
}

TEST(ToActionCommand, RoundTripsThroughActionFromCommand) {
  const std::vector<std::string> joints = {"x", "y", "z"};
  const std::vector<float> values = {0.5f, -0.25f, 0.0f};
  const std::vector<double> velocity(values.begin(), values.end());
  EXPECT_EQ(ActionFromCommand(ToActionCommand(velocity, joints), joints),
            values);
}

// q and -q are the same rotation; both give the qw >= 0 vector, in a pose
// array and a transform alike (training and deployment share these).
TEST(PoseVectors, QuaternionSignIsCanonical) {
  geometry_msgs::PoseArray poses;
  poses.poses.resize(2);
  poses.poses[0].position.x = 1.0;
  poses.poses[0].orientation.x = 0.5;
  poses.poses[0].orientation.y = -0.5;
  poses.poses[0].orientation.z = 0.5;
  poses.poses[0].orientation.w = -0.5;
  poses.poses[1] = poses.poses[0];
  poses.poses[1].orientation.x = -0.5;
  poses.poses[1].orientation.y = 0.5;
  poses.poses[1].orientation.z = -0.5;
  poses.poses[1].orientation.w = 0.5;
  const std::vector<float> expected = {1.0f, 0, 0, -0.5f, 0.5f, -0.5f, 0.5f};
  const std::vector<float> out = PoseArrayToVector(poses);
  EXPECT_EQ(std::vector<float>(out.begin(), out.begin() + 7), expected);
  EXPECT_EQ(std::vector<float>(out.begin() + 7, out.end()), expected);

  geometry_msgs::TransformStamped transform;
  transform.transform.translation.x = 1.0;
  transform.transform.rotation = poses.poses[0].orientation;
  EXPECT_EQ(TransformToVector(transform), expected);
}

}  // namespace
}  // namespace oril_learning
