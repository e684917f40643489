// Deployment sees what training saw: the observations the assembler builds
// from a bag's messages, fed one by one as the policy node gets them, equal
// the steps the bag converter makes of the same bag.
#include "oril_learning/deploy/observation_assembler.h"

#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "oril_learning/ros/bag_converter.h"
#include "synthetic_bags.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;
using namespace testing_bags;  // NOLINT: test helpers

constexpr int kPoses = 2;  // objects in the appended object_poses

int64_t Ns(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }

// Adds object_poses (2 poses, 20 Hz, 3 ms after each step) to a bag.
void AppendPoses(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Append);
  for (int k = 0; k < kSteps; ++k) {
    geometry_msgs::PoseArray poses;
    poses.header.stamp = At(kStart + k * kControl + 0.003);
    for (int p = 0; p < kPoses; ++p) {
      geometry_msgs::Pose pose;
      pose.position.x = k + 0.1 * p;
      pose.orientation.w = 1.0;
      poses.poses.push_back(pose);
    }
    bag.write("/object_poses", poses.header.stamp, poses);
  }
}

class ObservationAssemblerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/oril_assembler_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    bag_ = dir_ + "/demo_0.bag";
    WriteBag(bag_, {"d0"});
    AppendPoses(bag_);
    config_ = Config(dir_);
    // Poses 3 ms after the step stamp fall outside [t - tol, t]: the
    // previous step's message is chosen, by both sides alike.
    config_.vectors.push_back(
        {"object_poses", "object_poses", "geometry_msgs/PoseArray", 0});
    config_.alignment_tolerance = 0.06;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Feeds every message of the bag, in bag order, as the node would.
  void Feed(ObservationAssembler* assembler) const {
    rosbag::Bag bag(bag_, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      const int64_t receipt = Ns(m.getTime());
      if (m.getTopic() == "/joint_states") {
        assembler->AddJointState(*m.instantiate<sensor_msgs::JointState>(),
                                 receipt);
      } else if (m.getTopic() == "/camera/image_raw") {
        assembler->AddImage(0, *m.instantiate<sensor_msgs::Image>(), receipt);
      } else if (m.getTopic() == "/camera/image_raw/compressed") {
        assembler->AddCompressedImage(
            0, *m.instantiate<sensor_msgs::CompressedImage>(), receipt);
      } else if (m.getTopic() == "/side_camera/image_raw") {
        assembler->AddImage(1, *m.instantiate<sensor_msgs::Image>(), receipt);
      } else if (m.getTopic() == "/object_poses") {
        assembler->AddVector(0, *m.instantiate<geometry_msgs::PoseArray>(),
                             receipt);
      } else if (m.getTopic() == "/tf") {
        assembler->AddTf(*m.instantiate<tf2_msgs::TFMessage>(), false);
      }
    }
  }

  std::string dir_, bag_;
  DatasetConfig config_;
};

TEST_F(ObservationAssemblerTest, EqualsTheBagConverterOnTheSameMessages) {
  std::vector<int64_t> sizes;
  const std::vector<ConvertedEpisode> episodes =
      ConvertBag(bag_, config_, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  ASSERT_EQ(sizes, (std::vector<int64_t>{kPoses * 7}));
  const ObservationSpec spec = SpecFor(config_, sizes);
  ObservationAssembler assembler(config_, spec, 1000);
  Feed(&assembler);
  int compared = 0;
  for (const ConvertedStep& step : episodes[0].steps) {
    AssemblyFailure failure;
    std::string detail;
    const auto live = assembler.Assemble(step.stamp, &failure, &detail);
    ASSERT_TRUE(live) << "step at " << step.stamp << ": " << detail;
    EXPECT_EQ(live->observation.vectors, step.observation.vectors);
    EXPECT_EQ(live->observation.image, step.observation.image);
    EXPECT_EQ(live->observation.image.size(), 64u * 48u * 3u);
    EXPECT_LE(live->oldest_stamp, step.stamp);
    ++compared;
  }
  // The first step has no earlier object_poses within [t - tol, t].
  EXPECT_GE(compared, kSteps - 1);
}

// A jpeg camera (image_raw/compressed): the live node decodes and resizes
// it exactly as the converter does.
TEST_F(ObservationAssemblerTest, CompressedCameraGivesTheConvertersImages) {
  BagOptions jpeg;
  jpeg.episode_id = "d0";
  jpeg.camera_format = "jpeg";
  jpeg.textured_camera = true;
  WriteBag(bag_, jpeg);
  AppendPoses(bag_);
  config_.image.topic = "camera/image_raw/compressed";
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(bag_, config_, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  ObservationAssembler assembler(config_, SpecFor(config_, sizes), 1000);
  Feed(&assembler);
  int compared = 0;
  for (const ConvertedStep& step : episodes[0].steps) {
    AssemblyFailure failure;
    std::string detail;
    const auto live = assembler.Assemble(step.stamp, &failure, &detail);
    ASSERT_TRUE(live) << "step at " << step.stamp << ": " << detail;
    EXPECT_EQ(live->observation.image, step.observation.image);
    ++compared;
  }
  EXPECT_GE(compared, kSteps - 1);
}

TEST_F(ObservationAssemblerTest, HalfRateCameraGivesTheConvertersImages) {
  // The live node applies the converter's image age rule: the latest image
  // at or before the step, up to image.max_age old.
  BagOptions slow;
  slow.episode_id = "d0";
  slow.camera_every = 2;
  WriteBag(bag_, slow);
  AppendPoses(bag_);
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(bag_, config_, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  ObservationAssembler assembler(config_, SpecFor(config_, sizes), 1000);
  Feed(&assembler);
  // Every step but the first (no earlier object_poses) is kept.
  EXPECT_EQ(episodes[0].steps.size(), static_cast<size_t>(kSteps - 1));
  for (const ConvertedStep& step : episodes[0].steps) {
    AssemblyFailure failure;
    std::string detail;
    const auto live = assembler.Assemble(step.stamp, &failure, &detail);
    ASSERT_TRUE(live) << "step at " << step.stamp << ": " << detail;
    EXPECT_EQ(live->observation.image, step.observation.image);
  }
}

// Adds a second camera on /side_camera/image_raw: an rgb8 image of the
// model's size at each control step but `skipped`, every pixel (k, 7, 9).
void AppendSideCamera(const std::string& path, int width, int height,
                      int skipped) {
  rosbag::Bag bag(path, rosbag::bagmode::Append);
  for (int k = 0; k < kSteps; ++k) {
    if (k == skipped) continue;
    sensor_msgs::Image image;
    image.header.stamp = At(kStart + k * kControl);
    image.encoding = "rgb8";
    image.width = width;
    image.height = height;
    image.step = width * 3;
    for (int p = 0; p < width * height; ++p) {
      image.data.insert(image.data.end(), {static_cast<uint8_t>(k), 7, 9});
    }
    bag.write("/side_camera/image_raw", image.header.stamp, image);
  }
}

// Two cameras: each step's image is the first camera's and the second's
// side by side, row by row, in the converter and the live node alike; a
// step without the second camera's image is missing, named by its topic.
TEST_F(ObservationAssemblerTest, TwoCamerasSitSideBySide) {
  constexpr int kSkipped = 6;
  std::vector<int64_t> sizes;
  const std::vector<ConvertedEpisode> one = ConvertBag(bag_, config_, &sizes);
  AppendSideCamera(bag_, config_.image.width, config_.image.height, kSkipped);
  config_.image.more_topics = {"side_camera/image_raw"};
  config_.image.max_age = 0.01;  // the step's own images only
  const std::vector<ConvertedEpisode> two = ConvertBag(bag_, config_, &sizes);
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(two.size(), 1u);
  // The step without the side camera's image is dropped, and only it.
  ASSERT_EQ(two[0].steps.size(), one[0].steps.size() - 1);
  EXPECT_EQ(two[0].dropped_steps, one[0].dropped_steps + 1);
  const ObservationSpec spec = SpecFor(config_, sizes);
  EXPECT_EQ(spec.image_width, 2 * config_.image.width);
  ObservationAssembler assembler(config_, spec, 1000);
  Feed(&assembler);
  const size_t row = static_cast<size_t>(config_.image.width) * 3;
  size_t s = 0;
  for (const ConvertedStep& step : two[0].steps) {
    while (one[0].steps[s].stamp != step.stamp) ++s;
    const std::vector<uint8_t>& front = one[0].steps[s].observation.image;
    const std::vector<uint8_t>& tiled = step.observation.image;
    ASSERT_EQ(tiled.size(), 2 * front.size());
    const uint8_t k = static_cast<uint8_t>(
        std::llround((step.stamp * 1e-9 - kStart) / kControl));
    for (size_t y = 0; y < static_cast<size_t>(config_.image.height); ++y) {
      ASSERT_TRUE(std::equal(front.begin() + y * row,
                             front.begin() + (y + 1) * row,
                             tiled.begin() + 2 * y * row))
          << "row " << y;
      for (size_t x = 0; x < row; x += 3) {
        ASSERT_EQ(tiled[(2 * y + 1) * row + x], k) << "row " << y;
        ASSERT_EQ(tiled[(2 * y + 1) * row + x + 2], 9) << "row " << y;
      }
    }
    AssemblyFailure failure;
    std::string detail;
    const auto live = assembler.Assemble(step.stamp, &failure, &detail);
    ASSERT_TRUE(live) << "step at " << step.stamp << ": " << detail;
    EXPECT_EQ(live->observation.image, tiled);
  }
  AssemblyFailure failure;
  std::string detail;
  EXPECT_FALSE(assembler.Assemble(Ns(At(kStart + kSkipped * kControl)),
                                  &failure, &detail));
  EXPECT_EQ(failure, AssemblyFailure::kMissing);
  EXPECT_NE(detail.find("side_camera/image_raw"), std::string::npos) << detail;
}

TEST_F(ObservationAssemblerTest, NothingWithinTheToleranceIsMissing) {
  std::vector<int64_t> sizes;
  ConvertBag(bag_, config_, &sizes);
  ObservationAssembler assembler(config_, SpecFor(config_, sizes));
  Feed(&assembler);
  AssemblyFailure failure;
  std::string detail;
  EXPECT_FALSE(assembler.Assemble(Ns(At(kStart - 1.0)), &failure, &detail));
  EXPECT_EQ(failure, AssemblyFailure::kMissing);
  EXPECT_NE(detail.find("joint_states"), std::string::npos) << detail;
}

TEST_F(ObservationAssemblerTest, WrongJointNamesAreASpecMismatch) {
  ObservationAssembler assembler(config_, SpecFor(config_, {kPoses * 7}));
  sensor_msgs::JointState js;
  js.header.stamp = At(kStart);
  js.name = {"j1", "other"};
  js.position = {0.0, 0.0};
  js.velocity = {0.0, 0.0};
  try {
    assembler.AddJointState(js, 0);
    FAIL() << "no mismatch";
  } catch (const SpecMismatch& e) {
    EXPECT_EQ(e.topic(), "joint_states");
    const std::string what = e.what();
    EXPECT_NE(what.find("missing [j2]"), std::string::npos) << what;
    EXPECT_NE(what.find("expected joints [j1, j2]"), std::string::npos) << what;
  }
}

TEST_F(ObservationAssemblerTest, OtherObjectCountIsASpecMismatch) {
  ObservationAssembler assembler(config_, SpecFor(config_, {kPoses * 7}));
  geometry_msgs::PoseArray poses;
  poses.poses.resize(3);
  try {
    assembler.AddVector(0, poses, 0);
    FAIL() << "no mismatch";
  } catch (const SpecMismatch& e) {
    EXPECT_EQ(e.topic(), "object_poses");
    EXPECT_NE(std::string(e.what()).find("expected 2 poses"), std::string::npos)
        << e.what();
  }
}

TEST_F(ObservationAssemblerTest, UnconvertibleImageIsASpecMismatch) {
  ObservationAssembler assembler(config_, SpecFor(config_, {kPoses * 7}));
  sensor_msgs::Image image;
  image.encoding = "16UC1";
  image.width = image.height = 4;
  image.step = 8;
  image.data.resize(32);
  EXPECT_THROW(assembler.AddImage(0, image, 0), SpecMismatch);
}

TEST_F(ObservationAssemblerTest, NonFiniteJointStateFailsThatStepOnly) {
  config_.vectors.clear();
  config_.transforms.clear();
  config_.image.topic.clear();
  ObservationAssembler assembler(config_, SpecFor(config_, {}));
  sensor_msgs::JointState js;
  js.name = {"j1", "j2"};
  js.position = {0.0, std::numeric_limits<double>::quiet_NaN()};
  js.velocity = {0.0, 0.0};
  js.header.stamp = At(kStart);
  assembler.AddJointState(js, 0);
  js.position[1] = 1.0;
  js.header.stamp = At(kStart + kControl);
  assembler.AddJointState(js, 0);
  AssemblyFailure failure;
  std::string detail;
  EXPECT_FALSE(assembler.Assemble(Ns(At(kStart)), &failure, &detail));
  EXPECT_EQ(failure, AssemblyFailure::kNonFinite);
  EXPECT_TRUE(assembler.Assemble(Ns(At(kStart + kControl)), &failure, &detail));
  EXPECT_EQ(assembler.ProprioStamps().size(), 2u);
}

TEST_F(ObservationAssemblerTest, ConfigThatDisagreesWithTheSpecIsRefused) {
  ObservationSpec spec = SpecFor(config_, {kPoses * 7});
  spec.vector_keys[0].second = 5;
  EXPECT_THROW(ObservationAssembler(config_, spec), std::invalid_argument);
}

}  // namespace
}  // namespace oril_learning
