// The converted-dataset cache (oril_learning/README.md, "From bags to a trained
// policy"): one folder per dataset,
// `<cache_dir>/<key>/`, holding raw little-endian arrays (state.f32,
// actions.f32, rewards.f32, image.u8) and meta.yaml (layout, episodes,
// skipped bags). The key hashes the bags' content and the conversion
// settings, so a changed bag or config never reuses a stale cache. Loading
// memory-maps the arrays (and stamps.i64: each step's ROS time [ns]): datasets
// larger than RAM train, and a restart does not re-parse bags. ROS-free.
#ifndef ORIL_LEARNING_CORE_DATA_DATASET_CACHE_H_
#define ORIL_LEARNING_CORE_DATA_DATASET_CACHE_H_

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "oril_learning/core/data/converted_episode.h"
#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

// Everything known about one episode of a converted dataset.
struct EpisodeRecord {
  std::string id, bag, source, task;
  std::string robot;  // ConvertedEpisode::robot
  EpisodeLabel label = EpisodeLabel::kUnlabeled;
  int outcome = -1;  // EpisodeEvent outcome, -1 unknown
  bool complete = true;
  int64_t begin = 0, length = 0;  // steps in the dataset's arrays
  int64_t dropped_steps = 0;
  std::string drop_reason;
  std::vector<StreamAge> ages;  // ConvertedEpisode::ages
};

// "demonstration" or "unlabeled", as written in meta.yaml and run reports.
const char* EpisodeLabelName(EpisodeLabel label);

struct SkippedBag {
  std::string bag, reason;
};

struct CachedDataset {
  Dataset dataset;
  std::vector<EpisodeRecord> episodes;  // same order as dataset.episodes()
  std::vector<SkippedBag> skipped;
  at::Tensor stamps;  // [N] int64: ROS time of each step's action [ns]
  std::string path;   // the cache folder
  // Where the actions came from, for the dataset report (LoadBagDataset).
  std::string action_source;
};

// 64-bit FNV-1a over a file's 64-bit words (throws std::runtime_error
// naming it).
uint64_t HashFileContent(const std::string& path);
// 64-bit FNV-1a of a string, for composing keys.
uint64_t HashString(const std::string& text, uint64_t seed = 0);

// Streams episodes into `<cache_dir>/<key>.partial/`; Commit() writes
// meta.yaml and renames the folder to `<key>/`, so a killed conversion
// never leaves a cache that looks complete.
class DatasetCacheWriter {
 public:
  DatasetCacheWriter(const std::string& cache_dir, const std::string& key,
                     ObservationSpec spec,
                     std::vector<std::string> action_names, bool has_rewards);
  ~DatasetCacheWriter();
  DatasetCacheWriter(const DatasetCacheWriter&) = delete;
  DatasetCacheWriter& operator=(const DatasetCacheWriter&) = delete;

  void AddEpisode(const ConvertedEpisode& episode, EpisodeLabel label);
  void AddSkipped(const SkippedBag& skipped);
  int64_t num_steps() const { return steps_; }
  // Returns the committed folder.
  std::string Commit();

 private:
  struct Files;
  std::string cache_dir_, key_, partial_;
  ObservationSpec spec_;
  std::vector<std::string> action_names_;
  bool has_rewards_;
  std::unique_ptr<Files> files_;
  std::vector<EpisodeRecord> episodes_;
  std::vector<SkippedBag> skipped_;
  int64_t steps_ = 0;
};

// The cache `<cache_dir>/<key>/`, memory-mapped, or nullopt when there is
// none. Throws std::runtime_error naming the file when it is corrupt.
std::optional<CachedDataset> LoadDatasetCache(const std::string& cache_dir,
                                              const std::string& key);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_DATASET_CACHE_H_
