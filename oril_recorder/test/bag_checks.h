// Checks on finished episode bags shared by the rostests: counts through
// the C++ API, and the stock tools (`rosbag check`, Python rosbag).
#ifndef ORIL_RECORDER_TEST_BAG_CHECKS_H_
#define ORIL_RECORDER_TEST_BAG_CHECKS_H_

#include <cstdint>
#include <map>
#include <string>

namespace oril_recorder {

// Runs `command` through the shell; returns its exit code, output in `out`.
int RunCommand(const std::string& command, std::string* out);

// Messages per topic, read with rosbag::View.
std::map<std::string, int> CountByTopic(const std::string& bag_path);

// Per topic: messages, distinct header stamps inside [start_ns, end_ns)
// (a re-sent message has the stamp of the one it repeats), and messages
// stamped outside it. Topics without a Header count each message inside.
struct TopicStamps {
  int messages = 0;
  int distinct_inside = 0;
  int outside = 0;
};
std::map<std::string, TopicStamps> StampsByTopic(const std::string& bag_path,
                                                 int64_t start_ns,
                                                 int64_t end_ns);

// `rosbag check` exits 0 and reports no migration or error.
bool RosbagCheckPasses(const std::string& bag_path, std::string* out);

// Message count as Python's rosbag module reads it; -1 on failure.
int PythonRosbagCount(const std::string& bag_path);

// Waits until `path` exists (true) or `timeout_s` [s] passes (false).
bool WaitForFile(const std::string& path, double timeout_s);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_TEST_BAG_CHECKS_H_
