// Checks on finished episode bags shared by the rostests: counts through
// the C++ API, and the stock tools (`rosbag check`, Python rosbag).
#ifndef ORIL_RECORDER_TEST_BAG_CHECKS_H_
#define ORIL_RECORDER_TEST_BAG_CHECKS_H_

#include <map>
#include <string>

namespace oril_recorder {

// Runs `command` through the shell; returns its exit code, output in `out`.
int RunCommand(const std::string& command, std::string* out);

// Messages per topic, read with rosbag::View.
std::map<std::string, int> CountByTopic(const std::string& bag_path);

// `rosbag check` exits 0 and reports no migration or error.
bool RosbagCheckPasses(const std::string& bag_path, std::string* out);

// Message count as Python's rosbag module reads it; -1 on failure.
int PythonRosbagCount(const std::string& bag_path);

// Waits until `path` exists (true) or `timeout_s` [s] passes (false).
bool WaitForFile(const std::string& path, double timeout_s);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_TEST_BAG_CHECKS_H_
