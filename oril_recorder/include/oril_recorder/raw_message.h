// A serialized message of any type with the type facts rosbag needs to
// write it (datatype, md5sum, definition), as topic_tools::ShapeShifter
// carries them, but shared by all messages of one connection. Lets
// rosbag_storage write messages whose type is only known at run time,
// without roscpp.
#ifndef ORIL_RECORDER_RAW_MESSAGE_H_
#define ORIL_RECORDER_RAW_MESSAGE_H_

#include <ros/message_traits.h>
#include <ros/serialization.h>

#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "oril_recorder/header_prefix.h"

namespace oril_recorder {

// The type facts rosbag writes with a connection, made once per connection
// and shared by its messages: copying the definition and scanning it for a
// Header on every message cost more than copying the message itself.
struct MessageType {
  std::string datatype;
  std::string md5sum;
  std::string definition;
  // The body starts with a std_msgs/Header (seq, stamp).
  bool starts_with_header = false;
};

inline std::shared_ptr<const MessageType> MakeMessageType(
    std::string datatype, std::string md5sum, std::string definition) {
  auto type = std::make_shared<MessageType>();
  type->starts_with_header = DefinitionStartsWithHeader(definition);
  type->datatype = std::move(datatype);
  type->md5sum = std::move(md5sum);
  type->definition = std::move(definition);
  return type;
}

struct RawMessage {
  // Must be set before the message is written (the traits below read it).
  std::shared_ptr<const MessageType> type;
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
    return m.type->md5sum.c_str();
  }
  static const char* value() { return "*"; }
};

template <>
struct DataType<oril_recorder::RawMessage> {
  static const char* value(const oril_recorder::RawMessage& m) {
    return m.type->datatype.c_str();
  }
  static const char* value() { return "*"; }
};

template <>
struct Definition<oril_recorder::RawMessage> {
  static const char* value(const oril_recorder::RawMessage& m) {
    return m.type->definition.c_str();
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
