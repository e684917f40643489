#include "oril_learning/deploy/observation_assembler.h"

#include <algorithm>

#include "oril_learning/core/data/observation_layout.h"
#include "oril_learning/ros/msg_conversion.h"
#include "oril_learning/ros/vector_messages.h"

namespace oril_learning {
namespace {

// How failures name the streams: as configured (the node's relative names).
std::vector<std::string> ConfiguredTopics(const DatasetConfig& config) {
  std::vector<std::string> topics = {config.proprio.topic};
  for (const VectorTopicConfig& v : config.vectors) topics.push_back(v.topic);
  for (const std::string& camera : config.image.topics()) {
    topics.push_back(camera);
  }
  return topics;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return "[" + out + "]";
}

const std::vector<double>& Field(const sensor_msgs::JointState& state,
                                 const std::string& field) {
  if (field == "position") return state.position;
  if (field == "velocity") return state.velocity;
  return state.effort;
}

}  // namespace

SpecMismatch::SpecMismatch(const std::string& topic,
                           const std::string& expected, const std::string& got)
    : std::runtime_error("topic '" + topic + "' does not match the policy: " +
                         "expected " + expected + ", got " + got),
      topic_(topic),
      expected_(expected),
      got_(got) {}

ObservationAssembler::ObservationAssembler(const DatasetConfig& config,
                                           const ObservationSpec& spec,
                                           size_t history)
    : config_(config),
      spec_(spec),
      streams_(config, ConfiguredTopics(config), history, kTfCacheTime) {
  // The spec's vector sizes for the config's vector topics, in key order.
  std::vector<int64_t> sizes;
  for (const VectorTopicConfig& v : config.vectors) {
    int64_t size = -1;
    for (const auto& [key, n] : spec.vector_keys) {
      if (key == v.key) size = n;
    }
    if (size < 0) {
      throw std::invalid_argument("dataset config vector '" + v.key +
                                  "' is not in the policy's observation spec");
    }
    if (v.size != 0 && v.size != size) {
      throw std::invalid_argument("dataset config vector '" + v.key +
                                  "' has size " + std::to_string(v.size) +
                                  ", the policy's spec " +
                                  std::to_string(size));
    }
    sizes.push_back(size);
  }
  const ObservationSpec expected = SpecFor(config, sizes);
  if (expected != spec) {
    throw std::invalid_argument(
        "the policy's observation spec (" + std::to_string(spec.state_size()) +
        " state values" + (spec.has_image() ? ", image" : "") +
        ") is not what its dataset config builds (" +
        std::to_string(expected.state_size()) + " state values" +
        (expected.has_image() ? ", image" : "") + ")");
  }
}

int64_t ObservationAssembler::vector_size(size_t vector) const {
  for (const auto& [key, n] : spec_.vector_keys) {
    if (key == config_.vectors.at(vector).key) return n;
  }
  return 0;
}

void ObservationAssembler::AddJointState(const sensor_msgs::JointState& message,
                                         int64_t receipt) {
  const std::string& topic = config_.proprio.topic;
  std::vector<std::string> missing;
  for (const std::string& joint : config_.proprio.joints) {
    if (std::find(message.name.begin(), message.name.end(), joint) ==
        message.name.end()) {
      missing.push_back(joint);
    }
  }
  if (!missing.empty()) {
    throw SpecMismatch(
        topic, "joints " + Join(config_.proprio.joints),
        "names " + Join(message.name) + " (missing " + Join(missing) + ")");
  }
  for (const std::string& field : config_.proprio.fields) {
    if (Field(message, field).size() != message.name.size()) {
      throw SpecMismatch(topic, "a '" + field + "' entry per name",
                         std::to_string(Field(message, field).size()) +
                             " entries for " +
                             std::to_string(message.name.size()) + " names");
    }
  }
  StreamEntry entry;
  try {
    entry.values = JointStateToVector(message, config_.proprio.joints,
                                      config_.proprio.fields);
  } catch (const std::invalid_argument&) {
    entry.finite = false;  // names and sizes were checked: a NaN or inf
  }
  streams_.AddProprio(StampOr(message.header.stamp, receipt), std::move(entry));
}

template <typename M>
void ObservationAssembler::AddVector(size_t vector, const M& message,
                                     int64_t receipt) {
  const int64_t expected = vector_size(vector);
  const int64_t got = VectorSize(message);
  if (got != expected) {
    throw SpecMismatch(config_.vectors.at(vector).topic,
                       DescribeVectorSize<M>(expected),
                       DescribeVectorSize<M>(got));
  }
  // Non-finite values are kept as such: the step goes out as a zero
  // command, not an exception.
  StreamEntry entry;
  try {
    entry.values = VectorValues(message);
  } catch (const std::invalid_argument&) {
    entry.finite = false;
  }
  streams_.AddVector(vector, VectorStamp(message, receipt), std::move(entry));
}

template void ObservationAssembler::AddVector(size_t,
                                              const geometry_msgs::PoseArray&,
                                              int64_t);
template void ObservationAssembler::AddVector(
    size_t, const std_msgs::Float64MultiArray&, int64_t);
template void ObservationAssembler::AddVector(
    size_t, const std_msgs::Float32MultiArray&, int64_t);

void ObservationAssembler::AddImage(size_t camera,
                                    const sensor_msgs::Image& message,
                                    int64_t receipt) {
  const ImageConfig& image = config_.image;
  StreamEntry entry;
  try {
    entry.image = ImageToRgb(message, image.width, image.height);
  } catch (const std::invalid_argument& error) {
    throw SpecMismatch(
        image.topics().at(camera),
        "an rgb8/bgr8/rgba8/bgra8/mono8 image convertible to " +
            std::to_string(image.width) + "x" + std::to_string(image.height),
        std::to_string(message.width) + "x" + std::to_string(message.height) +
            " '" + message.encoding + "' (" + error.what() + ")");
  }
  streams_.AddImage(camera, StampOr(message.header.stamp, receipt),
                    std::move(entry));
}

void ObservationAssembler::AddCompressedImage(
    size_t camera, const sensor_msgs::CompressedImage& message,
    int64_t receipt) {
  const ImageConfig& image = config_.image;
  StreamEntry entry;
  try {
    entry.image = CompressedImageToRgb(message, image.width, image.height);
  } catch (const std::invalid_argument& error) {
    throw SpecMismatch(image.topics().at(camera),
                       "a jpeg or png image convertible to " +
                           std::to_string(image.width) + "x" +
                           std::to_string(image.height),
                       "'" + message.format + "' (" + error.what() + ")");
  }
  streams_.AddImage(camera, StampOr(message.header.stamp, receipt),
                    std::move(entry));
}

void ObservationAssembler::AddTf(const tf2_msgs::TFMessage& message,
                                 bool is_static) {
  streams_.AddTf(message, is_static);
}

std::vector<int64_t> ObservationAssembler::ProprioStamps() const {
  const std::deque<int64_t>& stamps = streams_.proprio().stamps();
  return std::vector<int64_t>(stamps.begin(), stamps.end());
}

}  // namespace oril_learning
