#include "oril_learning/ros/observation_streams.h"

#include <tf2/exceptions.h>

#include <algorithm>

#include "oril_learning/ros/msg_conversion.h"

namespace oril_learning {

ObservationStreams::ObservationStreams(const DatasetConfig& config,
                                       std::vector<std::string> topics,
                                       size_t history, double tf_cache)
    : config_(config),
      topics_(std::move(topics)),
      tolerance_(static_cast<int64_t>(config.alignment_tolerance * 1e9)),
      image_max_age_(static_cast<int64_t>(config.image.max_age * 1e9)),
      proprio_(history),
      images_(config.image.topics().size(),
              StampedStream<StreamEntry>(history)),
      vectors_(config.vectors.size(), StampedStream<StreamEntry>(history)),
      tf_(ros::Duration(tf_cache)) {
  topics_.resize(1 + config.vectors.size() + images_.size());
  for (const TransformConfig& t : config.transforms) {
    frames_.emplace_back(t.parent, t.child);
  }
}

void ObservationStreams::AddProprio(int64_t stamp, StreamEntry entry) {
  proprio_.Add(stamp, std::move(entry));
}

void ObservationStreams::AddVector(size_t vector, int64_t stamp,
                                   StreamEntry entry) {
  vectors_.at(vector).Add(stamp, std::move(entry));
}

void ObservationStreams::AddImage(size_t camera, int64_t stamp,
                                  StreamEntry entry) {
  images_.at(camera).Add(stamp, std::move(entry));
}

void ObservationStreams::AddTf(const tf2_msgs::TFMessage& message,
                               bool is_static) {
  for (const geometry_msgs::TransformStamped& t : message.transforms) {
    try {
      tf_.setTransform(t, "oril", is_static);
    } catch (const tf2::TransformException&) {
      // A malformed transform is tf2's to report; the lookup then fails.
    }
  }
}

void ObservationStreams::SetFrames(
    std::vector<std::pair<std::string, std::string>> frames) {
  frames_ = std::move(frames);
}

bool ObservationStreams::HasFrame(const std::string& frame) const {
  return tf_._frameExists(frame);
}

std::optional<AssembledObservation> ObservationStreams::Assemble(
    int64_t t, AssemblyFailure* failure, std::string* detail) const {
  AssembledObservation out;
  out.stamp = t;
  out.oldest_stamp = t;
  // The latest entry of `stream` within `max_age` of t, its stamp noted;
  // false (with the reason) when there is none or it is not finite.
  const auto use = [&](const StampedStream<StreamEntry>& stream,
                       int64_t max_age, const std::string& topic,
                       const char* limit) -> const StreamEntry* {
    const int64_t i = stream.Latest(t, max_age);
    if (i < 0) {
      *failure = AssemblyFailure::kMissing;
      *detail = "no " + topic + " within " + limit;
      return nullptr;
    }
    const StreamEntry& entry = stream.value(static_cast<size_t>(i));
    if (!entry.finite) {
      *failure = AssemblyFailure::kNonFinite;
      *detail = topic + " holds NaN or inf";
      return nullptr;
    }
    const int64_t stamp = stream.stamp(static_cast<size_t>(i));
    out.used.push_back(stamp);
    out.oldest_stamp = std::min(out.oldest_stamp, stamp);
    return &entry;
  };
  const StreamEntry* proprio =
      use(proprio_, tolerance_, topics_[0], "tolerance");
  if (proprio == nullptr) return std::nullopt;
  out.observation.vectors[kProprioKey] = proprio->values;
  for (size_t i = 0; i < vectors_.size(); ++i) {
    const StreamEntry* entry =
        use(vectors_[i], tolerance_, topics_[1 + i], "tolerance");
    if (entry == nullptr) return std::nullopt;
    out.observation.vectors[config_.vectors[i].key] = entry->values;
  }
  for (size_t i = 0; i < config_.transforms.size(); ++i) {
    const auto& [parent, child] = frames_.at(i);
    try {
      ros::Time stamp;
      stamp.fromNSec(static_cast<uint64_t>(t));
      out.observation.vectors[config_.transforms[i].key] =
          TransformToVector(tf_.lookupTransform(parent, child, stamp),
                            config_.transforms[i].rotation);
    } catch (const tf2::TransformException& error) {
      *failure = AssemblyFailure::kMissing;
      *detail = "tf " + parent + " -> " + child + ": " + error.what();
      return std::nullopt;
    } catch (const std::invalid_argument&) {
      *failure = AssemblyFailure::kNonFinite;
      *detail = "tf " + parent + " -> " + child + " holds NaN or inf";
      return std::nullopt;
    }
  }
  if (!images_.empty()) {
    // Row y of the model's image is row y of each camera, left to right
    // (each entry is width x height: the callers convert it so).
    const size_t row = static_cast<size_t>(config_.image.width) * 3;
    const size_t rows = static_cast<size_t>(config_.image.height);
    std::vector<uint8_t>& tiled = out.observation.image;
    tiled.resize(row * rows * images_.size());
    for (size_t c = 0; c < images_.size(); ++c) {
      const StreamEntry* entry =
          use(images_[c], image_max_age_, topics_[1 + vectors_.size() + c],
              "image.max_age");
      if (entry == nullptr) return std::nullopt;
      for (size_t y = 0; y < rows; ++y) {
        std::copy_n(entry->image.begin() + y * row, row,
                    tiled.begin() + (y * images_.size() + c) * row);
      }
    }
  }
  *failure = AssemblyFailure::kNone;
  detail->clear();
  return out;
}

}  // namespace oril_learning
