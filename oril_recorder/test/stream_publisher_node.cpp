// Test stream: ~episodes episodes of known size, then ~done (latched).
#include <std_msgs/UInt32.h>

#include <iostream>

#include "stream_publisher.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "stream_publisher");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  oril_recorder::StreamOptions options;
  pnh.param("images_per_episode", options.images_per_episode,
            options.images_per_episode);
  pnh.param("joints_per_episode", options.joints_per_episode,
            options.joints_per_episode);
  pnh.param("joint_rate", options.joint_rate_hz, options.joint_rate_hz);
  pnh.param("between", options.between, options.between);
  int episodes = 3;
  pnh.param("episodes", episodes, episodes);
  int subscribers = 1;
  pnh.param("subscribers", subscribers, subscribers);
  std::string prefix = "stream_ep";
  pnh.param("episode_prefix", prefix, prefix);
  bool end_last = true;
  pnh.param("end_last", end_last, end_last);
  const double kWaitS = 30.0;
  const double kSettleS = 1.0;  // lets every connection finish its handshake

  ros::Publisher done = pnh.advertise<std_msgs::UInt32>("done", 1, true);
  oril_recorder::StreamPublisher publisher(nh, options);
  if (!publisher.WaitForSubscribers(subscribers, kWaitS)) {
    ROS_FATAL("stream_publisher: fewer than %d subscribers after %.0f s",
              subscribers, kWaitS);
    return 1;
  }
  ros::WallDuration(kSettleS).sleep();
  // Timed mode (benchmark): one episode of ~duration [s] at fixed rates.
  double duration = 0.0;
  pnh.param("duration", duration, duration);
  if (duration > 0.0) {
    double image_rate = 50.0;
    pnh.param("image_rate", image_rate, image_rate);
    // The benchmark reads the recorders' CPU clocks here, so their start-up
    // is counted apart from the recording itself.
    std::cout << "STREAMING" << std::endl;
    const auto counts = publisher.PublishTimedEpisode(
        prefix + "_timed", duration, image_rate, options.joint_rate_hz);
    ros::WallDuration(kSettleS).sleep();
    std::cout << "PUBLISHED images=" << counts.images
              << " joints=" << counts.joints << std::endl;
    return 0;
  }
  for (int i = 0; i < episodes && ros::ok(); ++i) {
    publisher.PublishBetween();
    const bool send_end = end_last || i + 1 < episodes;
    publisher.PublishEpisode(prefix + "_" + std::to_string(i), send_end, i % 2);
  }
  publisher.PublishBetween();
  std_msgs::UInt32 count;
  count.data = static_cast<uint32_t>(episodes);
  done.publish(count);
  ros::spin();
  return 0;
}
