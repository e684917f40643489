// "The observation at step t", once for training and deployment. The bag
// converter fills it with every message of a bag, the policy node's
// ObservationAssembler with the newest messages of live topics; both then
// ask for the observation at a stamp t: the latest message of each topic
// stamped in [t - tolerance, t] (each camera's image in
// [t - image.max_age, t], side by side in the config's order) and the
// transforms looked up at t. Values come in converted (msg_conversion.h)
// and checked by the caller; no roscpp.
#ifndef ORIL_LEARNING_ROS_OBSERVATION_STREAMS_H_
#define ORIL_LEARNING_ROS_OBSERVATION_STREAMS_H_

#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "oril_learning/core/data/dataset.h"
#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/core/data/observation_layout.h"
#include "oril_learning/core/data/step_alignment.h"

namespace oril_learning {

// Why no observation could be made at a stamp.
enum class AssemblyFailure {
  kNone,
  kMissing,    // a topic has no message within its age limit, or tf none at t
  kNonFinite,  // the message chosen for an entry holds NaN or inf
};

struct AssembledObservation {
  StepObservation observation;
  int64_t stamp = 0;         // [ns] the stamp it was assembled at
  int64_t oldest_stamp = 0;  // [ns] stamp of the oldest message used
  // [ns] stamp of the message used per stream: proprio, each vector, then
  // each camera's image.
  std::vector<int64_t> used;
};

// One converted message: its values (or the image), or a message that held
// NaN or inf (kept, so the steps that would use it fail as kNonFinite).
struct StreamEntry {
  std::vector<float> values;
  std::vector<uint8_t> image;
  bool finite = true;

  static StreamEntry Values(std::vector<float> values) {
    return {std::move(values), {}, true};
  }
  static StreamEntry Image(std::vector<uint8_t> image) {
    return {{}, std::move(image), true};
  }
};

class ObservationStreams {
 public:
  // `topics`: how failures name the streams (proprio, each of
  // config.vectors, then each camera of config.image.topics()): the bag's
  // topics for the converter,
  // the configured names live. `history`: entries kept per stream (newest
  // win). `tf_cache`: transforms kept [s].
  ObservationStreams(const DatasetConfig& config,
                     std::vector<std::string> topics,
                     size_t history = std::numeric_limits<size_t>::max(),
                     double tf_cache = 10.0);

  void AddProprio(int64_t stamp, StreamEntry entry);
  void AddVector(size_t vector, int64_t stamp, StreamEntry entry);
  // `camera`: the index in config.image.topics(); each image is
  // image.width x image.height rgb8.
  void AddImage(size_t camera, int64_t stamp, StreamEntry entry);
  void AddTf(const tf2_msgs::TFMessage& message, bool is_static);

  // The frames each config.transforms entry is looked up between (parent,
  // child); by default the configured ones. The converter sets a bag's
  // (a namespaced robot's prefixed frames).
  void SetFrames(std::vector<std::pair<std::string, std::string>> frames);
  bool HasFrame(const std::string& frame) const;

  // The observation at stamp t [ns]; nullopt with *failure and *detail
  // (which topic or frame) set when it cannot be made.
  std::optional<AssembledObservation> Assemble(int64_t t,
                                               AssemblyFailure* failure,
                                               std::string* detail) const;

  const StampedStream<StreamEntry>& proprio() const { return proprio_; }
  const DatasetConfig& config() const { return config_; }

 private:
  DatasetConfig config_;
  std::vector<std::string> topics_;
  int64_t tolerance_;      // [ns] the config's alignment_tolerance
  int64_t image_max_age_;  // [ns] the config's image.max_age
  StampedStream<StreamEntry> proprio_;
  std::vector<StampedStream<StreamEntry>> images_;  // one per camera
  std::vector<StampedStream<StreamEntry>> vectors_;
  std::vector<std::pair<std::string, std::string>> frames_;
  tf2::BufferCore tf_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_OBSERVATION_STREAMS_H_
