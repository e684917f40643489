// A serialized message of any type, with the type facts rosbag needs to
// write it (datatype, md5sum, definition) carried per instance, as
// topic_tools::ShapeShifter does. Lets rosbag_storage write messages whose
// type is only known at run time, without roscpp.
#ifndef ORIL_RECORDER_RAW_MESSAGE_H_
#define ORIL_RECORDER_RAW_MESSAGE_H_

#include <ros/message_traits.h>
#include <ros/serialization.h>

#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace oril_recorder {

struct RawMessage {
  std::string datatype;
  std::string md5sum;
  std::string definition;
  // Serialized message body (no length prefix).
  std::vector<uint8_t> data;
  // Connection header written with the bag's connection record
  // (callerid, latching, type, md5sum, message_definition, topic).
  boost::shared_ptr<std::map<std::string, std::string>> connection_header;
};

}  // namespace oril_recorder

namespace ros {
namespace message_traits {

template <>
struct IsMessage<oril_recorder::RawMessage> : TrueType {};

template <>
struct MD5Sum<oril_recorder::RawMessage> {
  static const char* value(const oril_recorder::RawMessage& m) {
    return m.md5sum.c_str();
  }
  static const char* value() { return "*"; }
};

template <>
struct DataType<oril_recorder::RawMessage> {
  static const char* value(const oril_recorder::RawMessage& m) {
    return m.datatype.c_str();
  }
  static const char* value() { return "*"; }
};

template <>
struct Definition<oril_recorder::RawMessage> {
  static const char* value(const oril_recorder::RawMessage& m) {
    return m.definition.c_str();
  }
};

}  // namespace message_traits

namespace serialization {

template <>
struct Serializer<oril_recorder::RawMessage> {
  template <typename Stream>
  inline static void write(Stream& stream, const oril_recorder::RawMessage& m) {
    if (!m.data.empty()) {
      std::memcpy(stream.advance(static_cast<uint32_t>(m.data.size())),
                  m.data.data(), m.data.size());
    }
  }
  inline static uint32_t serializedLength(const oril_recorder::RawMessage& m) {
    return static_cast<uint32_t>(m.data.size());
  }
};

}  // namespace serialization
}  // namespace ros

#endif  // ORIL_RECORDER_RAW_MESSAGE_H_
