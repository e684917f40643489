// oril_dataset preview on a bag of known content: the strip shows the
// camera frames spread over the episode (raw and jpeg alike), a panel per
// stream, the reward panel only in an annotated bag; a bag with nothing
// to show is an error naming it.
#include "oril_recorder/episode_preview.h"

#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32.h>
#include <std_msgs/String.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace oril_recorder {
namespace {

constexpr int kSteps = 40;

// Frame k is a solid colour: red rises with k (so the strip's order shows).
void WriteEpisode(const std::string& path, bool jpeg, bool reward) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int k = 0; k < kSteps; ++k) {
    const ros::Time t(10.0 + 0.05 * k);
    const uint8_t red = static_cast<uint8_t>(k * 6);
    if (jpeg) {
      cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(30, 60, red));
      sensor_msgs::CompressedImage image;
      image.header.stamp = t;
      image.format = "bgr8; jpeg compressed bgr8";
      cv::imencode(".jpg", bgr, image.data, {cv::IMWRITE_JPEG_QUALITY, 95});
      bag.write("/camera/image_raw/compressed", t, image);
    } else {
      sensor_msgs::Image image;
      image.header.stamp = t;
      image.width = 64;
      image.height = 48;
      image.encoding = "rgb8";
      image.step = 64 * 3;
      image.data.resize(64 * 48 * 3);
      for (size_t i = 0; i < image.data.size(); i += 3) {
        image.data[i] = red;
        image.data[i + 1] = 60;
        image.data[i + 2] = 30;
      }
      bag.write("/camera/image_raw", t, image);
    }
    sensor_msgs::JointState js;
    js.header.stamp = t;
    js.name = {"j1", "j2"};
    js.position = {std::sin(0.1 * k), 0.5};
    bag.write("/joint_states", t, js);
    oril_msgs::ActionCommand command;
    command.header.stamp = t;
    command.name = {"j1", "j2"};
    command.velocity = {0.1 * std::cos(0.1 * k), 0.0};
    bag.write("/command", t, command);
    if (reward) {
      std_msgs::Float32 r;
      r.data = 0.02f * k;
      bag.write("/reward", t, r);
    }
  }
}

class EpisodePreviewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/oril_preview_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(EpisodePreviewTest, StripAndPanelsOfARawEpisode) {
  WriteEpisode(dir_ + "/e.bag", false, false);
  PreviewOptions options;
  options.frames = 4;
  options.width = 800;
  const PreviewContents c =
      WriteEpisodePreview(dir_ + "/e.bag", dir_ + "/e.png", options);
  EXPECT_EQ(c.frames, 4);
  EXPECT_EQ(c.joints, 2);
  EXPECT_EQ(c.command_dimensions, 2);
  EXPECT_FALSE(c.reward);
  const cv::Mat png = cv::imread(dir_ + "/e.png");
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 800);
  EXPECT_EQ(png.rows, c.height);
  // Tiles of 200 px, 150 px high, below a 40 px title: the first frame
  // (red 0) and the last (red 234), as BGR.
  const cv::Vec3b first = png.at<cv::Vec3b>(40 + 20, 100);
  const cv::Vec3b last = png.at<cv::Vec3b>(40 + 20, 700);
  EXPECT_EQ(first, cv::Vec3b(30, 60, 0));
  EXPECT_EQ(last, cv::Vec3b(30, 60, 234));
  EXPECT_EQ(c.height, 40 + 150 + 2 * 180);  // strip + joints + commands
}

TEST_F(EpisodePreviewTest, JpegFramesAndTheLearnedRewardOfAnAnnotatedBag) {
  WriteEpisode(dir_ + "/e.bag", true, true);
  PreviewOptions options;
  options.frames = 2;
  options.width = 400;
  const PreviewContents c =
      WriteEpisodePreview(dir_ + "/e.bag", dir_ + "/e.png", options);
  EXPECT_EQ(c.frames, 2);
  EXPECT_TRUE(c.reward);
  EXPECT_EQ(c.height, 40 + 150 + 3 * 180);
  const cv::Mat png = cv::imread(dir_ + "/e.png");
  const cv::Vec3b last = png.at<cv::Vec3b>(40 + 20, 300);
  EXPECT_NEAR(last[2], 234, 4);  // jpeg, quality 95
}

TEST_F(EpisodePreviewTest, NothingToShowIsAnErrorNamingTheBag) {
  {
    rosbag::Bag bag(dir_ + "/empty.bag", rosbag::bagmode::Write);
    std_msgs::String note;
    bag.write("/note", ros::Time(1.0), note);
  }
  try {
    WriteEpisodePreview(dir_ + "/empty.bag", dir_ + "/e.png");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.bag"), std::string::npos);
  }
}

}  // namespace
}  // namespace oril_recorder
