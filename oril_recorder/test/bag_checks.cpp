#include "bag_checks.h"

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

namespace oril_recorder {

int RunCommand(const std::string& command, std::string* out) {
  out->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer;
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    out->append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::map<std::string, int> CountByTopic(const std::string& bag_path) {
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<std::string, int> counts;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    ++counts[m.getTopic()];
  }
  return counts;
}

namespace {

// True if the message definition's first field is a std_msgs/Header.
bool StartsWithHeader(const std::string& definition) {
  std::istringstream lines(definition);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    return line.compare(first, 7, "Header ") == 0 ||
           line.compare(first, 17, "std_msgs/Header ") == 0;
  }
  return false;
}

}  // namespace

std::map<std::string, TopicStamps> StampsByTopic(const std::string& bag_path,
                                                 int64_t start_ns,
                                                 int64_t end_ns) {
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<std::string, TopicStamps> result;
  std::map<std::string, std::set<int64_t>> stamps;
  std::vector<uint8_t> buffer;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    TopicStamps& topic = result[m.getTopic()];
    ++topic.messages;
    if (!StartsWithHeader(m.getMessageDefinition()) || m.size() < 12) {
      ++topic.distinct_inside;
      continue;
    }
    buffer.resize(m.size());
    ros::serialization::OStream stream(buffer.data(), buffer.size());
    m.write(stream);
    // Serialised Header: uint32 seq, uint32 sec, uint32 nsec.
    uint32_t sec = 0;
    uint32_t nsec = 0;
    std::memcpy(&sec, buffer.data() + 4, 4);
    std::memcpy(&nsec, buffer.data() + 8, 4);
    const int64_t stamp = static_cast<int64_t>(sec) * 1000000000 + nsec;
    if (stamp < start_ns || stamp >= end_ns) {
      ++topic.outside;
    } else if (stamps[m.getTopic()].insert(stamp).second) {
      ++topic.distinct_inside;
    }
  }
  return result;
}

bool RosbagCheckPasses(const std::string& bag_path, std::string* out) {
  const int rc = RunCommand("/usr/bin/rosbag check '" + bag_path + "'", out);
  return rc == 0 &&
         out->find("does not need any migrations") != std::string::npos;
}

int PythonRosbagCount(const std::string& bag_path) {
  std::string out;
  const int rc = RunCommand(
      "/usr/bin/python3 -c \"import rosbag, sys; "
      "b = rosbag.Bag(sys.argv[1]); print(b.get_message_count()); "
      "print(sum(1 for _ in b.read_messages()))\" '" +
          bag_path + "'",
      &out);
  if (rc != 0) return -1;
  int header_count = -1;
  int read_count = -2;
  if (std::sscanf(out.c_str(), "%d %d", &header_count, &read_count) != 2 ||
      header_count != read_count) {
    return -1;
  }
  return read_count;
}

bool WaitForFile(const std::string& path, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace oril_recorder
