// Builds the training dataset from episode bags: resolves the config's
// globs, labels episodes as demonstrations or unlabeled, converts every bag
// (skipping or refusing bad ones, see DatasetConfig::strict), and goes
// through the converted-dataset cache, so the second start maps the cache
// instead of parsing bags.
#ifndef ORIL_LEARNING_ROS_BAG_DATASET_H_
#define ORIL_LEARNING_ROS_BAG_DATASET_H_

#include <functional>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset_cache.h"
#include "oril_learning/core/data/dataset_config.h"

namespace oril_learning {

// Paths matching the patterns (~ expanded), sorted, without duplicates.
// Throws std::invalid_argument naming `config_key` and the pattern when a
// pattern matches nothing.
std::vector<std::string> ExpandBagGlobs(
    const std::vector<std::string>& patterns, const std::string& config_key);

// The cache key of this config over these bags (content-hashed).
std::string DatasetCacheKey(const DatasetConfig& config,
                            const std::vector<std::string>& demonstration_bags,
                            const std::vector<std::string>& unlabeled_bags);

using LogFunction = std::function<void(const std::string&)>;

// Training needs both demonstrations and unlabeled episodes; evaluating a
// policy on recorded episodes (evaluate_offline) needs only some episodes.
enum class DatasetPurpose { kTraining, kEvaluation };

// Loads (from cache) or converts the dataset. Throws std::invalid_argument /
// std::runtime_error before any training when the config matches no bag,
// when `strict` and a bag fails, or when no episode remains (for training:
// no demonstration or no unlabeled episode). Progress and every skipped bag
// go to `log`.
CachedDataset LoadBagDataset(
    const DatasetConfig& config, const LogFunction& log,
    DatasetPurpose purpose = DatasetPurpose::kTraining);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_BAG_DATASET_H_
