// What the signals of a folder of bags look like, before training on them:
// per topic, each joint's position and velocity, each command dimension,
// and the image sizes, with message counts. Reads every message of the
// types it knows (sensor_msgs/JointState, oril_msgs/ActionCommand,
// kinova_msgs/JointVelocity by its bytes, std_msgs/Float64MultiArray,
// sensor_msgs/Image, sensor_msgs/CompressedImage); other topics are
// counted only.
#ifndef ORIL_RECORDER_SIGNAL_STATS_H_
#define ORIL_RECORDER_SIGNAL_STATS_H_

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "oril_recorder/dataset_report.h"

namespace oril_recorder {

struct TopicSignals {
  std::string type;
  int64_t messages = 0;
  // "<joint> position", "<joint> velocity [deg/s]", "data[2]", ... in the
  // order first seen.
  std::vector<std::pair<std::string, Spread>> dimensions;
  // "640x480 jpeg", "64x64 rgb8" -> messages.
  std::map<std::string, int64_t> image_sizes;

  Spread& Dimension(const std::string& name);
};

struct SignalStats {
  int bags = 0;
  std::map<std::string, TopicSignals> topics;
};

// Adds one bag's messages; throws std::runtime_error naming the bag if it
// cannot be read.
void AddBagSignals(const std::string& bag_path, SignalStats* stats);

// "640x480" of a jpeg or png from its header, or "" (no decoding).
std::string CompressedImageSize(const std::vector<uint8_t>& data);

// Plain text for the terminal (oril_dataset inspect).
std::string FormatSignals(const SignalStats& stats);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_SIGNAL_STATS_H_
