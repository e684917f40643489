// Conversions from ROS messages to the learner's observation and action
// vectors. The bag converter and the policy node both use these, so training
// and deployment see exactly the same numbers. Free functions, tested
// without a master; each throws std::invalid_argument saying what is wrong
// (the caller adds the bag and topic).
#ifndef ORIL_LEARNING_ROS_MSG_CONVERSION_H_
#define ORIL_LEARNING_ROS_MSG_CONVERSION_H_

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <oril_msgs/ActionCommand.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>

#include <cstdint>
#include <string>
#include <vector>

namespace oril_learning {

// A message's stamp [ns]: its header's, or `receipt` (a bag's receive time,
// a live message's arrival) when the header has none. The converter and the
// policy node stamp every observation by this one rule.
inline int64_t StampOr(const ros::Time& stamp, int64_t receipt) {
  return stamp.isZero() ? receipt : static_cast<int64_t>(stamp.toNSec());
}

// Image -> rgb8 HxWx3, row-major, top-left first, resized to width x height
// [px] with cv::INTER_AREA when its size differs. Encodings: rgb8, bgr8,
// rgba8, bgra8, mono8; anything else is rejected.
std::vector<uint8_t> ImageToRgb(const sensor_msgs::Image& image, int width,
                                int height);
// The first `joints` values (joint1..) of a serialised kinova_msgs/
// JointVelocity (7 float32, deg/s) in rad/s. Throws std::invalid_argument
// on another size, more than 7 joints, or a non-finite value.
std::vector<float> ActionFromKinovaJointVelocity(
    const std::vector<uint8_t>& serialized, size_t joints);

// The same from a sensor_msgs/CompressedImage (jpeg or png, as
// image_transport's compressed plugin publishes), decoded by OpenCV and
// resized by the same code. Throws std::invalid_argument when it does not
// decode.
std::vector<uint8_t> CompressedImageToRgb(
    const sensor_msgs::CompressedImage& image, int width, int height);

// The named joints' fields, field-major: for fields {position, velocity}
// and joints {a, b}: pos_a, pos_b, vel_a, vel_b [rad, rad/s, N m]. Every
// joint must be present and every value finite.
std::vector<float> JointStateToVector(const sensor_msgs::JointState& state,
                                      const std::vector<std::string>& joints,
                                      const std::vector<std::string>& fields);

// 7 values per pose: x y z [m], qx qy qz qw. Quaternions are given with
// qw >= 0 (q and -q are one rotation; the sign is canonical here, for
// training and deployment alike).
std::vector<float> PoseArrayToVector(const geometry_msgs::PoseArray& poses);
// 7 values: translation x y z [m], rotation qx qy qz qw (qw >= 0); the
// translation alone without `rotation`.
std::vector<float> TransformToVector(
    const geometry_msgs::TransformStamped& transform, bool rotation = true);

// Arrays as they are; every value must be finite.
std::vector<float> MultiArrayToVector(const std_msgs::Float64MultiArray& array);
std::vector<float> MultiArrayToVector(const std_msgs::Float32MultiArray& array);

// Action vector in `joints` order [rad/s] from a command message.
std::vector<float> ActionFromCommand(const oril_msgs::ActionCommand& command,
                                     const std::vector<std::string>& joints);
// Float64MultiArray commands carry no names: data[i] is joints[i].
std::vector<float> ActionFromMultiArray(
    const std_msgs::Float64MultiArray& command,
    const std::vector<std::string>& joints);
// JointState used as a command: `field` (position/velocity/effort).
std::vector<float> ActionFromJointState(const sensor_msgs::JointState& command,
                                        const std::vector<std::string>& joints,
                                        const std::string& field);

// The command message a policy publishes for velocities `values` [rad/s]
// (unstamped).
oril_msgs::ActionCommand ToActionCommand(
    const std::vector<double>& values, const std::vector<std::string>& joints);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_MSG_CONVERSION_H_
