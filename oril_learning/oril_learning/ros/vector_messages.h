// The message types an observation vector may have (VectorTopicConfig::type)
// and the one dispatch over them: the bag converter reads a bag's messages
// through it, the policy node subscribes through it, and the live assembler
// converts through it. No roscpp.
#ifndef ORIL_LEARNING_ROS_VECTOR_MESSAGES_H_
#define ORIL_LEARNING_ROS_VECTOR_MESSAGES_H_

#include <geometry_msgs/PoseArray.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "oril_learning/ros/msg_conversion.h"

namespace oril_learning {

// Stands for the message type M in a dispatch.
template <typename M>
struct VectorMessage {
  using Type = M;
};

// fn(VectorMessage<M>{}) for the type M that `type` names: a validated
// VectorTopicConfig::type (geometry_msgs/PoseArray,
// std_msgs/Float64MultiArray or std_msgs/Float32MultiArray).
template <typename Fn>
decltype(auto) DispatchVectorType(const std::string& type, Fn&& fn) {
  if (type == "geometry_msgs/PoseArray") {
    return fn(VectorMessage<geometry_msgs::PoseArray>{});
  }
  if (type == "std_msgs/Float64MultiArray") {
    return fn(VectorMessage<std_msgs::Float64MultiArray>{});
  }
  return fn(VectorMessage<std_msgs::Float32MultiArray>{});
}

constexpr int64_t kPoseSize = 7;  // x y z qx qy qz qw

// A vector message's values (msg_conversion.h); throws
// std::invalid_argument on NaN or inf.
inline std::vector<float> VectorValues(const geometry_msgs::PoseArray& m) {
  return PoseArrayToVector(m);
}
inline std::vector<float> VectorValues(const std_msgs::Float64MultiArray& m) {
  return MultiArrayToVector(m);
}
inline std::vector<float> VectorValues(const std_msgs::Float32MultiArray& m) {
  return MultiArrayToVector(m);
}

// How many values it holds, before converting.
inline int64_t VectorSize(const geometry_msgs::PoseArray& m) {
  return static_cast<int64_t>(m.poses.size()) * kPoseSize;
}
template <typename Array>
int64_t VectorSize(const Array& m) {
  return static_cast<int64_t>(m.data.size());
}

// Its stamp [ns]: the header's; `receipt` (a bag's receive time, a live
// message's arrival) without one. Arrays have no header.
inline int64_t VectorStamp(const geometry_msgs::PoseArray& m, int64_t receipt) {
  return StampOr(m.header.stamp, receipt);
}
template <typename Array>
int64_t VectorStamp(const Array&, int64_t receipt) {
  return receipt;
}

// `values` values as this type counts them: "2 poses (14 values)" or
// "14 values".
template <typename M>
std::string DescribeVectorSize(int64_t values) {
  if constexpr (std::is_same_v<M, geometry_msgs::PoseArray>) {
    return std::to_string(values / kPoseSize) + " poses (" +
           std::to_string(values) + " values)";
  } else {
    return std::to_string(values) + " values";
  }
}

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_VECTOR_MESSAGES_H_
