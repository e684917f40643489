// A look at one episode before training on it: a PNG with a strip of camera
// frames spread over the episode, then the joint positions, the commands
// and, in an annotated bag, the learned reward, each against time.
#ifndef ORIL_RECORDER_EPISODE_PREVIEW_H_
#define ORIL_RECORDER_EPISODE_PREVIEW_H_

#include <string>

namespace oril_recorder {

struct PreviewOptions {
  // Empty: the bag's first topic of the right type (camera:
  // sensor_msgs/Image or CompressedImage; joints: sensor_msgs/JointState;
  // command: oril_msgs/ActionCommand, kinova_msgs/JointVelocity or
  // std_msgs/Float64MultiArray; reward: std_msgs/Float32 on "reward").
  std::string image_topic;
  std::string joints_topic;
  std::string command_topic;
  int frames = 8;    // camera frames in the strip
  int width = 1280;  // [px]
};

// What was drawn, for the caller's log.
struct PreviewContents {
  int frames = 0;
  int joints = 0;
  int command_dimensions = 0;
  bool reward = false;
  int height = 0;  // [px]
};

// Writes `png_path`. Throws std::runtime_error naming the bag when it cannot
// be read or holds none of the streams, and the PNG when it cannot be
// written.
PreviewContents WriteEpisodePreview(const std::string& bag_path,
                                    const std::string& png_path,
                                    const PreviewOptions& options = {});

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_PREVIEW_H_
