#include "oril_recorder/robot_router.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "oril_recorder/header_prefix.h"

namespace oril_recorder {
namespace {

TEST(RobotRouter, TopicsBelongToTheRobotWhoseNamespaceHoldsThem) {
  const RobotRouter router({"/robot_1", "/robot_2/", "/lab/robot_10"});
  ASSERT_EQ(router.size(), 3u);
  EXPECT_EQ(router.Id(1), "robot_2");
  EXPECT_EQ(router.Namespace(1), "/robot_2");
  EXPECT_EQ(router.Id(2), "lab/robot_10");
  EXPECT_EQ(router.RobotOfTopic("/robot_1/joint_states"), 0u);
  EXPECT_EQ(router.RobotOfTopic("/robot_2/camera/image_raw"), 1u);
  EXPECT_EQ(router.RobotOfTopic("/lab/robot_10/episode"), 2u);
  // Not a prefix match on the name: /robot_10 is not /robot_1's.
  EXPECT_FALSE(router.RobotOfTopic("/robot_10/joint_states"));
  EXPECT_FALSE(router.RobotOfTopic("/tf"));
  EXPECT_FALSE(router.RobotOfTopic("/robot_1"));
}

TEST(RobotRouter, FramesBelongToTheRobotTheirPrefixNames) {
  const RobotRouter router({"/robot_1", "/robot_2"});
  EXPECT_EQ(router.RobotsOfFrames({"robot_1/base_link", "robot_1/tool_frame"}),
            std::vector<size_t>{0});
  EXPECT_EQ(router.RobotsOfFrames({"/robot_2/base_link"}),
            std::vector<size_t>{1});
  EXPECT_TRUE(router.RobotsOfFrames({"world", "robot_10/base_link"}).empty());
  EXPECT_EQ(router.RobotsOfFrames({"robot_2/a", "robot_1/b", "robot_2/c"}),
            (std::vector<size_t>{0, 1}));
}

TEST(RobotRouter, RefusesRootDuplicateAndNestedNamespaces) {
  EXPECT_THROW(RobotRouter({"/"}), std::invalid_argument);
  EXPECT_THROW(RobotRouter({""}), std::invalid_argument);
  EXPECT_THROW(RobotRouter({"robot_1"}), std::invalid_argument);
  EXPECT_THROW(RobotRouter({"/robot_1", "/robot_1/"}), std::invalid_argument);
  EXPECT_THROW(RobotRouter({"/lab", "/lab/robot_1"}), std::invalid_argument);
  EXPECT_NO_THROW(RobotRouter({"/robot_1", "/robot_10"}));
}

// A serialized tf2_msgs/TFMessage with the given child frames.
std::vector<uint8_t> TfMessage(const std::vector<std::string>& children) {
  std::vector<uint8_t> out;
  const auto u32 = [&out](uint32_t v) {
    for (int i = 0; i < 4; ++i)
      out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  const auto str = [&](const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
  };
  u32(static_cast<uint32_t>(children.size()));
  for (const std::string& child : children) {
    u32(7);  // seq
    u32(5);  // stamp.sec
    u32(0);  // stamp.nsec
    str("world");
    str(child);
    out.insert(out.end(), 7 * 8, 0);  // translation, rotation
  }
  return out;
}

TEST(RobotRouter, ChildFramesComeStraightFromASerializedTfMessage) {
  const auto data = TfMessage({"robot_1/base_link", "robot_1/tool_frame"});
  const auto frames = ParseTfChildFrames(data.data(), data.size());
  ASSERT_TRUE(frames);
  EXPECT_EQ(*frames, (std::vector<std::string>{"robot_1/base_link",
                                               "robot_1/tool_frame"}));
  EXPECT_TRUE(ParseTfChildFrames(TfMessage({}).data(), 4)->empty());
  // Truncated anywhere: no answer rather than a wrong one.
  for (size_t cut = 0; cut < data.size(); cut += 7) {
    EXPECT_FALSE(ParseTfChildFrames(data.data(), cut)) << cut;
  }
  EXPECT_FALSE(ParseTfChildFrames(nullptr, 0));
}

}  // namespace
}  // namespace oril_recorder
