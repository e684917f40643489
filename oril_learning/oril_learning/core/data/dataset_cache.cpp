#include "oril_learning/core/data/dataset_cache.h"

#include <ATen/ATen.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kFnvOffset = 14695981039346656037ull;
constexpr uint64_t kFnvPrime = 1099511628211ull;
constexpr size_t kHashChunk = 1 << 20;  // [bytes] read per call
constexpr int kFormatVersion = 1;       // bump when the layout changes

constexpr char kStateFile[] = "state.f32";
constexpr char kActionsFile[] = "actions.f32";
constexpr char kRewardsFile[] = "rewards.f32";
constexpr char kImageFile[] = "image.u8";
constexpr char kStampsFile[] = "stamps.i64";
constexpr char kMetaFile[] = "meta.yaml";

uint64_t Fnv(const uint8_t* data, size_t size, uint64_t hash) {
  for (size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= kFnvPrime;
  }
  return hash;
}

std::string Errno() { return std::strerror(errno); }

// A private mapping of a whole file, unmapped with the last tensor that
// views it.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) : path_(path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0)
      throw std::runtime_error("cannot open cache file '" + path +
                               "': " + Errno());
    struct stat info {};
    if (fstat(fd, &info) != 0) {
      ::close(fd);
      throw std::runtime_error("cannot stat cache file '" + path +
                               "': " + Errno());
    }
    size_ = static_cast<size_t>(info.st_size);
    if (size_ > 0) {
      // Private and writable: copy-on-write pages, so a stray in-place op
      // can never fault or change the file.
      data_ = mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
      if (data_ == MAP_FAILED) {
        ::close(fd);
        throw std::runtime_error("cannot map cache file '" + path +
                                 "': " + Errno());
      }
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_ && data_ != MAP_FAILED) munmap(data_, size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  void* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  std::string path_;
  void* data_ = nullptr;
  size_t size_ = 0;
};

// A tensor over a mapped file; checks the file holds exactly `sizes`.
at::Tensor MapTensor(const std::string& path, std::vector<int64_t> sizes,
                     at::ScalarType type) {
  auto file = std::make_shared<MappedFile>(path);
  int64_t count = 1;
  for (const int64_t s : sizes) count *= s;
  const size_t expected = static_cast<size_t>(count) * at::elementSize(type);
  if (file->size() != expected) {
    throw std::runtime_error(
        "cache file '" + path + "' holds " + std::to_string(file->size()) +
        " bytes, expected " + std::to_string(expected) + ": corrupt cache");
  }
  if (count == 0) return at::empty(sizes, at::TensorOptions().dtype(type));
  // The deleter owns the mapping.
  return at::from_blob(
      file->data(), sizes, [file](void*) {}, at::TensorOptions().dtype(type));
}

void WriteAll(std::FILE* file, const void* data, size_t bytes,
              const std::string& path) {
  if (bytes > 0 && std::fwrite(data, 1, bytes, file) != bytes) {
    throw std::runtime_error("cannot write cache file '" + path +
                             "': " + Errno() + " (disk full?)");
  }
}

}  // namespace

const char* EpisodeLabelName(EpisodeLabel label) {
  return label == EpisodeLabel::kDemonstration ? "demonstration" : "unlabeled";
}

uint64_t HashString(const std::string& text, uint64_t seed) {
  return Fnv(reinterpret_cast<const uint8_t*>(text.data()), text.size(),
             seed ? seed : kFnvOffset);
}

uint64_t HashFileContent(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read '" + path + "'");
  std::vector<uint64_t> buffer(kHashChunk / sizeof(uint64_t));
  uint64_t hash = kFnvOffset;
  while (file) {
    file.read(reinterpret_cast<char*>(buffer.data()), kHashChunk);
    const size_t bytes = static_cast<size_t>(file.gcount());
    // FNV-1a over 64-bit words (8x fewer multiplies than per byte: every
    // start hashes all bags), then the tail bytewise.
    const size_t words = bytes / sizeof(uint64_t);
    for (size_t i = 0; i < words; ++i) {
      hash ^= buffer[i];
      hash *= kFnvPrime;
    }
    hash = Fnv(reinterpret_cast<const uint8_t*>(buffer.data()) +
                   words * sizeof(uint64_t),
               bytes - words * sizeof(uint64_t), hash);
  }
  return hash;
}

struct DatasetCacheWriter::Files {
  struct File {
    std::string path;
    std::FILE* handle = nullptr;
  };
  File state, actions, rewards, image, stamps;
  ~Files() {
    for (File* f : {&state, &actions, &rewards, &image, &stamps}) {
      if (f->handle) std::fclose(f->handle);
    }
  }
};

namespace {

// Removes <key>.partial.<pid> folders of processes that no longer run (a
// conversion killed before its commit).
void RemoveAbandonedPartials(const std::string& cache_dir,
                             const std::string& key) {
  std::error_code error;
  const std::string prefix = key + ".partial.";
  for (const auto& entry : fs::directory_iterator(cache_dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const pid_t pid = static_cast<pid_t>(
        std::strtol(name.c_str() + prefix.size(), nullptr, 10));
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) {
      fs::remove_all(entry.path(), error);
    }
  }
}

}  // namespace

DatasetCacheWriter::DatasetCacheWriter(const std::string& cache_dir,
                                       const std::string& key,
                                       ObservationSpec spec,
                                       std::vector<std::string> action_names,
                                       bool has_rewards)
    : cache_dir_(cache_dir),
      key_(key),
      // Per process: two runs converting the same bags at once (the
      // study's parallel jobs) must not write into one folder.
      partial_(cache_dir + "/" + key + ".partial." +
               std::to_string(::getpid())),
      spec_(std::move(spec)),
      action_names_(std::move(action_names)),
      has_rewards_(has_rewards),
      files_(std::make_unique<Files>()) {
  std::error_code error;
  RemoveAbandonedPartials(cache_dir, key);
  fs::create_directories(partial_, error);
  if (error) {
    throw std::runtime_error("cannot create cache folder '" + partial_ +
                             "': " + error.message());
  }
  const auto open = [this](Files::File& f, const char* name) {
    f.path = partial_ + "/" + name;
    f.handle = std::fopen(f.path.c_str(), "wb");
    if (!f.handle) {
      throw std::runtime_error("cannot create cache file '" + f.path +
                               "': " + Errno());
    }
  };
  open(files_->state, kStateFile);
  open(files_->actions, kActionsFile);
  open(files_->stamps, kStampsFile);
  if (has_rewards_) open(files_->rewards, kRewardsFile);
  if (spec_.has_image()) open(files_->image, kImageFile);
}

DatasetCacheWriter::~DatasetCacheWriter() {
  if (files_) {  // not committed: leave nothing that looks like a cache
    files_.reset();
    std::error_code error;
    fs::remove_all(partial_, error);
  }
}

void DatasetCacheWriter::AddEpisode(const ConvertedEpisode& episode,
                                    EpisodeLabel label) {
  EpisodeRecord record;
  record.id = episode.id;
  record.bag = episode.bag;
  record.source = episode.source;
  record.task = episode.task;
  record.robot = episode.robot;
  record.label = label;
  record.outcome = episode.outcome;
  record.complete = episode.complete;
  record.begin = steps_;
  record.length = static_cast<int64_t>(episode.steps.size());
  record.dropped_steps = episode.dropped_steps;
  record.drop_reason = episode.drop_reason;
  record.ages = episode.ages;

  const size_t image_bytes =
      static_cast<size_t>(spec_.image_height * spec_.image_width * 3);
  std::vector<float> state;
  for (const ConvertedStep& step : episode.steps) {
    state.clear();
    for (const auto& [key, size] : spec_.vector_keys) {
      const auto found = step.observation.vectors.find(key);
      if (found == step.observation.vectors.end() ||
          static_cast<int64_t>(found->second.size()) != size) {
        throw std::invalid_argument("episode '" + episode.id + "' of bag '" +
                                    episode.bag + "': observation '" + key +
                                    "' missing or of the wrong size");
      }
      state.insert(state.end(), found->second.begin(), found->second.end());
    }
    if (step.action.size() != action_names_.size()) {
      throw std::invalid_argument("episode '" + episode.id +
                                  "': action of the wrong size");
    }
    WriteAll(files_->state.handle, state.data(), state.size() * sizeof(float),
             files_->state.path);
    WriteAll(files_->actions.handle, step.action.data(),
             step.action.size() * sizeof(float), files_->actions.path);
    WriteAll(files_->stamps.handle, &step.stamp, sizeof(step.stamp),
             files_->stamps.path);
    if (has_rewards_) {
      const float reward = step.reward.value_or(0.0f);
      WriteAll(files_->rewards.handle, &reward, sizeof(float),
               files_->rewards.path);
    }
    if (spec_.has_image()) {
      if (step.observation.image.size() != image_bytes) {
        throw std::invalid_argument("episode '" + episode.id +
                                    "': image of the wrong size");
      }
      WriteAll(files_->image.handle, step.observation.image.data(), image_bytes,
               files_->image.path);
    }
  }
  steps_ += record.length;
  episodes_.push_back(std::move(record));
}

void DatasetCacheWriter::AddSkipped(const SkippedBag& skipped) {
  skipped_.push_back(skipped);
}

std::string DatasetCacheWriter::Commit() {
  for (Files::File* f : {&files_->state, &files_->actions, &files_->rewards,
                         &files_->image, &files_->stamps}) {
    if (f->handle && std::fclose(f->handle) != 0) {
      f->handle = nullptr;
      throw std::runtime_error("cannot close cache file '" + f->path +
                               "': " + Errno() + " (disk full?)");
    }
    f->handle = nullptr;
  }
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatVersion;
  out << YAML::Key << "key" << YAML::Value << key_;
  out << YAML::Key << "steps" << YAML::Value << steps_;
  out << YAML::Key << "has_rewards" << YAML::Value << has_rewards_;
  out << YAML::Key << "vector_keys" << YAML::Value << YAML::BeginSeq;
  for (const auto& [name, size] : spec_.vector_keys) {
    out << YAML::Flow << YAML::BeginSeq << name << size << YAML::EndSeq;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "image" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << spec_.image_key << spec_.image_height << spec_.image_width
      << YAML::EndSeq;
  out << YAML::Key << "action_names" << YAML::Value << YAML::Flow
      << action_names_;
  out << YAML::Key << "episodes" << YAML::Value << YAML::BeginSeq;
  for (const EpisodeRecord& e : episodes_) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << e.id;
    out << YAML::Key << "bag" << YAML::Value << e.bag;
    out << YAML::Key << "source" << YAML::Value << e.source;
    out << YAML::Key << "task" << YAML::Value << e.task;
    out << YAML::Key << "robot" << YAML::Value << e.robot;
    out << YAML::Key << "label" << YAML::Value << EpisodeLabelName(e.label);
    out << YAML::Key << "outcome" << YAML::Value << e.outcome;
    out << YAML::Key << "complete" << YAML::Value << e.complete;
    out << YAML::Key << "begin" << YAML::Value << e.begin;
    out << YAML::Key << "length" << YAML::Value << e.length;
    out << YAML::Key << "dropped_steps" << YAML::Value << e.dropped_steps;
    out << YAML::Key << "drop_reason" << YAML::Value << e.drop_reason;
    out << YAML::Key << "ages" << YAML::Value << YAML::BeginSeq;
    for (const StreamAge& a : e.ages) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "topic" << YAML::Value
          << a.topic << YAML::Key << "p50" << YAML::Value << a.p50 << YAML::Key
          << "p99" << YAML::Value << a.p99 << YAML::Key << "max" << YAML::Value
          << a.max << YAML::EndMap;
    }
    out << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "skipped" << YAML::Value << YAML::BeginSeq;
  for (const SkippedBag& s : skipped_) {
    out << YAML::BeginMap << YAML::Key << "bag" << YAML::Value << s.bag
        << YAML::Key << "reason" << YAML::Value << s.reason << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  {
    const std::string meta = partial_ + "/" + kMetaFile;
    std::ofstream file(meta);
    file << out.c_str() << "\n";
    if (!file.flush()) {
      throw std::runtime_error("cannot write '" + meta + "' (disk full?)");
    }
  }
  const std::string final_dir = cache_dir_ + "/" + key_;
  std::error_code error;
  if (fs::exists(final_dir / fs::path(kMetaFile))) {
    // Another process committed the same key (same content) meanwhile;
    // it may be mapping it: keep that one.
    files_.reset();
    fs::remove_all(partial_, error);
    return final_dir;
  }
  fs::remove_all(final_dir, error);  // a commit without meta: not a cache
  fs::rename(partial_, final_dir, error);
  if (error && fs::exists(final_dir / fs::path(kMetaFile))) {
    files_.reset();
    fs::remove_all(partial_, error);
    return final_dir;
  }
  if (error) {
    throw std::runtime_error("cannot commit cache '" + final_dir +
                             "': " + error.message());
  }
  files_.reset();
  return final_dir;
}

std::optional<CachedDataset> LoadDatasetCache(const std::string& cache_dir,
                                              const std::string& key) {
  const std::string dir = cache_dir + "/" + key;
  const std::string meta_path = dir + "/" + kMetaFile;
  if (!fs::exists(meta_path)) return std::nullopt;
  try {
    const YAML::Node meta = YAML::LoadFile(meta_path);
    if (meta["format"].as<int>() != kFormatVersion) return std::nullopt;
    ObservationSpec spec;
    for (const YAML::Node& entry : meta["vector_keys"]) {
      spec.vector_keys.emplace_back(entry[0].as<std::string>(),
                                    entry[1].as<int64_t>());
    }
    spec.image_key = meta["image"][0].as<std::string>();
    spec.image_height = meta["image"][1].as<int64_t>();
    spec.image_width = meta["image"][2].as<int64_t>();
    const auto action_names =
        meta["action_names"].as<std::vector<std::string>>();
    const int64_t steps = meta["steps"].as<int64_t>();
    const bool has_rewards = meta["has_rewards"].as<bool>();

    std::vector<EpisodeRecord> records;
    std::vector<EpisodeInfo> infos;
    for (const YAML::Node& e : meta["episodes"]) {
      EpisodeRecord r;
      r.id = e["id"].as<std::string>();
      r.bag = e["bag"].as<std::string>();
      r.source = e["source"].as<std::string>();
      r.task = e["task"].as<std::string>();
      if (e["robot"]) r.robot = e["robot"].as<std::string>();
      r.label = e["label"].as<std::string>() ==
                        EpisodeLabelName(EpisodeLabel::kDemonstration)
                    ? EpisodeLabel::kDemonstration
                    : EpisodeLabel::kUnlabeled;
      r.outcome = e["outcome"].as<int>();
      r.complete = e["complete"].as<bool>();
      r.begin = e["begin"].as<int64_t>();
      r.length = e["length"].as<int64_t>();
      r.dropped_steps = e["dropped_steps"].as<int64_t>();
      r.drop_reason = e["drop_reason"].as<std::string>();
      for (const YAML::Node& a : e["ages"]) {
        r.ages.push_back({a["topic"].as<std::string>(), a["p50"].as<double>(),
                          a["p99"].as<double>(), a["max"].as<double>()});
      }
      infos.push_back(EpisodeInfo{r.id, r.label, r.begin, r.length});
      records.push_back(std::move(r));
    }
    std::vector<SkippedBag> skipped;
    for (const YAML::Node& s : meta["skipped"]) {
      skipped.push_back(
          {s["bag"].as<std::string>(), s["reason"].as<std::string>()});
    }
    const int64_t state_size = spec.state_size();
    const int64_t action_size = static_cast<int64_t>(action_names.size());
    at::Tensor state =
        MapTensor(dir + "/" + kStateFile, {steps, state_size}, at::kFloat);
    at::Tensor actions =
        MapTensor(dir + "/" + kActionsFile, {steps, action_size}, at::kFloat);
    at::Tensor rewards, image;
    if (has_rewards)
      rewards = MapTensor(dir + "/" + kRewardsFile, {steps}, at::kFloat);
    if (spec.has_image()) {
      image =
          MapTensor(dir + "/" + kImageFile,
                    {steps, spec.image_height, spec.image_width, 3}, at::kByte);
    }
    at::Tensor stamps = MapTensor(dir + "/" + kStampsFile, {steps}, at::kLong);
    Dataset dataset(spec, action_names, std::move(infos), state, image, actions,
                    rewards);
    return CachedDataset{std::move(dataset),
                         std::move(records),
                         std::move(skipped),
                         stamps,
                         dir,
                         ""};
  } catch (const YAML::Exception& error) {
    throw std::runtime_error("corrupt dataset cache '" + meta_path +
                             "': " + error.what() + " (delete the folder)");
  }
}

}  // namespace oril_learning
