// oril_dataset inspect's per-dimension statistics on a bag of known
// signals: joint positions and velocities, commands, image sizes (raw,
// png and jpeg headers), NaNs counted apart, unknown types counted only.
#include "oril_recorder/signal_stats.h"

#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace oril_recorder {
namespace {

const Spread& Find(const TopicSignals& topic, const std::string& name) {
  for (const auto& [n, spread] : topic.dimensions) {
    if (n == name) return spread;
  }
  ADD_FAILURE() << "no dimension " << name;
  static const Spread kNone;
  return kNone;
}

// A 3x2 png's first 24 bytes: signature, IHDR length, "IHDR", size.
std::vector<uint8_t> PngHeader(uint32_t w, uint32_t h) {
  std::vector<uint8_t> d = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',
                            0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (const uint32_t v : {w, h}) {
    for (int s = 24; s >= 0; s -= 8) d.push_back((v >> s) & 0xff);
  }
  return d;
}

// SOI, an APP0 segment, then SOF0 with height 480, width 640.
std::vector<uint8_t> JpegHeader() {
  return {0xff, 0xd8, 0xff, 0xe0, 0x00, 0x04, 0x00, 0x00, 0xff, 0xc0,
          0x00, 0x11, 0x08, 0x01, 0xe0, 0x02, 0x80, 0x03, 0x00, 0x00};
}

TEST(SignalStats, PerDimensionSpreadsCountsAndImageSizes) {
  char pattern[] = "/tmp/oril_signals_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string path = std::string(pattern) + "/e.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 10; ++k) {
      const ros::Time t(1.0 + k);
      sensor_msgs::JointState js;
      js.header.stamp = t;
      js.name = {"a", "b"};
      js.position = {0.1 * k, k == 3 ? NAN : -1.0};
      js.velocity = {1.0, 2.0};
      bag.write("/joint_states", t, js);
      oril_msgs::ActionCommand command;
      command.header.stamp = t;
      command.name = {"a"};
      command.velocity = {k % 2 ? 0.5 : -0.5};
      bag.write("/command", t, command);
      sensor_msgs::Image image;
      image.width = 64;
      image.height = 48;
      image.encoding = "rgb8";
      bag.write("/camera/image_raw", t, image);
      sensor_msgs::CompressedImage compressed;
      compressed.format = k < 4 ? "png" : "jpeg";
      compressed.data = k < 4 ? PngHeader(3, 2) : JpegHeader();
      bag.write("/camera/image_raw/compressed", t, compressed);
      std_msgs::String note;
      bag.write("/note", t, note);
    }
  }
  SignalStats stats;
  AddBagSignals(path, &stats);
  EXPECT_EQ(stats.bags, 1);
  const TopicSignals& joints = stats.topics.at("/joint_states");
  EXPECT_EQ(joints.messages, 10);
  const Spread& a = Find(joints, "a position");
  EXPECT_EQ(a.n, 10);
  EXPECT_NEAR(a.min, 0.0, 1e-12);
  EXPECT_NEAR(a.max, 0.9, 1e-12);
  EXPECT_NEAR(a.mean, 0.45, 1e-12);
  EXPECT_EQ(Find(joints, "b position").n, 9);
  EXPECT_EQ(Find(joints, "b position NOT FINITE").n, 1);
  EXPECT_EQ(Find(joints, "b velocity").mean, 2.0);
  const Spread& command = Find(stats.topics.at("/command"), "a velocity");
  EXPECT_EQ(command.min, -0.5);
  EXPECT_EQ(command.max, 0.5);
  EXPECT_EQ(stats.topics.at("/camera/image_raw").image_sizes.at("64x48 rgb8"),
            10);
  const auto& sizes =
      stats.topics.at("/camera/image_raw/compressed").image_sizes;
  EXPECT_EQ(sizes.at("3x2 png"), 4);
  EXPECT_EQ(sizes.at("640x480 jpeg"), 6);
  EXPECT_EQ(stats.topics.at("/note").messages, 10);
  EXPECT_TRUE(stats.topics.at("/note").dimensions.empty());
  const std::string text = FormatSignals(stats);
  EXPECT_NE(text.find("/joint_states (sensor_msgs/JointState): 10 messages"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("640x480 jpeg: 6"), std::string::npos) << text;
  std::filesystem::remove_all(pattern);
}

TEST(SignalStats, UnreadableBagNamesTheFile) {
  SignalStats stats;
  EXPECT_THROW(
      {
        try {
          AddBagSignals("/tmp/no_such_oril_bag.bag", &stats);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("no_such_oril_bag"),
                    std::string::npos);
          throw;
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace oril_recorder
