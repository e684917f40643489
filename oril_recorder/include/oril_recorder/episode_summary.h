// The per-episode summary written next to each bag (<dir>/<id>.yaml) and
// logged: topics, counts, stamps, gaps and drops, source, outcome, and
// whether the bag holds the whole episode. ROS-free (yaml-cpp).
#ifndef ORIL_RECORDER_EPISODE_SUMMARY_H_
#define ORIL_RECORDER_EPISODE_SUMMARY_H_

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "oril_recorder/topic_stats.h"

namespace oril_recorder {

// Outcome values, as in oril_msgs/EpisodeEvent.
constexpr int kOutcomeUnknown = -1;
constexpr int kOutcomeFailure = 0;
constexpr int kOutcomeSuccess = 1;

// "unknown", "failure", "success"; "invalid(<n>)" otherwise.
std::string OutcomeName(int outcome);
// Inverse of OutcomeName; throws std::invalid_argument naming `name`.
int OutcomeFromName(const std::string& name);

// Where an episode's recording stands.
enum class EpisodeStatus {
  kRecording,   // bag open; a crash leaves the summary saying so
  kComplete,    // START..END recorded, bag closed cleanly
  kIncomplete,  // closed before END, write error, interrupted
  kRecovered,   // rebuilt from a leftover .bag.active: incomplete
};
std::string StatusName(EpisodeStatus status);
EpisodeStatus StatusFromName(const std::string& name);

// Thrown when a summary file cannot be read or written.
class SummaryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EpisodeSummary {
  std::string episode_id;
  std::string task;
  std::string source;
  // Robot id (its namespace, e.g. "robot_1") in a multi-robot recording;
  // empty for a single robot.
  std::string robot;
  int outcome = kOutcomeUnknown;
  EpisodeStatus status = EpisodeStatus::kRecording;
  // Why the episode is not complete (empty when complete).
  std::vector<std::string> problems;
  // What is odd about a complete episode (e.g. later messages written into
  // it because its END arrived late); they do not make it incomplete.
  std::vector<std::string> warnings;
  // START and END stamps [ns]; end_ns 0 when no END was recorded.
  int64_t start_ns = 0;
  int64_t end_ns = 0;
  // Bag file name, relative to the summary.
  std::string bag;
  std::string compression = "none";
  // Chunk size threshold [bytes].
  uint64_t chunk_size = 0;
  std::map<std::string, TopicStats> topics;

  bool complete() const { return status == EpisodeStatus::kComplete; }
  uint64_t TotalMessages() const;
  uint64_t TotalDropped() const;     // queue overflow + write failures
  uint64_t TotalSeqMissing() const;  // header.seq gaps
  // END - START [s]; 0 without END.
  double DurationS() const;
};

// YAML text of a summary (stable key order, times in seconds).
std::string SummaryToYaml(const EpisodeSummary& summary);
// Parses SummaryToYaml's output; throws SummaryError naming `origin`.
EpisodeSummary SummaryFromYaml(const std::string& text,
                               const std::string& origin);

// Writes atomically (temporary file + rename), so a crash never leaves a
// half-written summary. Throws SummaryError naming the path.
void WriteSummaryFile(const EpisodeSummary& summary, const std::string& path);
EpisodeSummary ReadSummaryFile(const std::string& path);

// One-paragraph human-readable summary for the log.
std::string FormatSummary(const EpisodeSummary& summary);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_EPISODE_SUMMARY_H_
