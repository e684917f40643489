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
    // Constants (`uint8 START=0`) are not serialized: the first field may
    // come after them.
    if (line.substr(0, line.find('#')).find('=') != std::string::npos) {
      continue;
    }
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

std::optional<std::vector<std::string>> ParseTfChildFrames(const uint8_t* data,
                                                           size_t size) {
  // TransformStamped: Header (seq, stamp, string frame_id), string
  // child_frame_id, Transform (7 float64); strings are uint32 length + bytes.
  constexpr size_t kU32 = 4;
  constexpr size_t kTransformBytes = 7 * 8;
  if (data == nullptr || size < kU32) return std::nullopt;
  size_t at = 0;
  const auto read_u32 = [&](uint32_t* value) {
    if (size - at < kU32) return false;
    *value = ReadU32(data + at);
    at += kU32;
    return true;
  };
  const auto skip = [&](size_t bytes) {
    if (size - at < bytes) return false;
    at += bytes;
    return true;
  };
  uint32_t count = 0;
  if (!read_u32(&count)) return std::nullopt;
  std::vector<std::string> frames;
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t length = 0;
    if (!skip(kHeaderPrefixBytes) || !read_u32(&length) || !skip(length) ||
        !read_u32(&length) || size - at < length) {
      return std::nullopt;
    }
    frames.emplace_back(reinterpret_cast<const char*>(data + at), length);
    at += length;
    if (!skip(kTransformBytes)) return std::nullopt;
  }
  return frames;
}

}  // namespace oril_recorder
