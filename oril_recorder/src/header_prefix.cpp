#include "oril_recorder/header_prefix.h"

#include <sstream>

namespace oril_recorder {
namespace {

constexpr size_t kHeaderPrefixBytes = 12;  // uint32 seq, uint32 sec, nsec
constexpr int64_t kNsPerSecond = 1000000000;

uint32_t ReadU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

bool DefinitionStartsWithHeader(const std::string& definition) {
  std::istringstream lines(definition);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t begin = line.find_first_not_of(" \t\r");
    if (begin == std::string::npos || line[begin] == '#') continue;
    std::istringstream words(line.substr(begin));
    std::string type, name;
    words >> type >> name;
    return (type == "Header" || type == "std_msgs/Header") && name == "header";
  }
  return false;
}

std::optional<HeaderPrefix> ParseHeaderPrefix(const uint8_t* data,
                                              size_t size) {
  if (data == nullptr || size < kHeaderPrefixBytes) return std::nullopt;
  HeaderPrefix prefix;
  prefix.seq = ReadU32(data);
  prefix.stamp_ns = static_cast<int64_t>(ReadU32(data + 4)) * kNsPerSecond +
                    static_cast<int64_t>(ReadU32(data + 8));
  return prefix;
}

std::optional<int64_t> ParseTfMessageStamp(const uint8_t* data, size_t size) {
  constexpr size_t kCountBytes = 4;  // uint32 length of `transforms`
  if (data == nullptr || size < kCountBytes || ReadU32(data) == 0) {
    return std::nullopt;
  }
  const auto prefix = ParseHeaderPrefix(data + kCountBytes, size - kCountBytes);
  if (!prefix) return std::nullopt;
  return prefix->stamp_ns;
}

}  // namespace oril_recorder
