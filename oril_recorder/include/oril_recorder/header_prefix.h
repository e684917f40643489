// Reads std_msgs/Header fields straight from a serialized message of any
// type, so the generic recorder can check header.seq and use header.stamp
// without knowing the type. ROS-free.
#ifndef ORIL_RECORDER_HEADER_PREFIX_H_
#define ORIL_RECORDER_HEADER_PREFIX_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace oril_recorder {

// The leading fields of a serialized std_msgs/Header.
struct HeaderPrefix {
  uint32_t seq = 0;
  // header.stamp [ns].
  int64_t stamp_ns = 0;
};

// True when the first field of a full message definition (as in the
// connection header's "message_definition") is a std_msgs/Header, i.e. the
// serialized message starts with seq, stamp. Comments and constants before
// it are skipped.
bool DefinitionStartsWithHeader(const std::string& definition);

// seq and stamp from the first 12 bytes (little endian); nullopt when the
// buffer is shorter.
std::optional<HeaderPrefix> ParseHeaderPrefix(const uint8_t* data, size_t size);

// header.stamp of the first transform of a serialized tf2_msgs/TFMessage
// (uint32 count, then TransformStamped with its Header first): tf has no
// header of its own, and its receive time can lag a step behind the stamp,
// which would file a step's transforms into the previous episode. nullopt
// for an empty or short message.
std::optional<int64_t> ParseTfMessageStamp(const uint8_t* data, size_t size);

// child_frame_id of every transform of a serialized tf2_msgs/TFMessage, in
// order (a multi-robot recorder files tf by its frames' robot prefix).
// nullopt for a truncated or malformed message.
std::optional<std::vector<std::string>> ParseTfChildFrames(const uint8_t* data,
                                                           size_t size);

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_HEADER_PREFIX_H_
