// The operator's episode bookkeeping for real robots, which have no
// episode runner: start and end episodes with a source and an outcome.
// ROS-free; the node turns accepted requests into EpisodeEvents.
#ifndef ORIL_RECORDER_EPISODE_OPERATOR_H_
#define ORIL_RECORDER_EPISODE_OPERATOR_H_

#include <string>

#include "oril_recorder/episode_cutter.h"

namespace oril_recorder {

// Outcome of a request: `ok` and the event to publish, or why it was
// refused.
struct OperatorResult {
  bool ok = false;
  std::string message;
  EpisodeEventInfo event;
};

class EpisodeOperator {
 public:
  // Ids made up by the operator are "<id_prefix>_<n>"; n starts at
  // `first_number` (pass one past the largest already on disk).
  EpisodeOperator(std::string id_prefix, std::string default_task,
                  std::string default_source, int first_number);

  OperatorResult Start(const std::string& id, const std::string& task,
                       const std::string& source, int64_t stamp_ns);
  OperatorResult End(int outcome, const std::string& source, int64_t stamp_ns);
  // Id of the running episode; empty if none.
  const std::string& running() const { return running_.episode_id; }

 private:
  std::string id_prefix_;
  std::string default_task_;
  std::string default_source_;
  int next_number_;
  bool has_running_ = false;
  EpisodeEventInfo running_;
};

// One past the largest n of "<prefix>_<n>.bag" in `dir` (0 if none).
int NextEpisodeNumber(const std::string& dir, const std::string& prefix);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_OPERATOR_H_
