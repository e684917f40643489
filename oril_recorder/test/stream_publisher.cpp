#include "stream_publisher.h"

#include <oril_msgs/EpisodeEvent.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <iostream>
#include <stdexcept>

namespace oril_recorder {
namespace {

constexpr int kQueueSize = 1000;
constexpr int kRgbChannels = 3;
constexpr double kPollS = 0.05;
const char* const kJointNames[] = {
    "j2n6s300_joint_1",        "j2n6s300_joint_2",
    "j2n6s300_joint_3",        "j2n6s300_joint_4",
    "j2n6s300_joint_5",        "j2n6s300_joint_6",
    "j2n6s300_joint_finger_1", "j2n6s300_joint_finger_2",
    "j2n6s300_joint_finger_3"};

}  // namespace

StreamPublisher::StreamPublisher(ros::NodeHandle nh,
                                 const StreamOptions& options)
    : nh_(nh), options_(options) {
  if (options_.images_per_episode <= 0 ||
      options_.joints_per_episode % options_.images_per_episode != 0) {
    throw std::invalid_argument(
        "joints_per_episode must be a multiple of images_per_episode > 0");
  }
  image_pub_ =
      nh_.advertise<sensor_msgs::Image>("camera/image_raw", kQueueSize);
  joint_pub_ =
      nh_.advertise<sensor_msgs::JointState>("joint_states", kQueueSize);
  episode_pub_ = nh_.advertise<oril_msgs::EpisodeEvent>("episode", kQueueSize);
}

bool StreamPublisher::WaitForSubscribers(int count, double timeout_s) {
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (static_cast<int>(image_pub_.getNumSubscribers()) >= count &&
        static_cast<int>(joint_pub_.getNumSubscribers()) >= count &&
        static_cast<int>(episode_pub_.getNumSubscribers()) >= count) {
      return true;
    }
    ros::WallDuration(kPollS).sleep();
  }
  return false;
}

void StreamPublisher::PublishImage(const ros::Time& stamp) {
  sensor_msgs::Image image;
  image.header.stamp = stamp;
  image.header.frame_id = "camera_optical_frame";
  image.width = static_cast<uint32_t>(options_.image_width);
  image.height = static_cast<uint32_t>(options_.image_height);
  image.encoding = "rgb8";
  image.step = image.width * kRgbChannels;
  image.data.resize(image.step * image.height);
  for (size_t i = 0; i < image.data.size(); ++i) {
    image.data[i] = static_cast<uint8_t>((i + image_count_) & 0xff);
  }
  ++image_count_;
  image_pub_.publish(image);
}

void StreamPublisher::PublishJoints(const ros::Time& stamp) {
  sensor_msgs::JointState joints;
  joints.header.stamp = stamp;
  for (const char* name : kJointNames) {
    joints.name.push_back(name);
    joints.position.push_back(0.1 * static_cast<double>(joints.name.size()));
    joints.velocity.push_back(0.0);
    joints.effort.push_back(0.0);
  }
  joint_pub_.publish(joints);
}

void StreamPublisher::PublishEvent(bool start, const std::string& id,
                                   int outcome, const ros::Time& stamp) {
  oril_msgs::EpisodeEvent event;
  event.header.stamp = stamp;
  event.event =
      start ? oril_msgs::EpisodeEvent::START : oril_msgs::EpisodeEvent::END;
  event.episode_id = id;
  event.task = options_.task;
  event.source = options_.source;
  event.outcome =
      start ? static_cast<int8_t>(oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN)
            : static_cast<int8_t>(outcome);
  episode_pub_.publish(event);
}

std::string StreamPublisher::PublishEpisode(const std::string& id,
                                            bool send_end, int outcome) {
  const int joints_per_image =
      options_.joints_per_episode / options_.images_per_episode;
  ros::WallRate rate(options_.joint_rate_hz);
  // Stamped on the stream's schedule, not when a loaded machine gets to
  // publish: the episode's coverage is then the same on any machine.
  const ros::Time start = ros::Time::now();
  const ros::Duration period(1.0 / options_.joint_rate_hz);
  PublishEvent(true, id, outcome, start);
  for (int k = 0; k < options_.joints_per_episode && ros::ok(); ++k) {
    const ros::Time stamp = start + period * k;
    if (k >= options_.late_steps) {
      PublishJoints(stamp);
      if (k % joints_per_image == 0) PublishImage(stamp);
    }
    rate.sleep();
  }
  if (send_end) {
    PublishEvent(false, id, outcome,
                 start + period * options_.joints_per_episode);
  }
  return id;
}

void StreamPublisher::PublishBetween() {
  ros::WallRate rate(options_.joint_rate_hz);
  for (int k = 0; k < options_.between && ros::ok(); ++k) {
    rate.sleep();
    PublishJoints(ros::Time::now());
    PublishImage(ros::Time::now());
  }
  rate.sleep();
}

StreamPublisher::Counts StreamPublisher::PublishTimedEpisode(
    const std::string& id, double duration_s, double image_rate_hz,
    double joint_rate_hz) {
  Counts counts;
  // Messages are stamped at their scheduled times (see PublishEpisode).
  const ros::Time stamp0 = ros::Time::now();
  PublishEvent(true, id, oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN, stamp0);
  const ros::WallTime start = ros::WallTime::now();
  const auto scheduled = [&](const ros::WallTime& at) {
    return stamp0 + ros::Duration((at - start).toSec());
  };
  const ros::WallTime end = start + ros::WallDuration(duration_s);
  const ros::WallDuration image_period(1.0 / image_rate_hz);
  const ros::WallDuration joint_period(1.0 / joint_rate_hz);
  ros::WallTime next_image = start;
  ros::WallTime next_joint = start;
  while (ros::ok()) {
    const ros::WallTime next = std::min(next_image, next_joint);
    if (next >= end) break;
    const ros::WallTime now = ros::WallTime::now();
    if (next > now) (next - now).sleep();
    if (next_joint <= next) {
      PublishJoints(scheduled(next_joint));
      ++counts.joints;
      next_joint += joint_period;
    }
    if (next_image <= next) {
      PublishImage(scheduled(next_image));
      ++counts.images;
      next_image += image_period;
    }
  }
  PublishEvent(false, id, oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN,
               scheduled(end));
  return counts;
}

}  // namespace oril_recorder
