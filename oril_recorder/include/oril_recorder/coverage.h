// Does each recorded topic cover its episode? A bag can hold every message
// the recorder received and still miss the beginning of a topic (published
// before the recorder's subscription connected) or a stretch of it (a
// stalled driver). Such an episode must not pass for complete: training on
// it trains on what is there. ROS-free.
//
// Only stamped messages count (header.stamp, or the transforms' stamp of
// /tf): a message placed by its receive time (/clock) tells nothing about
// when its stream sent it.
//
// For every topic with a rate (configured, or learned as the median interval
// of its messages in the episode; topics with fewer than 3 messages and no
// configured rate have none), with period p and tolerance p/2:
//   - its first message lies within p + p/2 of START,
//   - its last within p + p/2 of END,
//   - no interval between consecutive messages exceeds 3 p + p/2.
#ifndef ORIL_RECORDER_COVERAGE_H_
#define ORIL_RECORDER_COVERAGE_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace oril_recorder {

// Message times [ns] of each checked topic of one episode, in any order.
using TopicTimes = std::map<std::string, std::vector<int64_t>>;

// One problem per topic that does not cover [start_ns, end_ns], e.g.
// "/joint_states starts 0.20 s after START: ~4 messages missing".
// `rates_hz`: configured rates by topic (others are learned).
std::vector<std::string> CoverageProblems(
    const TopicTimes& times, int64_t start_ns, int64_t end_ns,
    const std::map<std::string, double>& rates_hz);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_COVERAGE_H_
