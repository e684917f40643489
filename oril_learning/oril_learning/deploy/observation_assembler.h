// Live topics -> the policy's StepObservation, built exactly as the bag
// converter builds a training step: each entry converted with the same
// msg_conversion.h function, and the observation at stamp t made of the
// latest message of each topic stamped in [t - tolerance, t] (the image in
// [t - image.max_age, t]), the transforms looked up at t. No roscpp, no
// master: the policy node feeds it messages and a test feeds it the
// messages of a bag.
#ifndef ORIL_LEARNING_DEPLOY_OBSERVATION_ASSEMBLER_H_
#define ORIL_LEARNING_DEPLOY_OBSERVATION_ASSEMBLER_H_

#include <geometry_msgs/PoseArray.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "oril_learning/core/dataset.h"
#include "oril_learning/core/dataset_config.h"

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
  void AddPoseArray(size_t vector, const geometry_msgs::PoseArray& message,
                    int64_t receipt);
  void AddMultiArray(size_t vector, const std_msgs::Float64MultiArray& message,
                     int64_t receipt);
  void AddMultiArray(size_t vector, const std_msgs::Float32MultiArray& message,
                     int64_t receipt);
  void AddImage(const sensor_msgs::Image& message, int64_t receipt);
  // The same for sensor_msgs/CompressedImage (jpeg, png).
  void AddCompressedImage(const sensor_msgs::CompressedImage& message,
                          int64_t receipt);
  void AddTf(const tf2_msgs::TFMessage& message, bool is_static);

  // The observation at stamp t [ns]; nullopt with *failure and *detail
  // (which topic or frame) set when it cannot be made.
  std::optional<AssembledObservation> Assemble(int64_t t,
                                               AssemblyFailure* failure,
                                               std::string* detail) const;

  // Stamps of the kept joint_states messages, ascending [ns].
  std::vector<int64_t> ProprioStamps() const;

  // Topic names as configured (relative; the node subscribes to these).
  const std::string& proprio_topic() const { return config_.proprio.topic; }
  const DatasetConfig& config() const { return config_; }
  const ObservationSpec& spec() const { return spec_; }
  int64_t vector_size(size_t vector) const;
  // Alignment tolerance [ns] (the config's alignment_tolerance).
  int64_t tolerance() const { return tolerance_; }

 private:
  struct Entry {
    int64_t stamp = 0;           // [ns]
    std::vector<float> values;   // empty when `finite` is false
    std::vector<uint8_t> image;  // image stream only
    bool finite = true;
  };
  using Stream = std::deque<Entry>;

  void Insert(Stream* stream, Entry entry);
  const Entry* Find(const Stream& stream, int64_t t, int64_t max_age) const;
  void AddVector(size_t vector, std::vector<float> values, bool finite,
                 int64_t stamp);

  DatasetConfig config_;
  ObservationSpec spec_;
  size_t history_;
  int64_t tolerance_;
  int64_t image_max_age_;  // [ns] the config's image.max_age
  Stream proprio_, image_;
  std::vector<Stream> vectors_;
  tf2::BufferCore tf_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_DEPLOY_OBSERVATION_ASSEMBLER_H_
