#include "oril_learning/deploy/observation_assembler.h"

#include <tf2/exceptions.h>

#include <algorithm>

#include "oril_learning/core/step_alignment.h"
#include "oril_learning/ros/bag_converter.h"
#include "oril_learning/ros/msg_conversion.h"

namespace oril_learning {
namespace {

constexpr char kProprioKey[] = "proprio";  // as the bag converter names it
constexpr int64_t kPoseSize = 7;           // x y z qx qy qz qw

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return "[" + out + "]";
}

int64_t StampOr(const ros::Time& stamp, int64_t receipt) {
  return stamp.isZero() ? receipt : static_cast<int64_t>(stamp.toNSec());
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
      history_(std::max<size_t>(history, 1)),
      tolerance_(static_cast<int64_t>(config.alignment_tolerance * 1e9)),
      image_max_age_(static_cast<int64_t>(config.image.max_age * 1e9)),
      vectors_(config.vectors.size()),
      tf_(ros::Duration(kTfCacheTime)) {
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

void ObservationAssembler::Insert(Stream* stream, Entry entry) {
  // Usually in order; a late message goes to its place.
  auto at = stream->end();
  while (at != stream->begin() && std::prev(at)->stamp > entry.stamp) --at;
  if (at != stream->begin() && std::prev(at)->stamp == entry.stamp) {
    *std::prev(at) = std::move(entry);  // a republished step: same stamp
  } else {
    stream->insert(at, std::move(entry));
  }
  while (stream->size() > history_) stream->pop_front();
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
  Entry entry;
  entry.stamp = StampOr(message.header.stamp, receipt);
  try {
    entry.values = JointStateToVector(message, config_.proprio.joints,
                                      config_.proprio.fields);
  } catch (const std::invalid_argument&) {
    entry.finite = false;  // names and sizes were checked: a NaN or inf
  }
  Insert(&proprio_, std::move(entry));
}

void ObservationAssembler::AddVector(size_t vector, std::vector<float> values,
                                     bool finite, int64_t stamp) {
  Entry entry;
  entry.stamp = stamp;
  entry.values = std::move(values);
  entry.finite = finite;
  Insert(&vectors_.at(vector), std::move(entry));
}

void ObservationAssembler::AddPoseArray(size_t vector,
                                        const geometry_msgs::PoseArray& message,
                                        int64_t receipt) {
  const int64_t expected = vector_size(vector);
  const int64_t got = static_cast<int64_t>(message.poses.size()) * kPoseSize;
  if (got != expected) {
    throw SpecMismatch(config_.vectors.at(vector).topic,
                       std::to_string(expected / kPoseSize) + " poses (" +
                           std::to_string(expected) + " values)",
                       std::to_string(message.poses.size()) + " poses (" +
                           std::to_string(got) + " values)");
  }
  std::vector<float> values;
  bool finite = true;
  try {
    values = PoseArrayToVector(message);
  } catch (const std::invalid_argument&) {
    finite = false;
  }
  AddVector(vector, std::move(values), finite,
            StampOr(message.header.stamp, receipt));
}

namespace {

template <typename Array>
void CheckArraySize(const Array& message, int64_t expected,
                    const std::string& topic) {
  const int64_t got = static_cast<int64_t>(message.data.size());
  if (got != expected) {
    throw SpecMismatch(topic, std::to_string(expected) + " values",
                       std::to_string(got) + " values");
  }
}

// The array's values, or empty with *finite false when one is NaN/inf (the
// step then goes out as a zero command, not an exception).
template <typename Array>
std::vector<float> FiniteOrEmpty(const Array& message, bool* finite) {
  try {
    return MultiArrayToVector(message);
  } catch (const std::invalid_argument&) {
    *finite = false;
    return {};
  }
}

}  // namespace

void ObservationAssembler::AddMultiArray(
    size_t vector, const std_msgs::Float64MultiArray& message,
    int64_t receipt) {
  CheckArraySize(message, vector_size(vector),
                 config_.vectors.at(vector).topic);
  bool finite = true;
  std::vector<float> values = FiniteOrEmpty(message, &finite);
  AddVector(vector, std::move(values), finite, receipt);
}

void ObservationAssembler::AddMultiArray(
    size_t vector, const std_msgs::Float32MultiArray& message,
    int64_t receipt) {
  CheckArraySize(message, vector_size(vector),
                 config_.vectors.at(vector).topic);
  bool finite = true;
  std::vector<float> values = FiniteOrEmpty(message, &finite);
  AddVector(vector, std::move(values), finite, receipt);
}

void ObservationAssembler::AddImage(const sensor_msgs::Image& message,
                                    int64_t receipt) {
  Entry entry;
  entry.stamp = StampOr(message.header.stamp, receipt);
  try {
    entry.image = ImageToRgb(message, static_cast<int>(spec_.image_width),
                             static_cast<int>(spec_.image_height));
  } catch (const std::invalid_argument& error) {
    throw SpecMismatch(config_.image.topic,
                       "an rgb8/bgr8/rgba8/bgra8/mono8 image convertible to " +
                           std::to_string(spec_.image_width) + "x" +
                           std::to_string(spec_.image_height),
                       std::to_string(message.width) + "x" +
                           std::to_string(message.height) + " '" +
                           message.encoding + "' (" + error.what() + ")");
  }
  Insert(&image_, std::move(entry));
}

void ObservationAssembler::AddCompressedImage(
    const sensor_msgs::CompressedImage& message, int64_t receipt) {
  Entry entry;
  entry.stamp = StampOr(message.header.stamp, receipt);
  try {
    entry.image =
        CompressedImageToRgb(message, static_cast<int>(spec_.image_width),
                             static_cast<int>(spec_.image_height));
  } catch (const std::invalid_argument& error) {
    throw SpecMismatch(config_.image.topic,
                       "a jpeg or png image convertible to " +
                           std::to_string(spec_.image_width) + "x" +
                           std::to_string(spec_.image_height),
                       "'" + message.format + "' (" + error.what() + ")");
  }
  Insert(&image_, std::move(entry));
}

void ObservationAssembler::AddTf(const tf2_msgs::TFMessage& message,
                                 bool is_static) {
  for (const geometry_msgs::TransformStamped& t : message.transforms) {
    try {
      tf_.setTransform(t, "live", is_static);
    } catch (const tf2::TransformException&) {
      // A malformed transform is tf2's to report; the lookup then fails.
    }
  }
}

const ObservationAssembler::Entry* ObservationAssembler::Find(
    const Stream& stream, int64_t t, int64_t max_age) const {
  std::vector<int64_t> stamps;
  stamps.reserve(stream.size());
  for (const Entry& e : stream) stamps.push_back(e.stamp);
  const int64_t i = LatestAtOrBefore(stamps, t, max_age);
  return i < 0 ? nullptr : &stream[static_cast<size_t>(i)];
}

std::optional<AssembledObservation> ObservationAssembler::Assemble(
    int64_t t, AssemblyFailure* failure, std::string* detail) const {
  AssembledObservation out;
  out.stamp = t;
  out.oldest_stamp = t;
  const auto use = [&](const Entry* entry, const std::string& topic) {
    if (entry == nullptr) {
      *failure = AssemblyFailure::kMissing;
      *detail = "no " + topic + " message stamped within its maximum age";
      return false;
    }
    if (!entry->finite) {
      *failure = AssemblyFailure::kNonFinite;
      *detail = topic + " holds NaN or inf";
      return false;
    }
    out.oldest_stamp = std::min(out.oldest_stamp, entry->stamp);
    return true;
  };
  const Entry* proprio = Find(proprio_, t, tolerance_);
  if (!use(proprio, config_.proprio.topic)) return std::nullopt;
  out.observation.vectors[kProprioKey] = proprio->values;
  for (size_t i = 0; i < vectors_.size(); ++i) {
    const Entry* entry = Find(vectors_[i], t, tolerance_);
    if (!use(entry, config_.vectors[i].topic)) return std::nullopt;
    out.observation.vectors[config_.vectors[i].key] = entry->values;
  }
  for (const TransformConfig& tc : config_.transforms) {
    try {
      ros::Time stamp;
      stamp.fromNSec(static_cast<uint64_t>(t));
      out.observation.vectors[tc.key] = TransformToVector(
          tf_.lookupTransform(tc.parent, tc.child, stamp), tc.rotation);
    } catch (const tf2::TransformException& error) {
      *failure = AssemblyFailure::kMissing;
      *detail = "tf " + tc.parent + " -> " + tc.child + ": " + error.what();
      return std::nullopt;
    } catch (const std::invalid_argument&) {
      *failure = AssemblyFailure::kNonFinite;
      *detail = "tf " + tc.parent + " -> " + tc.child + " holds NaN or inf";
      return std::nullopt;
    }
  }
  if (spec_.has_image()) {
    const Entry* entry = Find(image_, t, image_max_age_);
    if (!use(entry, config_.image.topic)) return std::nullopt;
    out.observation.image = entry->image;
  }
  *failure = AssemblyFailure::kNone;
  detail->clear();
  return out;
}

std::vector<int64_t> ObservationAssembler::ProprioStamps() const {
  std::vector<int64_t> stamps;
  for (const Entry& e : proprio_) stamps.push_back(e.stamp);
  return stamps;
}

}  // namespace oril_learning
