// kinova-ros's kinova_msgs/JointVelocity read from a bag by its bytes
// (kinova_msgs need not be installed): float32 joint1..joint7 [deg/s].
#ifndef ORIL_RECORDER_KINOVA_BYTES_H_
#define ORIL_RECORDER_KINOVA_BYTES_H_

#include <rosbag/message_instance.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace oril_recorder {

// joint1..joint7 [deg/s], or nothing if the message is not 7 float32s.
inline std::optional<std::vector<double>> KinovaJointVelocityDeg(
    const rosbag::MessageInstance& m) {
  constexpr size_t kJoints = 7;
  if (m.getDataType() != "kinova_msgs/JointVelocity" ||
      m.size() != kJoints * sizeof(float)) {
    return std::nullopt;
  }
  std::vector<uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(),
                                  static_cast<uint32_t>(bytes.size()));
  m.write(out);
  std::vector<double> values(kJoints);
  for (size_t j = 0; j < kJoints; ++j) {
    float v;
    std::memcpy(&v, &bytes[4 * j], sizeof(v));
    values[j] = v;
  }
  return values;
}

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_KINOVA_BYTES_H_
