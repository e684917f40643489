// What a folder of episode bags holds: episodes per source and outcome,
// lengths, topic rates, incomplete episodes. ROS-free: works on summaries.
#ifndef ORIL_RECORDER_DATASET_REPORT_H_
#define ORIL_RECORDER_DATASET_REPORT_H_

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "oril_recorder/episode_summary.h"

namespace oril_recorder {

// min / mean / max of a quantity over episodes.
struct Spread {
  double min = 0.0;
  double mean = 0.0;
  double max = 0.0;
  int n = 0;
  void Add(double value);
};

struct DatasetReport {
  int episodes = 0;
  int complete = 0;
  // (source, outcome name) -> episodes.
  std::map<std::pair<std::string, std::string>, int> by_source_outcome;
  // robot id -> (episodes, complete); only summaries naming a robot.
  std::map<std::string, std::pair<int, int>> by_robot;
  Spread duration_s;  // [s], episodes with an END only
  Spread messages;
  // topic -> rate over episodes [Hz].
  std::map<std::string, Spread> topic_rate_hz;
  uint64_t dropped = 0;
  uint64_t seq_missing = 0;
  // id -> status and problems, for every episode that is not complete.
  std::vector<std::pair<std::string, std::string>> incomplete;
  // Leftover .bag.active files (a recorder died; not yet recovered).
  std::vector<std::string> active_files;
};

DatasetReport BuildReport(const std::vector<EpisodeSummary>& episodes,
                          const std::vector<std::string>& active_files);

// Plain text for the terminal.
std::string FormatReport(const DatasetReport& report, const std::string& dir);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_DATASET_REPORT_H_
