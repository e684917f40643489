#include "oril_recorder/bag_sink.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "oril_recorder/episode_files.h"
#include "oril_recorder/raw_message.h"

namespace oril_recorder {

void CheckWritableDirectory(const std::string& dir) {
  if (dir.empty()) throw std::runtime_error("recording directory is empty");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (!std::filesystem::is_directory(dir)) {
    throw std::runtime_error(
        "recording directory '" + dir +
        "' does not exist and cannot be created: " + error.message());
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    throw std::runtime_error("recording directory '" + dir +
                             "' is not writable: " + std::strerror(errno));
  }
}

BagSink::BagSink(const BagSinkOptions& options) : options_(options) {}

BagSink::~BagSink() {
  for (auto& [id, bag] : bags_) {
    try {
      bag->close();
    } catch (const std::exception&) {
      // Destructors must not throw; the bag stays .active for recovery.
      bag.release();
    }
  }
}

void BagSink::Open(const EpisodeSummary& summary) {
  const std::string& id = summary.episode_id;
  const std::string final_path = EpisodeBagPath(options_.dir, id);
  const std::string active_path = ActiveBagPath(options_.dir, id);
  if (std::filesystem::exists(final_path) ||
      std::filesystem::exists(active_path)) {
    throw std::runtime_error("'" + final_path +
                             "' (or its .active) already exists; "
                             "not overwriting an earlier episode");
  }
  auto bag = std::make_unique<rosbag::Bag>();
  try {
    bag->open(active_path, rosbag::bagmode::Write);
    bag->setCompression(options_.lz4 ? rosbag::compression::LZ4
                                     : rosbag::compression::Uncompressed);
    bag->setChunkThreshold(options_.chunk_size);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot open '" + active_path + "': " + e.what());
  }
  WriteSummaryFile(summary, EpisodeSummaryPath(options_.dir, id));
  bags_[id] = std::move(bag);
}

void BagSink::Write(const std::string& episode_id, const QueuedMessage& message,
                    int64_t time_ns) {
  const auto it = bags_.find(episode_id);
  if (it == bags_.end()) {
    throw std::runtime_error("episode '" + episode_id + "' has no open bag");
  }
  const auto* raw = static_cast<const RawMessage*>(message.payload.get());
  ros::Time time;
  time.fromNSec(static_cast<uint64_t>(time_ns > 0 ? time_ns : 1));
  try {
    it->second->write(message.info.topic, time, *raw, raw->connection_header);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("writing '" + it->second->getFileName() +
                             "': " + e.what());
  }
}

void BagSink::Close(const EpisodeSummary& summary) {
  const std::string& id = summary.episode_id;
  const auto it = bags_.find(id);
  if (it == bags_.end()) {
    throw std::runtime_error("episode '" + id + "' has no open bag");
  }
  std::unique_ptr<rosbag::Bag> bag = std::move(it->second);
  bags_.erase(it);
  const std::string active_path = ActiveBagPath(options_.dir, id);
  const std::string final_path = EpisodeBagPath(options_.dir, id);
  std::string error;
  try {
    bag->close();
  } catch (const rosbag::BagException& e) {
    error = "closing '" + active_path + "' failed (" + e.what() +
            "); it stays .active and is recovered at the next start";
    // rosbag::Bag's destructor would retry the failing write and throw
    // again; the object is abandoned instead (only after a write error).
    bag.release();
  }
  if (error.empty() &&
      std::rename(active_path.c_str(), final_path.c_str()) != 0) {
    error = "cannot rename '" + active_path + "' to '" + final_path +
            "': " + std::strerror(errno);
  }
  EpisodeSummary final_summary = summary;
  if (!error.empty()) {
    final_summary.status = EpisodeStatus::kIncomplete;
    final_summary.problems.push_back(error);
  }
  WriteSummaryFile(final_summary, EpisodeSummaryPath(options_.dir, id));
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace oril_recorder
