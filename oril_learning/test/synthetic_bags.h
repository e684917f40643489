// Episode bags with known content for the bag-reading tests: joint states
// at 100 Hz with -2/0/+2 ms stamp jitter, a 640x480 bgr8 camera, commands
// and ground-truth status at 20 Hz, tf base_link -> tool_frame at 50 Hz.
#ifndef ORIL_LEARNING_TEST_SYNTHETIC_BAGS_H_
#define ORIL_LEARNING_TEST_SYNTHETIC_BAGS_H_

#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/TaskStatus.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <topic_tools/shape_shifter.h>

#include <cstring>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset_config.h"

namespace oril_learning {
namespace testing_bags {

inline const std::vector<std::string> kJoints = {"j1", "j2"};
constexpr double kStart = 100.0;       // [s] START stamp
constexpr int kSteps = 10;             // commands per episode
constexpr double kControl = 0.05;      // [s]
constexpr double kJointPeriod = 0.01;  // [s]

inline ros::Time At(double seconds) { return ros::Time(seconds); }

// Joint message i: stamps jittered by -2, 0, +2 ms around i * 10 ms.
inline double JointStamp(int i) {
  return kStart + i * kJointPeriod + ((i % 3) - 1) * 0.002;
}

struct BagOptions {
  std::string episode_id = "ep";
  std::string source = "scripted/expert";
  bool with_end = true;
  std::string image_encoding = "bgr8";
  bool nan_joint = false;
  std::string command_joint = "j2";  // second command joint's name
  bool skip_camera = false;
  int camera_every = 1;  // an image at every n-th control step (a slow camera)
  int steps = kSteps;    // commands in the episode
  // Steps of the next episode recorded after this one's END (stamped from
  // END on), as a bag closed late holds them.
  int overrun_steps = 0;
  int image_width = 640, image_height = 480;  // [px]
  // "" = raw sensor_msgs/Image on camera/image_raw; "jpeg" or "png" =
  // sensor_msgs/CompressedImage on camera/image_raw/compressed, as
  // image_transport's compressed plugin publishes (jpeg at quality 90).
  std::string camera_format{};
  // A gradient (green across, red down) instead of one colour per frame.
  bool textured_camera = false;
  // Commands as the kinova-ros driver takes them: kinova_msgs/JointVelocity
  // (deg/s, joint1..joint7; j1, j2 here) on j2n6s300_driver/in/
  // joint_velocity, written by type name, md5sum and definition.
  bool kinova_command = false;
  std::string kinova_md5 = "bf16c4e5154848a0767d1aaab0a4796b";
  // A robot recorded in its namespace ("/robot_2": /robot_2/joint_states,
  // ...), and the prefix of its tf frames ("robot_2" -> robot_2/base_link).
  std::string ns{};
  std::string frame_prefix{};
  // >= 0: every message's bag record time [s] (a recorder that files a
  // whole lockstep episode within one tick of its clock); else its stamp.
  double record_time = -1.0;
};

inline void WriteBag(const std::string& path, const BagOptions& o) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const auto topic = [&o](const std::string& name) { return o.ns + name; };
  const auto when = [&o](const ros::Time& stamp) {
    return o.record_time >= 0.0 ? At(o.record_time) : stamp;
  };
  const auto frame = [&o](const std::string& name) {
    return o.frame_prefix.empty() ? name : o.frame_prefix + "/" + name;
  };
  oril_msgs::EpisodeEvent event;
  event.header.stamp = At(kStart);
  event.event = oril_msgs::EpisodeEvent::START;
  event.episode_id = o.episode_id;
  event.task = "reach";
  event.source = o.source;
  event.outcome = oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN;
  bag.write(topic("/episode"), when(event.header.stamp), event);
  const double end = kStart + o.steps * kControl;
  const int recorded = o.steps + o.overrun_steps;
  for (int i = 0; JointStamp(i) < kStart + recorded * kControl; ++i) {
    sensor_msgs::JointState js;
    js.header.stamp = At(JointStamp(i));
    js.name = {"j2", "j1", "finger"};  // another order than the config
    js.position = {1.0 + i * 0.001, i * 0.001, 0.5};
    js.velocity = {-1.0, -i * 0.001, 0.0};
    if (o.nan_joint && i == 7)
      js.position[1] = std::numeric_limits<double>::quiet_NaN();
    bag.write(topic("/joint_states"), when(js.header.stamp), js);
  }
  for (int k = 0; k * 0.02 < recorded * kControl; ++k) {
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped t;
    t.header.stamp = At(kStart + k * 0.02);
    t.header.frame_id = frame("base_link");
    t.child_frame_id = frame("tool_frame");
    t.transform.translation.x = k * 0.02;  // x = time since START [m]
    t.transform.rotation.w = 1.0;
    tf.transforms.push_back(t);
    bag.write("/tf", when(t.header.stamp), tf);
  }
  for (int k = 0; k < recorded; ++k) {
    const ros::Time stamp = At(kStart + k * kControl);
    if (!o.skip_camera && k % o.camera_every == 0) {
      sensor_msgs::Image image;
      image.header.stamp = stamp;
      image.encoding = o.image_encoding;
      image.width = o.image_width;
      image.height = o.image_height;
      image.step = o.image_width * 3;
      image.data.resize(image.step * o.image_height);
      for (size_t p = 0; p < image.data.size(); p += 3) {
        const size_t x = (p / 3) % image.width, y = (p / 3) / image.width;
        image.data[p] = static_cast<uint8_t>(k);  // blue
        image.data[p + 1] = o.textured_camera ? x * 255 / image.width : 100;
        image.data[p + 2] = o.textured_camera ? y * 255 / image.height : 200;
      }
      if (o.camera_format.empty()) {
        bag.write(topic("/camera/image_raw"), when(stamp), image);
      } else {
        // bgr8 bytes as OpenCV encodes them.
        const cv::Mat bgr(static_cast<int>(image.height),
                          static_cast<int>(image.width), CV_8UC3,
                          image.data.data());
        sensor_msgs::CompressedImage compressed;
        compressed.header = image.header;
        compressed.format = "bgr8; " + o.camera_format + " compressed bgr8";
        const std::vector<int> quality = {cv::IMWRITE_JPEG_QUALITY, 90};
        cv::imencode("." + o.camera_format, bgr, compressed.data,
                     o.camera_format == "jpeg" ? quality : std::vector<int>{});
        bag.write(topic("/camera/image_raw/compressed"), when(stamp),
                  compressed);
      }
    }
    oril_msgs::TaskStatus status;
    status.header.stamp = stamp;
    status.reward = k >= 5 ? 1.0f : 0.0f;
    bag.write(topic("/task_status"), when(stamp), status);
    oril_msgs::ActionCommand command;
    command.header.stamp = stamp;  // answers the observation of step k
    command.name = {"j1", o.command_joint};
    command.velocity = {k * 0.1, k * 0.1 + 0.01};
    if (o.kinova_command) {
      std::vector<uint8_t> bytes(7 * sizeof(float), 0);
      for (size_t j = 0; j < 2; ++j) {
        const float deg = static_cast<float>(command.velocity[j] * 180 / M_PI);
        std::memcpy(bytes.data() + j * sizeof(float), &deg, sizeof(float));
      }
      topic_tools::ShapeShifter shape;
      shape.morph(o.kinova_md5, "kinova_msgs/JointVelocity",
                  "float32 joint1\nfloat32 joint2\nfloat32 joint3\n"
                  "float32 joint4\nfloat32 joint5\nfloat32 joint6\n"
                  "float32 joint7\n",
                  "");
      ros::serialization::IStream in(bytes.data(),
                                     static_cast<uint32_t>(bytes.size()));
      shape.read(in);
      bag.write(topic("/j2n6s300_driver/in/joint_velocity"),
                when(stamp + ros::Duration(0.003)), shape);
    } else {
      bag.write(topic("/command"), when(stamp + ros::Duration(0.003)), command);
    }
  }
  if (o.with_end) {
    event.header.stamp = At(end);
    event.event = oril_msgs::EpisodeEvent::END;
    event.outcome = oril_msgs::EpisodeEvent::OUTCOME_SUCCESS;
    bag.write(topic("/episode"), when(event.header.stamp), event);
  }
  bag.close();
}

inline DatasetConfig Config(const std::string& dir) {
  DatasetConfig config;
  config.demonstrations.bags = {dir + "/demo_*.bag"};
  config.unlabeled.bags = {dir + "/*.bag"};
  config.proprio.joints = kJoints;
  config.transforms.push_back({"tool_pose", "base_link", "tool_frame"});
  config.image.topic = "camera/image_raw";
  config.image.width = 64;
  config.image.height = 48;
  config.action.joints = kJoints;
  // One joint period plus the jitter: every step finds its joint message.
  config.alignment_tolerance = 0.015;
  config.reward_topic = "task_status";
  config.cache_dir = dir + "/cache";
  return config;
}

}  // namespace testing_bags
}  // namespace oril_learning

#endif  // ORIL_LEARNING_TEST_SYNTHETIC_BAGS_H_
