#include "oril_learning/ros/bag_dataset.h"

#include <glob.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <future>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "oril_learning/core/data/observation_layout.h"
#include "oril_learning/ros/bag_converter.h"
#include "oril_recorder/episode_labels.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

constexpr char kCacheFolder[] = ".oril_cache";

// The recorder's summary beside a bag (<stem>.yaml next to the real file,
// through symlinked splits); empty when there is none.
std::string RecorderSummaryPath(const std::string& bag) {
  std::error_code error;
  const fs::path real = fs::canonical(bag, error);
  if (error) return "";
  fs::path summary = real;
  summary.replace_extension(".yaml");
  return fs::is_regular_file(summary) ? summary.string() : "";
}

// Throws BagConversionError when the recorder's summary says the episode is
// incomplete (lost messages, a topic that does not cover the episode, no
// END): its bag holds less than the episode.
void CheckRecorderSummary(const std::string& bag) {
  const std::string path = RecorderSummaryPath(bag);
  if (path.empty()) return;
  YAML::Node summary;
  try {
    summary = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw BagConversionError(bag, "",
                             "its recorder summary " + path +
                                 " is not valid YAML (" + error.what() + ")");
  }
  if (!summary.IsMap() || !summary["complete"] ||
      summary["complete"].as<bool>(true)) {
    return;
  }
  std::string problems;
  for (const YAML::Node& problem : summary["problems"]) {
    problems +=
        (problems.empty() ? "" : "; ") +
        (problem.IsScalar() ? problem.as<std::string>() : YAML::Dump(problem));
  }
  throw BagConversionError(
      bag, "",
      "the recorder marked this episode incomplete (" + path + ": " +
          (problems.empty() ? std::string("no reason given") : problems) + ")");
}

// The folder an episode was recorded in: the real bag's, through symlinked
// splits (as for the recorder's summary).
fs::path RecordedFolder(const std::string& bag) {
  std::error_code error;
  const fs::path real = fs::canonical(bag, error);
  return (error ? fs::path(bag) : real).parent_path();
}

// The labels given after recording (oril_recorder/episode_labels.h) of each
// recorded folder, each file read once.
class FolderLabels {
 public:
  // nullptr when the episode has no label. Throws std::runtime_error naming
  // a labels file that cannot be read.
  const oril_recorder::EpisodeLabel* Find(const std::string& bag,
                                          const std::string& episode_id) {
    const std::string folder = RecordedFolder(bag).string();
    auto it = by_folder_.find(folder);
    if (it == by_folder_.end()) {
      try {
        it = by_folder_
                 .emplace(folder, oril_recorder::EpisodeLabels::Load(folder))
                 .first;
      } catch (const oril_recorder::LabelsError& error) {
        throw std::runtime_error(std::string("dataset: ") + error.what());
      }
    }
    return it->second.Find(episode_id);
  }

 private:
  std::map<std::string, oril_recorder::EpisodeLabels> by_folder_;
};

bool Selected(const std::vector<std::string>& sources,
              const std::string& source) {
  return sources.empty() ||
         std::find(sources.begin(), sources.end(), source) != sources.end();
}

// The conversion settings as text: every field that changes the arrays.
std::string ConversionSettings(const DatasetConfig& c) {
  std::ostringstream out;
  // How bags become steps; bump when that changes, so no cache converted by
  // an older rule is mapped. 2: episodes are [START, END), END excluded.
  // 3: the tf cache keeps every transform of the bag. 4: quaternions with
  // qw >= 0. 5: episodes the recorder's summary marks incomplete are not
  // used. 6: the image's own maximum age; episodes carry per-stream ages.
  // 7: one step per command stamp (the first of repeated ones).
  out << "conversion 7;";
  const auto list = [&out](const std::vector<std::string>& items) {
    for (const std::string& item : items) out << item << ',';
    out << ';';
  };
  out << c.episode_topic << ';' << c.proprio.topic << ';';
  list(c.proprio.joints);
  list(c.proprio.fields);
  for (const VectorTopicConfig& v : c.vectors) {
    out << v.key << ',' << v.topic << ',' << v.type << ',' << v.size << ';';
  }
  for (const TransformConfig& t : c.transforms) {
    out << t.key << ',' << t.parent << ',' << t.child << ',' << t.rotation
        << ';';
  }
  out << c.image.topic << ',' << c.image.width << ',' << c.image.height << ','
      << c.image.max_age << ';';
  // Absent for one camera, so one camera's caches keep their key.
  if (!c.image.more_topics.empty()) list(c.image.more_topics);
  out << c.action.topic << ',' << c.action.type << ','
      << c.action.joint_state_field << ';';
  list(c.action.joints);
  list(c.action.inferred_joints);
  list(c.action.position_rate_joints);
  list(c.demonstrations.sources);
  list(c.unlabeled.sources);
  out << c.alignment_tolerance << ';' << c.reward_topic;
  // Only when set, so that caches selected without labels keep their key.
  if (!c.demonstrations.labels.empty() || !c.unlabeled.labels.empty()) {
    out << ";labels=";
    list(c.demonstrations.labels);
    list(c.unlabeled.labels);
  }
  // Only when set, so that caches of one step per command keep their key.
  if (c.step_period > 0.0) out << ";step_period=" << c.step_period;
  return out.str();
}

std::string DefaultCacheDir(
    const DatasetConfig& config,
    const std::vector<std::string>& demonstration_bags) {
  if (!config.cache_dir.empty()) return config.cache_dir;
  const fs::path beside =
      fs::path(demonstration_bags.front()).parent_path() / kCacheFolder;
  std::error_code error;
  fs::create_directories(beside, error);
  if (!error && access(beside.c_str(), W_OK) == 0) return beside.string();
  // Read-only data folder: cache under ROS_HOME instead.
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const fs::path fallback =
      ros_home ? fs::path(ros_home) / "oril_cache"
               : fs::path(home ? home : "/tmp") / ".ros" / "oril_cache";
  return fallback.string();
}

}  // namespace

std::vector<std::string> ExpandBagGlobs(
    const std::vector<std::string>& patterns, const std::string& config_key) {
  std::set<std::string> paths;
  for (const std::string& pattern : patterns) {
    glob_t matches{};
    const int status =
        glob(pattern.c_str(), GLOB_TILDE | GLOB_BRACE, nullptr, &matches);
    if (status == GLOB_NOMATCH || matches.gl_pathc == 0) {
      globfree(&matches);
      throw std::invalid_argument("dataset config key '" + config_key +
                                  "': pattern '" + pattern +
                                  "' matches no bag");
    }
    if (status != 0) {
      globfree(&matches);
      throw std::invalid_argument("dataset config key '" + config_key +
                                  "': cannot expand pattern '" + pattern + "'");
    }
    for (size_t i = 0; i < matches.gl_pathc; ++i)
      paths.insert(matches.gl_pathv[i]);
    globfree(&matches);
  }
  return {paths.begin(), paths.end()};
}

namespace {

// A file as the cache key names it: size, modification time [ns], inode and
// device; and its content hash when asked (`verify`) or when its time is in
// whole seconds (a coarse filesystem: two writes within a second would
// look alike).
std::string FileIdentity(const std::string& path, bool verify) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw std::runtime_error("dataset: cannot stat '" + path +
                             "': " + std::strerror(errno));
  }
  const int64_t mtime_ns =
      static_cast<int64_t>(info.st_mtim.tv_sec) * 1000000000 +
      info.st_mtim.tv_nsec;
  const bool untrusted = info.st_mtim.tv_nsec == 0;
  std::string id =
      std::to_string(info.st_size) + ":" + std::to_string(mtime_ns) + ":" +
      std::to_string(info.st_ino) + ":" + std::to_string(info.st_dev);
  if (verify || untrusted) id += ":" + std::to_string(HashFileContent(path));
  return id;
}

}  // namespace

std::string DatasetCacheKey(const DatasetConfig& config,
                            const std::vector<std::string>& demonstration_bags,
                            const std::vector<std::string>& unlabeled_bags) {
  uint64_t hash = HashString(ConversionSettings(config));
  if (config.verify_cache) hash = HashString("verified", hash);
  std::set<fs::path> folders;
  for (const auto* bags : {&demonstration_bags, &unlabeled_bags}) {
    hash = HashString(bags == &demonstration_bags ? "D_E" : "D_U", hash);
    for (const std::string& bag : *bags) {
      folders.insert(RecordedFolder(bag));
      hash = HashString(bag, hash);
      hash = HashString(FileIdentity(bag, config.verify_cache), hash);
      // The summary decides whether the bag is used (recovery rewrites it).
      const std::string summary = RecorderSummaryPath(bag);
      if (!summary.empty()) {
        hash = HashString(FileIdentity(summary, config.verify_cache), hash);
      }
    }
  }
  // Labels decide which episodes are used and their outcomes.
  for (const fs::path& folder : folders) {
    const std::string labels = oril_recorder::LabelsPath(folder.string());
    if (fs::is_regular_file(labels)) {
      hash = HashString(labels, hash);
      hash = HashString(FileIdentity(labels, config.verify_cache), hash);
    }
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx",
                static_cast<unsigned long long>(hash));
  return text;
}

namespace {

struct BagResult {
  std::string bag;
  std::vector<ConvertedEpisode> episodes;
  std::vector<int64_t> vector_sizes;
  std::string error;  // a BagConversionError's text; empty = converted
};

BagResult ConvertOneBag(const std::string& bag, const DatasetConfig& config) {
  BagResult result;
  result.bag = bag;
  try {
    CheckRecorderSummary(bag);
    result.episodes = ConvertBag(bag, config, &result.vector_sizes);
  } catch (const BagConversionError& error) {
    result.error = error.what();
  }
  return result;
}

size_t ConversionThreads(const DatasetConfig& config) {
  if (config.conversion_threads > 0) {
    return static_cast<size_t>(config.conversion_threads);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

// The config's bags: each set expanded, and all of them once.
struct DatasetBags {
  std::vector<std::string> demonstrations, unlabeled;
  std::set<std::string> demonstration_set, unlabeled_set, all;
};

DatasetBags ResolveDatasetBags(const DatasetConfig& config) {
  DatasetBags bags;
  bags.demonstrations =
      ExpandBagGlobs(config.demonstrations.bags, "demonstrations.bags");
  bags.unlabeled = ExpandBagGlobs(config.unlabeled.bags, "unlabeled.bags");
  bags.demonstration_set = {bags.demonstrations.begin(),
                            bags.demonstrations.end()};
  bags.unlabeled_set = {bags.unlabeled.begin(), bags.unlabeled.end()};
  bags.all = bags.demonstration_set;
  bags.all.insert(bags.unlabeled.begin(), bags.unlabeled.end());
  return bags;
}

// Where the dataset's cache lives, and its key there.
struct CacheAddress {
  std::string dir, key;
};

// Converts every bag (in parallel, written in order) into the cache at
// `cache` and maps it.
CachedDataset ConvertIntoCache(const DatasetConfig& config,
                               const DatasetBags& bags,
                               const CacheAddress& cache,
                               const LogFunction& log) {
  const std::string& cache_dir = cache.dir;
  const std::string& key = cache.key;
  const std::set<std::string>& all = bags.all;
  log("dataset: converting " + std::to_string(all.size()) + " bags into " +
      cache_dir + "/" + key);
  std::vector<int64_t> vector_sizes;
  std::vector<SkippedBag> skipped;
  FolderLabels labels;
  std::optional<DatasetCacheWriter> writer;
  // Bags convert in parallel (one per core, at most `threads` in flight)
  // and are written in order, so the cache is the same for any count.
  const std::vector<std::string> ordered(all.begin(), all.end());
  const size_t threads = ConversionThreads(config);
  std::deque<std::future<BagResult>> in_flight;
  size_t next = 0, done = 0;
  const auto launch = [&] {
    while (next < ordered.size() && in_flight.size() < threads) {
      const std::string bag = ordered[next++];
      in_flight.push_back(std::async(std::launch::async, [bag, &config] {
        return ConvertOneBag(bag, config);
      }));
    }
  };
  launch();
  while (!in_flight.empty()) {
    BagResult result = in_flight.front().get();
    in_flight.pop_front();
    launch();
    const std::string& bag = result.bag;
    ++done;
    std::vector<ConvertedEpisode> episodes = std::move(result.episodes);
    std::string error = result.error;
    // Vector sizes learned from a bag must hold for every other one (a
    // bag that gave no episode has learned nothing).
    if (error.empty() && episodes.empty()) {
      // nothing to check
    } else if (error.empty() && vector_sizes.empty()) {
      vector_sizes = result.vector_sizes;
    } else if (error.empty() && result.vector_sizes != vector_sizes) {
      error = BagConversionError(bag, "",
                                 "its vector observations differ in size "
                                 "from the earlier bags'")
                  .what();
    }
    if (!error.empty()) {
      if (config.strict) {
        throw std::runtime_error(error + " (strict: refusing the dataset)");
      }
      log("dataset: skipping " + error);
      skipped.push_back({bag, error});
      continue;
    }
    if (!writer) {
      writer.emplace(cache_dir, key, SpecFor(config, vector_sizes),
                     config.action.names(), !config.reward_topic.empty());
    }
    for (ConvertedEpisode& episode : episodes) {
      const oril_recorder::EpisodeLabel* label = labels.Find(bag, episode.id);
      if (label && label->outcome) episode.outcome = *label->outcome;
      if (label && label->discarded()) {
        log("dataset: bag '" + bag + "' episode '" + episode.id +
            "' is labelled discard (" +
            oril_recorder::LabelsPath(RecordedFolder(bag).string()) +
            "): not used");
        continue;
      }
      const auto picked = [&](const BagSelection& selection) {
        return Selected(selection.sources, episode.source) &&
               oril_recorder::LabelSelected(selection.labels, label,
                                            episode.outcome);
      };
      if (bags.demonstration_set.count(bag) && picked(config.demonstrations)) {
        writer->AddEpisode(episode, EpisodeLabel::kDemonstration);
      } else if (bags.unlabeled_set.count(bag) && picked(config.unlabeled)) {
        writer->AddEpisode(episode, EpisodeLabel::kUnlabeled);
      }
      if (episode.dropped_steps > 0) {
        log("dataset: bag '" + bag + "' episode '" + episode.id +
            "': dropped " + std::to_string(episode.dropped_steps) + " steps (" +
            episode.drop_reason + ")");
      }
    }
    if (done % 50 == 0 || done == all.size()) {
      log("dataset: converted " + std::to_string(done) + "/" +
          std::to_string(all.size()) + " bags");
    }
  }
  if (!writer) {
    throw std::runtime_error(
        "dataset: no bag could be converted (first error: " +
        skipped.front().reason + ")");
  }
  for (const SkippedBag& s : skipped) writer->AddSkipped(s);
  writer->Commit();
  std::optional<CachedDataset> cached = LoadDatasetCache(cache_dir, key);
  if (!cached)
    throw std::runtime_error("dataset: cache vanished after writing");
  return std::move(*cached);
}

// Refuses a dataset without demonstrations or without unlabeled episodes
// (for evaluation: without episodes), and says where its actions come from.
CachedDataset CheckedDataset(const DatasetConfig& config, CachedDataset dataset,
                             const LogFunction& log, DatasetPurpose purpose) {
  int64_t demos = 0, others = 0;
  for (const EpisodeRecord& e : dataset.episodes) {
    (e.label == EpisodeLabel::kDemonstration ? demos : others)++;
  }
  for (const SkippedBag& s : dataset.skipped) {
    log("dataset: skipped bag '" + s.bag + "': " + s.reason);
  }
  if (purpose == DatasetPurpose::kEvaluation && demos + others == 0) {
    throw std::invalid_argument(
        "dataset: no episode (check 'demonstrations.bags', 'unlabeled.bags', "
        "their '.sources' and '.labels')");
  }
  if (purpose == DatasetPurpose::kTraining && demos == 0) {
    throw std::invalid_argument(
        "dataset: no demonstration episode (check "
        "'demonstrations.bags', '.sources' and '.labels')");
  }
  if (purpose == DatasetPurpose::kTraining && others == 0) {
    throw std::invalid_argument(
        "dataset: no unlabeled episode (check "
        "'unlabeled.bags', '.sources' and '.labels')");
  }
  const ActionConfig& a = config.action;
  dataset.action_source =
      a.inferred()
          ? "inferred from " + a.topic +
                ": the velocity reached over the next joint state, "
                "measured there (position differences for " +
                std::to_string(a.position_rate_joints.size()) + " joints)"
          : "commanded, " + a.topic + " (" + a.type + ")" +
                (a.inferred_joints.empty()
                     ? ""
                     : "; " + std::to_string(a.inferred_joints.size()) +
                           " joints inferred from the joint states (the "
                           "velocity over the joint-state period holding "
                           "the step)");
  log("dataset: actions " + dataset.action_source);
  log("dataset: " + std::to_string(demos) + " demonstration and " +
      std::to_string(others) + " unlabeled episodes, " +
      std::to_string(dataset.dataset.num_steps()) + " steps, " +
      std::to_string(dataset.skipped.size()) + " bags skipped");
  return dataset;
}

}  // namespace

CachedDataset LoadBagDataset(const DatasetConfig& config,
                             const LogFunction& log, DatasetPurpose purpose) {
  const DatasetBags bags = ResolveDatasetBags(config);
  const CacheAddress cache{
      DefaultCacheDir(config, bags.demonstrations),
      DatasetCacheKey(config, bags.demonstrations, bags.unlabeled)};
  std::optional<CachedDataset> mapped = LoadDatasetCache(cache.dir, cache.key);
  if (mapped) {
    log("dataset: mapped cache " + mapped->path + " (" +
        std::to_string(mapped->dataset.num_steps()) + " steps, " +
        std::to_string(mapped->episodes.size()) + " episodes)");
    return CheckedDataset(config, std::move(*mapped), log, purpose);
  }
  return CheckedDataset(config, ConvertIntoCache(config, bags, cache, log), log,
                        purpose);
}

}  // namespace oril_learning
