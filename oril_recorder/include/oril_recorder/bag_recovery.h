// Recovery of a bag left ".active" by a recorder that died (SIGKILL, power
// cut): what `rosbag reindex` does, in C++. rosbag_storage cannot open an
// unindexed bag (BagUnindexedException) and has no reindex, so this reads
// the bag format 2.0 records directly: every closed chunk (uncompressed or
// lz4) is intact on disk; of the chunk that was open, the complete message
// records are kept when it is uncompressed, and it is lost when it is lz4.
// The messages are written into a fresh, indexed bag through rosbag's C++
// API. No roscpp.
#ifndef ORIL_RECORDER_BAG_RECOVERY_H_
#define ORIL_RECORDER_BAG_RECOVERY_H_

#include <cstdint>
#include <stdexcept>
#include <string>

#include "oril_recorder/episode_summary.h"

namespace oril_recorder {

class RecoveryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecoveryReport {
  std::string active_path;
  std::string bag_path;
  uint64_t messages = 0;
  // Chunks whose every message was recovered.
  uint64_t chunks_intact = 0;
  // Bytes at the end of the file that could not be used [bytes]: the open
  // chunk's unreadable tail; bounded by the chunk size (+ one message).
  uint64_t bytes_lost = 0;
  // Summary of the recovered episode (status recovered).
  EpisodeSummary summary;
};

// Rebuilds `active_path` (<dir>/<id>.bag.active) as <dir>/<id>.bag, writes
// the summary <dir>/<id>.yaml (keeping task/source from the provisional
// summary or the bag's START/END events, status recovered, problems saying
// what was lost), then removes the .active file. Throws RecoveryError
// naming the file when it is not a bag or <id>.bag already exists.
RecoveryReport RecoverActiveBag(const std::string& active_path,
                                const std::string& episode_topic);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_BAG_RECOVERY_H_
