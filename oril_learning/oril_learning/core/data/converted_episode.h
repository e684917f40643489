// Episodes as the bag converter produces them and the dataset cache
// stores them: aligned control steps with their episode's metadata.
// ROS-free.
#ifndef ORIL_LEARNING_CORE_DATA_CONVERTED_EPISODE_H_
#define ORIL_LEARNING_CORE_DATA_CONVERTED_EPISODE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

struct ConvertedStep {
  int64_t stamp = 0;  // [ns, ROS time] of the action message
  StepObservation observation;
  std::vector<float> action;    // in ActionConfig::joints order [rad/s]
  std::optional<float> reward;  // ground truth of (s_t, a_t, s_t+1)
};

// How old the messages an episode's kept steps used were, for one
// observation stream: the step's stamp minus the message's [s].
struct StreamAge {
  std::string topic;
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};

struct ConvertedEpisode {
  std::string id;      // EpisodeEvent.episode_id, or the bag's file stem
  std::string bag;     // path of the bag it came from
  std::string source;  // EpisodeEvent.source ("" without events)
  std::string task;
  // Namespace of a robot recorded among several ("robot_1" for
  // /robot_1/joint_states); "" for topics as configured.
  std::string robot;
  int outcome = -1;           // EpisodeEvent.outcome (-1 unknown)
  bool complete = true;       // false: START without END (cut-off recording)
  int64_t dropped_steps = 0;  // actions without a full observation
  std::string drop_reason;    // first reason a step was dropped
  // Proprio, each vector topic, then the image (if any), as configured.
  std::vector<StreamAge> ages;
  std::vector<ConvertedStep> steps;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_CONVERTED_EPISODE_H_
