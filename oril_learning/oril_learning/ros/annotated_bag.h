// A copy of an episode's bag with its learned rewards added as topic
// `reward` (std_msgs/Float32, R(s_t+1) at the stamp of step t), so
// `rosbag play` + rqt_plot show the reward beside the camera and joints.
#ifndef ORIL_LEARNING_ROS_ANNOTATED_BAG_H_
#define ORIL_LEARNING_ROS_ANNOTATED_BAG_H_

#include <string>

#include "oril_learning/core/training/training_run.h"

namespace oril_learning {

constexpr char kRewardTopic[] = "reward";

// Writes <output_dir>/<episode id>.bag. Throws BagConversionError naming the
// source bag when it cannot be read, std::runtime_error when the output
// cannot be written.
std::string WriteAnnotatedBag(const EpisodeAnnotation& annotation,
                              const std::string& output_dir);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_ANNOTATED_BAG_H_
