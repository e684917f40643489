// Bags written here with the rosbag API and known content: jittered
// joint-state stamps at 100 Hz, a 640x480 bgr8 camera and commands at 20 Hz,
// tf at 50 Hz, ground-truth status; then the exact transitions are checked,
// and every kind of bad input gets an error naming bag and topic.
#include "oril_learning/ros/bag_dataset.h"

#include <ATen/ATen.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "oril_learning/ros/bag_converter.h"
#include "oril_recorder/episode_labels.h"
#include "oril_recorder/episode_summary.h"
#include "synthetic_bags.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

using namespace testing_bags;  // NOLINT: test helpers

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class BagDatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/oril_bag_dataset_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Bag(const std::string& name) const {
    return dir_ + "/" + name + ".bag";
  }

  std::string dir_;
  std::vector<std::string> log_;
  LogFunction Log() {
    return [this](const std::string& line) { log_.push_back(line); };
  }
};

TEST_F(BagDatasetTest, ConvertsExactlyTheAlignedSteps) {
  WriteBag(Bag("demo_0"), {});
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(Bag("demo_0"), Config(dir_), &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  const ConvertedEpisode& e = episodes[0];
  EXPECT_EQ(e.id, "ep");
  EXPECT_EQ(e.source, "scripted/expert");
  EXPECT_EQ(e.outcome, 1);
  EXPECT_TRUE(e.complete);
  ASSERT_EQ(e.steps.size(), static_cast<size_t>(kSteps));
  for (int k = 0; k < kSteps; ++k) {
    const ConvertedStep& s = e.steps[k];
    const double t = kStart + k * kControl;
    // The joint message this step must take: latest stamp at or before t.
    int expected = -1;
    for (int i = 0; JointStamp(i) <= t + 1e-9; ++i) expected = i;
    ASSERT_GE(expected, 0);
    const auto& proprio = s.observation.vectors.at("proprio");
    ASSERT_EQ(proprio.size(), 4u);  // {j1, j2} x {position, velocity}
    EXPECT_FLOAT_EQ(proprio[0], expected * 0.001f) << "step " << k;
    EXPECT_FLOAT_EQ(proprio[1], 1.0f + expected * 0.001f);
    EXPECT_FLOAT_EQ(proprio[2], -expected * 0.001f);
    EXPECT_FLOAT_EQ(proprio[3], -1.0f);
    EXPECT_FLOAT_EQ(s.action[0], k * 0.1f);
    EXPECT_FLOAT_EQ(s.action[1], k * 0.1f + 0.01f);
    // bgr (k, 100, 200) -> rgb (200, 100, k), resized to 64x48.
    ASSERT_EQ(s.observation.image.size(), 64u * 48u * 3u);
    EXPECT_EQ(s.observation.image[0], 200);
    EXPECT_EQ(s.observation.image[1], 100);
    EXPECT_EQ(s.observation.image[2], k);
    // tf x grows 1 m/s since START, interpolated at the step's stamp.
    EXPECT_NEAR(s.observation.vectors.at("tool_pose")[0], k * kControl, 1e-6);
    EXPECT_FLOAT_EQ(s.observation.vectors.at("tool_pose")[6], 1.0f);
    // Ground truth of (s_k, a_k, s_k+1) is the status of s_k+1.
    const float reward = (std::min(k + 1, kSteps - 1) >= 5) ? 1.0f : 0.0f;
    EXPECT_EQ(*s.reward, reward) << "step " << k;
  }
}

TEST_F(BagDatasetTest, CameraAtHalfTheControlRateKeepsEveryStep) {
  BagOptions slow;
  slow.camera_every = 2;
  WriteBag(Bag("demo_0"), slow);
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(Bag("demo_0"), Config(dir_), &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  const ConvertedEpisode& e = episodes[0];
  EXPECT_EQ(e.dropped_steps, 0) << e.drop_reason;
  ASSERT_EQ(e.steps.size(), static_cast<size_t>(kSteps));
  for (int k = 0; k < kSteps; ++k) {
    // The latest image at or before the step: step 2j + 1 sees image 2j.
    EXPECT_EQ(e.steps[k].observation.image[2], (k / 2) * 2) << k;  // blue
  }
  ASSERT_EQ(e.ages.size(), 2u);  // joint_states, the camera
  EXPECT_EQ(e.ages[1].topic, "/camera/image_raw");
  EXPECT_NEAR(e.ages[1].max, kControl, 1e-6);
  EXPECT_NEAR(e.ages[1].p99, kControl, 1e-6);
  EXPECT_LE(e.ages[0].max, Config(dir_).alignment_tolerance + 1e-9);

  // The old rule (every stream within the alignment tolerance) loses the
  // steps between two images, and says which stream and limit.
  DatasetConfig strict_age = Config(dir_);
  strict_age.image.max_age = strict_age.alignment_tolerance;
  const auto old = ConvertBag(Bag("demo_0"), strict_age, &sizes);
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].dropped_steps, kSteps / 2);
  EXPECT_TRUE(Has(old[0].drop_reason, "camera/image_raw within image.max_age"))
      << old[0].drop_reason;

  // The ages survive the cache and reach the dataset's episodes (the
  // demonstration first).
  WriteBag(Bag("u_1"), {"u1", "scripted/random"});
  const CachedDataset data = LoadBagDataset(Config(dir_), Log());
  ASSERT_EQ(data.episodes.size(), 2u);
  ASSERT_EQ(data.episodes[0].id, "ep");
  ASSERT_EQ(data.episodes[0].ages.size(), 2u);
  EXPECT_NEAR(data.episodes[0].ages[1].max, kControl, 1e-6);
  const CachedDataset mapped = LoadBagDataset(Config(dir_), Log());
  ASSERT_EQ(mapped.episodes[0].ages.size(), 2u);
  EXPECT_NEAR(mapped.episodes[0].ages[1].p99, kControl, 1e-6);
  // An image at every step: never older than the step.
  EXPECT_NEAR(mapped.episodes[1].ages[1].max, 0.0, 1e-6);
}

// Evaluating a policy on recorded episodes (evaluate_offline) needs some
// episodes, not both kinds: demonstrations alone load for evaluation and
// are refused for training, naming the key to check.
TEST_F(BagDatasetTest, DemonstrationsAloneLoadForEvaluationNotForTraining) {
  WriteBag(Bag("demo_0"), {});
  DatasetConfig config = Config(dir_);
  config.unlabeled.bags.clear();
  const CachedDataset data =
      LoadBagDataset(config, Log(), DatasetPurpose::kEvaluation);
  ASSERT_EQ(data.episodes.size(), 1u);
  EXPECT_EQ(data.episodes[0].label, EpisodeLabel::kDemonstration);
  try {
    LoadBagDataset(config, Log());
    FAIL() << "training without unlabeled episodes was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Has(error.what(), "unlabeled.bags")) << error.what();
  }
}

// A camera recorded compressed (image_raw/compressed, as most labs record
// it) converts like its raw twin: png exactly, jpeg at quality 90 within a
// small error after the same resize (measured: printed).
TEST_F(BagDatasetTest, CompressedCameraConvertsLikeItsRawTwin) {
  BagOptions raw;
  raw.textured_camera = true;
  WriteBag(Bag("demo_raw"), raw);
  std::vector<int64_t> sizes;
  const auto reference = ConvertBag(Bag("demo_raw"), Config(dir_), &sizes);
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(reference[0].steps.size(), static_cast<size_t>(kSteps));
  DatasetConfig compressed_config = Config(dir_);
  compressed_config.image.topic = "camera/image_raw/compressed";
  for (const std::string format : {"png", "jpeg"}) {
    SCOPED_TRACE(format);
    BagOptions compressed = raw;
    compressed.camera_format = format;
    WriteBag(Bag("demo_" + format), compressed);
    const auto episodes =
        ConvertBag(Bag("demo_" + format), compressed_config, &sizes);
    ASSERT_EQ(episodes.size(), 1u);
    ASSERT_EQ(episodes[0].steps.size(), reference[0].steps.size());
    double total = 0.0;
    int largest = 0;
    size_t values = 0;
    for (size_t k = 0; k < episodes[0].steps.size(); ++k) {
      const auto& got = episodes[0].steps[k].observation.image;
      const auto& want = reference[0].steps[k].observation.image;
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        const int error = std::abs(int{got[i]} - int{want[i]});
        total += error;
        largest = std::max(largest, error);
      }
      values += got.size();
      EXPECT_EQ(episodes[0].steps[k].observation.vectors,
                reference[0].steps[k].observation.vectors);
    }
    const double mean = total / static_cast<double>(values);
    std::printf("[ %s ] mean |error| %.3f, max %d (of 255)\n", format.c_str(),
                mean, largest);
    if (format == "png") {
      EXPECT_EQ(largest, 0) << "png is lossless";
    } else {
      EXPECT_LT(mean, 1.0);
      EXPECT_LE(largest, 8);
    }
  }
  // A frame whose bytes are no image: the error names bag, topic and why.
  BagOptions bad = raw;
  bad.camera_format = "jpeg";
  WriteBag(Bag("demo_bad"), bad);
  {
    rosbag::Bag bag(Bag("demo_bad"), rosbag::bagmode::Append);
    sensor_msgs::CompressedImage junk;
    junk.header.stamp = At(kStart + 0.5 * kControl);
    junk.format = "jpeg";
    junk.data = {1, 2, 3};
    bag.write("/camera/image_raw/compressed", junk.header.stamp, junk);
  }
  try {
    ConvertBag(Bag("demo_bad"), compressed_config, &sizes);
    ADD_FAILURE() << "junk converted";
  } catch (const std::exception& error) {
    EXPECT_TRUE(Has(error.what(), "demo_bad")) << error.what();
    EXPECT_TRUE(Has(error.what(), "camera/image_raw/compressed"))
        << error.what();
    EXPECT_TRUE(Has(error.what(), "does not decode")) << error.what();
  }
}

// A lab's bag as the kinova-ros driver's commands were recorded
// (kinova_msgs/JointVelocity, deg/s; kinova_msgs is not installed here):
// the same actions in rad/s as the ActionCommand twin.
TEST_F(BagDatasetTest, KinovaJointVelocityCommandsConvertWithoutKinovaMsgs) {
  WriteBag(Bag("demo_0"), BagOptions{});
  std::vector<int64_t> sizes;
  const auto reference = ConvertBag(Bag("demo_0"), Config(dir_), &sizes);
  BagOptions kinova;
  kinova.kinova_command = true;
  WriteBag(Bag("demo_kinova"), kinova);
  DatasetConfig config = Config(dir_);
  config.action.topic = "j2n6s300_driver/in/joint_velocity";
  config.action.type = "kinova_msgs/JointVelocity";
  const auto episodes = ConvertBag(Bag("demo_kinova"), config, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  ASSERT_EQ(episodes[0].steps.size(), reference[0].steps.size());
  for (size_t k = 0; k < episodes[0].steps.size(); ++k) {
    const auto& got = episodes[0].steps[k].action;
    const auto& want = reference[0].steps[k].action;
    ASSERT_EQ(got.size(), want.size());
    for (size_t j = 0; j < got.size(); ++j) {
      EXPECT_NEAR(got[j], want[j], 1e-5) << "step " << k << " joint " << j;
    }
  }
  // Another message under the name: refused, naming the md5sums.
  BagOptions other = kinova;
  other.kinova_md5 = "0123456789abcdef0123456789abcdef";
  WriteBag(Bag("demo_other"), other);
  try {
    ConvertBag(Bag("demo_other"), config, &sizes);
    ADD_FAILURE() << "a foreign JointVelocity converted";
  } catch (const std::exception& error) {
    EXPECT_TRUE(Has(error.what(), "demo_other")) << error.what();
    EXPECT_TRUE(Has(error.what(), "bf16c4e5154848a0767d1aaab0a4796b"))
        << error.what();
  }
}

TEST_F(BagDatasetTest, NamespacedRobotWithPrefixedFramesGivesTheSameSteps) {
  // Multi-robot recording: /robot_2/... topics, robot_2/... frames on /tf.
  WriteBag(Bag("plain"), {});
  BagOptions robot;
  robot.ns = "/robot_2";
  robot.frame_prefix = "robot_2";
  WriteBag(Bag("robot_2"), robot);
  // A namespaced robot whose frames are not prefixed (one robot per tf).
  BagOptions shared_frames;
  shared_frames.ns = "/robot_3";
  WriteBag(Bag("robot_3"), shared_frames);
  std::vector<int64_t> sizes;
  const auto plain = ConvertBag(Bag("plain"), Config(dir_), &sizes);
  EXPECT_EQ(plain[0].robot, "");
  for (const char* name : {"robot_2", "robot_3"}) {
    const auto episodes = ConvertBag(Bag(name), Config(dir_), &sizes);
    ASSERT_EQ(episodes.size(), 1u) << name;
    EXPECT_EQ(episodes[0].robot, name);
    ASSERT_EQ(episodes[0].steps.size(), plain[0].steps.size()) << name;
    EXPECT_EQ(episodes[0].dropped_steps, 0) << episodes[0].drop_reason;
    for (size_t k = 0; k < plain[0].steps.size(); ++k) {
      EXPECT_EQ(episodes[0].steps[k].observation.vectors,
                plain[0].steps[k].observation.vectors)
          << name << " step " << k;
      EXPECT_EQ(episodes[0].steps[k].action, plain[0].steps[k].action);
    }
  }
  // Frames of another robot do not stand in for this robot's.
  BagOptions other;
  other.ns = "/robot_4";
  other.frame_prefix = "robot_5";
  WriteBag(Bag("robot_4"), other);
  const auto episodes = ConvertBag(Bag("robot_4"), Config(dir_), &sizes);
  EXPECT_TRUE(episodes.empty() || episodes[0].steps.empty());
}

TEST_F(BagDatasetTest,
       StepsWithoutObservationWithinToleranceAreDroppedAndCounted) {
  WriteBag(Bag("demo_0"), {});
  DatasetConfig config = Config(dir_);
  config.alignment_tolerance = 0.004;  // shorter than the joint period
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(Bag("demo_0"), config, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  // Steps 2, 5 and 8 see their nearest earlier joint message 12 ms before.
  EXPECT_EQ(episodes[0].steps.size(), static_cast<size_t>(kSteps - 3));
  EXPECT_EQ(episodes[0].dropped_steps, 3);
  EXPECT_TRUE(Has(episodes[0].drop_reason, "/joint_states"))
      << episodes[0].drop_reason;
}

TEST_F(BagDatasetTest, LabelsBuildsTheCacheAndMapsItOnRestart) {
  WriteBag(Bag("demo_0"), {"d0"});
  WriteBag(Bag("other_1"), {"u1", "scripted/random"});
  WriteBag(Bag("other_2"), {"u2", "scripted/noisy_0.5"});
  const DatasetConfig config = Config(dir_);
  const CachedDataset first = LoadBagDataset(config, Log());
  ASSERT_EQ(first.episodes.size(), 3u);
  EXPECT_EQ(first.episodes[0].id, "d0");
  EXPECT_EQ(first.episodes[0].label, EpisodeLabel::kDemonstration);
  EXPECT_EQ(first.episodes[1].label, EpisodeLabel::kUnlabeled);
  EXPECT_EQ(first.dataset.num_steps(), 3 * kSteps);
  EXPECT_EQ(first.dataset.spec().state_size(), 4 + 7);
  EXPECT_TRUE(first.dataset.has_rewards());
  ASSERT_TRUE(first.dataset.image().defined());
  EXPECT_EQ(first.dataset.image().size(1), 48);
  ASSERT_EQ(first.stamps.size(0), 3 * kSteps);
  EXPECT_EQ(first.stamps[1].item<int64_t>(),
            static_cast<int64_t>(At(kStart + kControl).toNSec()));

  log_.clear();
  const CachedDataset second = LoadBagDataset(config, Log());
  EXPECT_EQ(second.path, first.path);
  EXPECT_NE(log_.front().find("mapped cache"), std::string::npos)
      << log_.front();
  EXPECT_TRUE(at::equal(first.dataset.state(), second.dataset.state()));
  EXPECT_TRUE(at::equal(first.dataset.image(), second.dataset.image()));
  EXPECT_TRUE(at::equal(first.dataset.actions(), second.dataset.actions()));

  // The key names bags by path, size, time and inode, not by content:
  // the same bytes copied elsewhere and back keep nothing stale, but a byte
  // changed in place behind a restored time is seen only by a full check.
  {
    const std::string path = Bag("other_1");
    struct stat before {};
    ASSERT_EQ(stat(path.c_str(), &before), 0);
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(before.st_size / 2));
    f.put('\x5a');
    f.close();
    const timespec times[2] = {before.st_atim, before.st_mtim};
    ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
    log_.clear();
    EXPECT_EQ(LoadBagDataset(config, Log()).path, first.path);
    DatasetConfig verify = config;
    verify.verify_cache = true;
    log_.clear();
    try {
      EXPECT_NE(LoadBagDataset(verify, Log()).path, first.path);
    } catch (const std::exception&) {
      // The changed byte may break the bag: converting found it.
    }
    EXPECT_NE(log_.front().find("converting"), std::string::npos)
        << log_.front();
  }

  // A changed bag is a new key: converted again, never a stale cache.
  WriteBag(Bag("other_1"), {"u1", "scripted/random"});
  WriteBag(Bag("other_2"), {"u2", "scripted/noisy_0.5", true, "rgb8"});
  log_.clear();
  const CachedDataset third = LoadBagDataset(config, Log());
  EXPECT_NE(third.path, first.path);
  EXPECT_NE(log_.front().find("converting"), std::string::npos);

  // So is a changed conversion setting: every field that shapes the arrays.
  const auto converted_again = [&](const DatasetConfig& changed,
                                   const std::string& what) {
    log_.clear();
    const CachedDataset other = LoadBagDataset(changed, Log());
    EXPECT_NE(other.path, third.path) << what;
    EXPECT_NE(log_.front().find("converting"), std::string::npos) << what;
  };
  DatasetConfig tolerance = config;
  tolerance.alignment_tolerance = 0.02;
  converted_again(tolerance, "alignment_tolerance");
  DatasetConfig image_size = config;
  image_size.image.width = 32;
  converted_again(image_size, "image.width");
  DatasetConfig image_age = config;
  image_age.image.max_age = 0.1;
  converted_again(image_age, "image.max_age");
  DatasetConfig rotation = config;
  rotation.transforms[0].rotation = false;
  converted_again(rotation, "transforms[0].rotation");
}

// Bags convert in parallel but are written in order: one thread or one per
// bag give the same cache, episode by episode and byte for byte.
TEST_F(BagDatasetTest, ParallelConversionGivesTheSerialCache) {
  WriteBag(Bag("demo_0"), {"d0"});
  for (int i = 1; i <= 5; ++i) {
    WriteBag(Bag("other_" + std::to_string(i)),
             {"u" + std::to_string(i), "scripted/random"});
  }
  DatasetConfig serial = Config(dir_);
  serial.conversion_threads = 1;
  serial.cache_dir = dir_ + "/serial_cache";
  DatasetConfig parallel = Config(dir_);
  parallel.conversion_threads = 6;
  parallel.cache_dir = dir_ + "/parallel_cache";
  const CachedDataset a = LoadBagDataset(serial, Log());
  const CachedDataset b = LoadBagDataset(parallel, Log());
  ASSERT_EQ(a.episodes.size(), 6u);
  ASSERT_EQ(b.episodes.size(), a.episodes.size());
  for (size_t e = 0; e < a.episodes.size(); ++e) {
    EXPECT_EQ(a.episodes[e].id, b.episodes[e].id);
    EXPECT_EQ(a.episodes[e].bag, b.episodes[e].bag);
  }
  EXPECT_TRUE(at::equal(a.dataset.state(), b.dataset.state()));
  EXPECT_TRUE(at::equal(a.dataset.image(), b.dataset.image()));
  EXPECT_TRUE(at::equal(a.dataset.actions(), b.dataset.actions()));
  EXPECT_TRUE(at::equal(a.stamps, b.stamps));
}

TEST_F(BagDatasetTest, RobotOfEachEpisodeSurvivesTheCache) {
  BagOptions robot;
  robot.episode_id = "r2";
  robot.ns = "/robot_2";
  robot.frame_prefix = "robot_2";
  WriteBag(Bag("demo_0"), robot);
  WriteBag(Bag("other_1"), {"plain"});
  const DatasetConfig config = Config(dir_);
  for (int pass = 0; pass < 2; ++pass) {  // converted, then mapped
    log_.clear();
    const CachedDataset data = LoadBagDataset(config, Log());
    ASSERT_FALSE(log_.empty());
    EXPECT_NE(log_.front().find(pass == 0 ? "converting" : "mapped cache"),
              std::string::npos)
        << log_.front();
    ASSERT_EQ(data.episodes.size(), 2u);
    EXPECT_EQ(data.episodes[0].robot, "robot_2") << "pass " << pass;
    EXPECT_EQ(data.episodes[1].robot, "") << "pass " << pass;
  }
}

TEST_F(BagDatasetTest, SelectsDemonstrationsBySource) {
  WriteBag(Bag("a"), {"a", "teleop"});
  WriteBag(Bag("b"), {"b", "scripted/random"});
  DatasetConfig config = Config(dir_);
  config.demonstrations.bags = {dir_ + "/*.bag"};
  config.demonstrations.sources = {"teleop"};
  const CachedDataset data = LoadBagDataset(config, Log());
  ASSERT_EQ(data.episodes.size(), 2u);
  EXPECT_EQ(data.episodes[0].label, EpisodeLabel::kDemonstration);
  EXPECT_EQ(data.episodes[1].label, EpisodeLabel::kUnlabeled);
}

TEST_F(BagDatasetTest, LabelsGivenAfterRecordingSelectAndDiscardEpisodes) {
  WriteBag(Bag("a"), {"a", "teleop"});
  WriteBag(Bag("b"), {"b", "teleop"});
  WriteBag(Bag("c"), {"c", "teleop"});
  oril_recorder::EpisodeLabels labels;
  labels.Set("a", {oril_recorder::kRoleDemonstration, std::nullopt});
  labels.Set("b", {"", oril_recorder::kOutcomeFailure});  // END said success
  labels.Set("c", {oril_recorder::kRoleDiscard, std::nullopt});
  labels.Save(dir_);
  DatasetConfig config = Config(dir_);
  config.demonstrations.bags = {dir_ + "/*.bag"};
  config.demonstrations.labels = {"demonstration"};
  const CachedDataset data = LoadBagDataset(config, Log());
  ASSERT_EQ(data.episodes.size(), 2u);
  EXPECT_EQ(data.episodes[0].id, "a");
  EXPECT_EQ(data.episodes[0].label, EpisodeLabel::kDemonstration);
  EXPECT_EQ(data.episodes[1].id, "b");
  EXPECT_EQ(data.episodes[1].label, EpisodeLabel::kUnlabeled);
  EXPECT_EQ(data.episodes[1].outcome, oril_recorder::kOutcomeFailure);
  EXPECT_TRUE(std::any_of(log_.begin(), log_.end(), [](const std::string& l) {
    return Has(l, "'c' is labelled discard") && Has(l, "labels.yaml");
  }));
  // Labels changed later: the cache is not reused, no bag was rewritten.
  const auto bag_time = fs::last_write_time(Bag("c"));
  labels.Set("c", {});
  labels.Save(dir_);
  log_.clear();
  const CachedDataset again = LoadBagDataset(config, Log());
  EXPECT_EQ(again.episodes.size(), 3u);
  EXPECT_TRUE(Has(log_.front(), "converting")) << log_.front();
  EXPECT_EQ(fs::last_write_time(Bag("c")), bag_time);
}

TEST_F(BagDatasetTest, BadLabelsFileRefusesTheDatasetNamingIt) {
  WriteBag(Bag("demo_0"), {"d0"});
  WriteBag(Bag("other_1"), {"u1"});
  std::ofstream(dir_ + "/labels.yaml") << "d0: {role: expert}\n";
  try {
    LoadBagDataset(Config(dir_), Log());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Has(error.what(), dir_ + "/labels.yaml")) << error.what();
  }
}

// Runs the conversion of one bad bag and returns the error text.
std::string ConversionError(const std::string& bag,
                            const DatasetConfig& config) {
  std::vector<int64_t> sizes;
  try {
    ConvertBag(bag, config, &sizes);
  } catch (const BagConversionError& error) {
    return error.what();
  }
  return "";
}

TEST_F(BagDatasetTest, MissingTopicNamesBagAndTopic) {
  BagOptions options;
  options.skip_camera = true;
  WriteBag(Bag("demo_0"), options);
  const std::string error = ConversionError(Bag("demo_0"), Config(dir_));
  EXPECT_TRUE(Has(error, "demo_0.bag") && Has(error, "camera/image_raw"))
      << error;
}

TEST_F(BagDatasetTest, WrongImageEncodingNamesBagAndTopic) {
  BagOptions options;
  options.image_encoding = "32FC1";
  WriteBag(Bag("demo_0"), options);
  const std::string error = ConversionError(Bag("demo_0"), Config(dir_));
  EXPECT_TRUE(Has(error, "demo_0.bag") && Has(error, "/camera/image_raw") &&
              Has(error, "32FC1"))
      << error;
}

TEST_F(BagDatasetTest, NanInJointStatesNamesBagTopicAndJoint) {
  BagOptions options;
  options.nan_joint = true;
  WriteBag(Bag("demo_0"), options);
  const std::string error = ConversionError(Bag("demo_0"), Config(dir_));
  EXPECT_TRUE(Has(error, "/joint_states") && Has(error, "position of j1"))
      << error;
}

TEST_F(BagDatasetTest, MismatchedActionNamesAreNamed) {
  BagOptions options;
  options.command_joint = "j9";
  WriteBag(Bag("demo_0"), options);
  const std::string error = ConversionError(Bag("demo_0"), Config(dir_));
  EXPECT_TRUE(Has(error, "/command") && Has(error, "'j2'")) << error;
}

TEST_F(BagDatasetTest, TruncatedBagIsUnreadableNotACrash) {
  WriteBag(Bag("demo_0"), {});
  fs::resize_file(Bag("demo_0"), fs::file_size(Bag("demo_0")) / 2);
  const std::string error = ConversionError(Bag("demo_0"), Config(dir_));
  EXPECT_TRUE(Has(error, "demo_0.bag") && Has(error, "unreadable")) << error;
  // The error names the remedy.
  EXPECT_TRUE(Has(error, "rosbag reindex " + Bag("demo_0"))) << error;
  EXPECT_TRUE(Has(error, "oril_dataset recover")) << error;
}

TEST_F(BagDatasetTest, BadBagIsSkippedAndTheRestLoads) {
  WriteBag(Bag("demo_0"), {"d0"});
  WriteBag(Bag("u_1"), {"u1", "scripted/random"});
  BagOptions bad;
  bad.episode_id = "u2";
  bad.nan_joint = true;
  WriteBag(Bag("u_2"), bad);
  const CachedDataset data = LoadBagDataset(Config(dir_), Log());
  EXPECT_EQ(data.episodes.size(), 2u);
  ASSERT_EQ(data.skipped.size(), 1u);
  EXPECT_TRUE(Has(data.skipped[0].bag, "u_2.bag"));
  EXPECT_TRUE(Has(data.skipped[0].reason, "/joint_states"));
}

// The recorder writes <id>.yaml beside <id>.bag; one that says incomplete
// (a topic that starts late, lost messages, no END) keeps the episode out of
// the dataset, found through a symlinked split too, and strict refuses it.
TEST_F(BagDatasetTest, EpisodesTheRecorderMarkedIncompleteAreSkipped) {
  WriteBag(Bag("demo_0"), {"d0"});
  WriteBag(Bag("u_1"), {"u1", "scripted/random"});
  WriteBag(Bag("u_2"), {"u2", "scripted/random"});
  std::ofstream(dir_ + "/demo_0.yaml") << "complete: true\nproblems: []\n";
  std::ofstream(dir_ + "/u_2.yaml")
      << "complete: false\nproblems:\n  - \"/joint_states starts 0.20 s "
         "after START: ~4 messages missing\"\n";
  // The split links the bag from elsewhere; the summary sits by the file.
  fs::create_directories(dir_ + "/split");
  fs::create_symlink(Bag("u_2"), dir_ + "/split/u_2.bag");
  DatasetConfig config = Config(dir_);
  config.unlabeled.bags = {dir_ + "/u_1.bag", dir_ + "/split/u_2.bag"};
  const CachedDataset data = LoadBagDataset(config, Log());
  EXPECT_EQ(data.episodes.size(), 2u);
  ASSERT_EQ(data.skipped.size(), 1u);
  EXPECT_TRUE(Has(data.skipped[0].bag, "u_2.bag"));
  EXPECT_TRUE(Has(data.skipped[0].reason, "incomplete"))
      << data.skipped[0].reason;
  EXPECT_TRUE(Has(data.skipped[0].reason, "/joint_states starts 0.20 s"));
  config.strict = true;
  config.cache_dir = dir_ + "/strict_cache";
  EXPECT_THROW(LoadBagDataset(config, Log()), std::runtime_error);
}

TEST_F(BagDatasetTest, StrictRefusesTheDatasetOnABadBag) {
  WriteBag(Bag("demo_0"), {"d0"});
  BagOptions bad;
  bad.nan_joint = true;
  WriteBag(Bag("u_2"), bad);
  DatasetConfig config = Config(dir_);
  config.strict = true;
  EXPECT_THROW(LoadBagDataset(config, Log()), std::runtime_error);
}

TEST_F(BagDatasetTest, GlobMatchingNothingIsAClearError) {
  DatasetConfig config = Config(dir_);
  try {
    LoadBagDataset(config, Log());
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Has(error.what(), "demonstrations.bags") &&
                Has(error.what(), "matches no bag"))
        << error.what();
  }
}

TEST_F(BagDatasetTest, StepsRecordedFromEndOnBelongToTheNextEpisode) {
  // A bag closed late holds the next episode's first steps; the first of
  // them shares its stamp with END. None of them is a step of this episode.
  BagOptions options;
  options.overrun_steps = 3;
  WriteBag(Bag("demo_0"), options);
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(Bag("demo_0"), Config(dir_), &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  EXPECT_TRUE(episodes[0].complete);
  ASSERT_EQ(episodes[0].steps.size(), static_cast<size_t>(kSteps));
  const int64_t end_ns =
      static_cast<int64_t>((kStart + kSteps * kControl) * 1e9 + 0.5);
  EXPECT_LT(episodes[0].steps.back().stamp, end_ns);
  EXPECT_FLOAT_EQ(episodes[0].steps.back().action[0], (kSteps - 1) * 0.1f);
}

TEST_F(BagDatasetTest, TransformsOfALongEpisodeFiledAtOneInstantAllConvert) {
  // 12 s of stamps, every message filed at the same record time: the tf
  // cache is sized by the transforms' stamps, so none of the first steps
  // loses its tool pose.
  BagOptions options;
  options.steps = 240;
  options.record_time = 50.0;
  options.image_width = 64;
  options.image_height = 48;
  WriteBag(Bag("demo_0"), options);
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(Bag("demo_0"), Config(dir_), &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  EXPECT_EQ(episodes[0].dropped_steps, 0) << episodes[0].drop_reason;
  ASSERT_EQ(episodes[0].steps.size(), 240u);
  EXPECT_NEAR(episodes[0].steps[0].observation.vectors.at("tool_pose")[0], 0.0,
              1e-6);
}

TEST_F(BagDatasetTest, EpisodeCutOffWithoutEndIsKeptAndMarkedIncomplete) {
  BagOptions options;
  options.with_end = false;
  WriteBag(Bag("demo_0"), options);
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(Bag("demo_0"), Config(dir_), &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  EXPECT_FALSE(episodes[0].complete);
  EXPECT_EQ(episodes[0].steps.size(), static_cast<size_t>(kSteps));
}

}  // namespace
}  // namespace oril_learning
