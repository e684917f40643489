// Live topics -> the policy's StepObservation, built as the bag converter
// builds a training step: each message converted and checked against the
// policy's spec here, then kept in the converter's own ObservationStreams
// (observation_streams.h), which makes the observation at stamp t for both.
// No roscpp, no master: the policy node feeds it messages and a test feeds
// it the messages of a bag.
#ifndef ORIL_LEARNING_DEPLOY_OBSERVATION_ASSEMBLER_H_
#define ORIL_LEARNING_DEPLOY_OBSERVATION_ASSEMBLER_H_

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset.h"
#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/ros/observation_streams.h"

namespace oril_learning {

// A live message that can never fit the policy's spec: a joint it needs is
// not named, a vector has another size, an image encoding or layout cannot
// be converted. what() names the topic, what was expected and what came.
class SpecMismatch : public std::runtime_error {
 public:
  SpecMismatch(const std::string& topic, const std::string& expected,
               const std::string& got);
  const std::string& topic() const { return topic_; }  // as configured
  const std::string& expected() const { return expected_; }
  const std::string& got() const { return got_; }

 private:
  std::string topic_, expected_, got_;
};

class ObservationAssembler {
 public:
  // Messages kept per topic (newest win) [count].
  static constexpr size_t kDefaultHistory = 64;
  // tf kept for lookups [s].
  static constexpr double kTfCacheTime = 10.0;

  // `config`: the dataset config the policy was trained with (its
  // dataset.yaml); `spec`: the policy's observation spec, whose vector
  // sizes are the ones live messages must have. Throws std::invalid_argument
  // when the two disagree (keys, order, image size).
  ObservationAssembler(const DatasetConfig& config, const ObservationSpec& spec,
                       size_t history = kDefaultHistory);

  // Each Add* converts and stores one message. `receipt` [ns]: the arrival
  // time, used as the stamp of messages without a header stamp (as the
  // converter uses the bag's receive time). Throws SpecMismatch when the
  // message cannot fit the spec; a message with non-finite values is kept
  // and makes the observations that use it fail with kNonFinite.
  void AddJointState(const sensor_msgs::JointState& message, int64_t receipt);
  // M: one of the vector message types (vector_messages.h) of
  // config.vectors[vector].
  template <typename M>
  void AddVector(size_t vector, const M& message, int64_t receipt);
  // `camera`: the index in config.image.topics() of the message's topic.
  void AddImage(size_t camera, const sensor_msgs::Image& message,
                int64_t receipt);
  // The same for sensor_msgs/CompressedImage (jpeg, png).
  void AddCompressedImage(size_t camera,
                          const sensor_msgs::CompressedImage& message,
                          int64_t receipt);
  void AddTf(const tf2_msgs::TFMessage& message, bool is_static);

  // The observation at stamp t [ns]; nullopt with *failure and *detail
  // (which topic or frame) set when it cannot be made.
  std::optional<AssembledObservation> Assemble(int64_t t,
                                               AssemblyFailure* failure,
                                               std::string* detail) const {
    return streams_.Assemble(t, failure, detail);
  }

  // Stamps of the kept joint_states messages, ascending [ns].
  std::vector<int64_t> ProprioStamps() const;

  // Topic names as configured (relative; the node subscribes to these).
  const std::string& proprio_topic() const { return config_.proprio.topic; }
  const DatasetConfig& config() const { return config_; }
  const ObservationSpec& spec() const { return spec_; }
  int64_t vector_size(size_t vector) const;

 private:
  DatasetConfig config_;
  ObservationSpec spec_;
  ObservationStreams streams_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_DEPLOY_OBSERVATION_ASSEMBLER_H_
