// Publishes known numbers of 64x64 rgb8 images and joint states between
// EpisodeEvent START/END pairs, so recorder tests know the exact counts a
// bag must hold. Used by stream_publisher_node and the crash tests.
#ifndef ORIL_RECORDER_TEST_STREAM_PUBLISHER_H_
#define ORIL_RECORDER_TEST_STREAM_PUBLISHER_H_

#include <ros/ros.h>

#include <string>

namespace oril_recorder {

struct StreamOptions {
  int images_per_episode = 20;
  int joints_per_episode = 40;   // a multiple of images_per_episode
  double joint_rate_hz = 100.0;  // [Hz]; images at the matching fraction
  int image_width = 64;          // [px]
  int image_height = 64;         // [px]
  // Messages of each topic published between episodes (in no episode).
  int between = 5;
  // PublishEpisode leaves out the first `late_steps` joint states and
  // images (a stream that starts late: published before a subscription
  // connected).
  int late_steps = 0;
  std::string source = "scripted/test";
  std::string task = "stream_test";
};

class StreamPublisher {
 public:
  StreamPublisher(ros::NodeHandle nh, const StreamOptions& options);

  // Blocks until every topic has at least `count` subscribers, or `timeout`
  // [s] passes; false on timeout.
  bool WaitForSubscribers(int count, double timeout_s);
  // START, the episode's images and joint states, then END unless
  // `send_end` is false. Returns the episode id.
  std::string PublishEpisode(const std::string& id, bool send_end, int outcome);
  // `between` messages of each data topic, outside any episode.
  void PublishBetween();

  struct Counts {
    int images = 0;
    int joints = 0;
  };
  // One episode of `duration_s` [s] with images at `image_rate_hz` and
  // joint states at `joint_rate_hz` [Hz], each on its own schedule (for
  // the benchmark); returns what was published.
  Counts PublishTimedEpisode(const std::string& id, double duration_s,
                             double image_rate_hz, double joint_rate_hz);

 private:
  void PublishImage(const ros::Time& stamp);
  void PublishJoints(const ros::Time& stamp);
  void PublishEvent(bool start, const std::string& id, int outcome,
                    const ros::Time& stamp);

  ros::NodeHandle nh_;
  StreamOptions options_;
  ros::Publisher image_pub_;
  ros::Publisher joint_pub_;
  ros::Publisher episode_pub_;
  uint32_t image_count_ = 0;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_TEST_STREAM_PUBLISHER_H_
