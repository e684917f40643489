// Reads one episode bag (or a bag of several episodes cut by EpisodeEvents)
// into aligned control steps, following a DatasetConfig. Uses rosbag's
// storage API and tf2's BufferCore only: no master, no roscpp.
#ifndef ORIL_LEARNING_ROS_BAG_CONVERTER_H_
#define ORIL_LEARNING_ROS_BAG_CONVERTER_H_

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "oril_learning/core/data/converted_episode.h"
#include "oril_learning/core/data/dataset.h"
#include "oril_learning/core/data/dataset_config.h"

namespace oril_learning {

// A bag that cannot be converted; what() names the bag and, where one is to
// blame, the topic.
class BagConversionError : public std::runtime_error {
 public:
  BagConversionError(const std::string& bag, const std::string& topic,
                     const std::string& why);
  const std::string& bag() const { return bag_; }
  const std::string& topic() const { return topic_; }

 private:
  std::string bag_, topic_;
};

// Converts every episode in `bag`. Throws BagConversionError for an
// unreadable or truncated bag, a missing topic, a topic of the wrong type, a
// wrong image encoding, non-finite values, or joint names that do not match.
// `vector_sizes`: sizes of config.vectors; a 0 entry is filled in from this
// bag's first message and must then hold for every later bag.
std::vector<ConvertedEpisode> ConvertBag(const std::string& bag,
                                         const DatasetConfig& config,
                                         std::vector<int64_t>* vector_sizes);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_BAG_CONVERTER_H_
