// EpisodeSink on rosbag_storage: one bag per episode, written as
// <dir>/<id>.bag.active and renamed to <dir>/<id>.bag when closed, with
// the summary <dir>/<id>.yaml beside it. No roscpp.
#ifndef ORIL_RECORDER_BAG_SINK_H_
#define ORIL_RECORDER_BAG_SINK_H_

#include <rosbag/bag.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "oril_recorder/episode_cutter.h"

namespace oril_recorder {

struct BagSinkOptions {
  std::string dir;
  bool lz4 = false;
  // rosbag chunk threshold [bytes]; a SIGKILL loses at most one chunk.
  uint32_t chunk_size = 768 * 1024;
};

// Payloads handed to the sink must be oril_recorder::RawMessage.
class BagSink : public EpisodeSink {
 public:
  explicit BagSink(const BagSinkOptions& options);
  ~BagSink() override;

  void Open(const EpisodeSummary& summary) override;
  void Write(const std::string& episode_id, const QueuedMessage& message,
             int64_t time_ns) override;
  void Close(const EpisodeSummary& summary) override;

 private:
  BagSinkOptions options_;
  std::map<std::string, std::unique_ptr<rosbag::Bag>> bags_;
};

// Throws std::runtime_error naming `dir` unless it exists (it is created if
// missing) and a file can be created in it.
void CheckWritableDirectory(const std::string& dir);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_BAG_SINK_H_
