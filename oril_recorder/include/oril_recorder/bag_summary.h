// The summary of an episode bag on disk: its YAML summary when present,
// checked against the bag; rebuilt from the bag alone otherwise (bags
// recorded by other tools). No roscpp.
#ifndef ORIL_RECORDER_BAG_SUMMARY_H_
#define ORIL_RECORDER_BAG_SUMMARY_H_

#include <string>

#include "oril_recorder/episode_summary.h"

namespace oril_recorder {

// Reads `bag_path` with rosbag::View: per-topic counts and stamps, task,
// source and outcome from the START/END events on `episode_topic`. Status
// complete iff both events are there. Throws std::runtime_error naming the
// file when it cannot be read.
EpisodeSummary SummarizeBag(const std::string& bag_path,
                            const std::string& episode_topic);

// The YAML summary next to the bag if there is one (a problem is added when
// its message count disagrees with the bag), else SummarizeBag.
EpisodeSummary LoadEpisode(const std::string& bag_path,
                           const std::string& episode_topic);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_BAG_SUMMARY_H_
