#include "bag_checks.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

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
