// An evaluation report: per-episode return, success, length, source and
// seed; mean +/- std over the run; the files <report_dir>/episodes.csv and
// summary.json. The simulator's episode runner writes it with ground-truth
// returns, the episode operator on a real arm with the operator's outcomes
// and no return. ROS-free.
#ifndef ORIL_EPISODES_EVALUATION_REPORT_H_
#define ORIL_EPISODES_EVALUATION_REPORT_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace oril_episodes {

// One finished episode.
struct EpisodeResult {
  int index = 0;  // order in the run, from 0
  std::string episode_id;
  std::string task;
  std::string source;
  std::uint32_t seed = 0;
  int length = 0;  // [control steps] observations with a task_status
  // Sum of task_status rewards over the steps; NaN when unknown (a real
  // arm has no ground-truth reward): "nan" in the CSV, null in the JSON.
  double episode_return = 0.0;
  bool success = false;  // the END event's outcome
};

// Statistics over a set of episodes. Standard deviations are the sample
// standard deviation (n - 1 in the denominator; 0 for a single episode).
struct ReportStatistics {
  int episodes = 0;
  int successes = 0;
  double return_mean = 0.0, return_std = 0.0;  // [sum of rewards]
  double return_min = 0.0, return_max = 0.0;
  double success_rate = 0.0;  // [0, 1]
  double length_mean = 0.0;   // [control steps]
};

// What the run was, for the summary's header.
struct ReportInfo {
  std::string label;  // e.g. the evaluated source, "policy/oril"
  std::string task;
  std::int64_t base_seed = 0;
  int episode_length = 0;  // [control steps] requested; 0 = the bridge's
};

ReportStatistics Summarize(const std::vector<EpisodeResult>& results);
// Summarize per source, keyed by source.
std::map<std::string, ReportStatistics> SummarizeBySource(
    const std::vector<EpisodeResult>& results);

// Ground-truth rewards of lockstep steps keyed by stamp. A step published
// again (same stamp, same state) counts once.
class RewardTally {
 public:
  // `stamp` [ns] of the step's task_status; `reward` its reward.
  void Add(std::int64_t stamp, double reward);
  // Number of distinct steps stamped in [begin, end) [ns].
  int CountIn(std::int64_t begin, std::int64_t end) const;
  // Sum of the rewards and number of steps stamped in [begin, end) [ns];
  // forgets every step stamped before `end`.
  std::pair<double, int> Take(std::int64_t begin, std::int64_t end);

 private:
  std::map<std::int64_t, double> rewards_;
};

// "index,episode_id,task,source,seed,length,return,success" and one row per
// episode (success as 0/1).
std::string EpisodesCsv(const std::vector<EpisodeResult>& results);
// JSON object: the info, the statistics, and "by_source" statistics.
std::string SummaryJson(const ReportInfo& info,
                        const std::vector<EpisodeResult>& results);
// "<label> on <task>: N episodes, return mean +/- std (min .. max), success
// k/N (rate), mean length L steps".
std::string SummaryLine(const ReportInfo& info, const ReportStatistics& stats);

// Writes <dir>/episodes.csv, then <dir>/summary.json (each to a temporary
// file renamed into place, so summary.json exists only for a whole report).
// Creates `dir`. Throws std::runtime_error naming the file on failure.
void WriteReport(const std::string& dir, const ReportInfo& info,
                 const std::vector<EpisodeResult>& results);

}  // namespace oril_episodes

#endif  // ORIL_EPISODES_EVALUATION_REPORT_H_
