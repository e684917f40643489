// The kinova-ros driver's motion services, for roscpp without kinova_msgs
// (not in Debian): in/stop (kinova_msgs/Stop: the driver ignores motion
// until in/start), in/start (Start) and in/home_arm (HomeArm: moves to the
// home pose, returns when there). Each has an empty request and one string
// in its response; the md5sums are genmsg's of kinova-ros's .srv files, so a
// real driver serves and calls them as its own. Header-only: the bridge and the
// episode operator call them and the tests' stand-in driver serves them.
#ifndef ORIL_MSGS_KINOVA_SERVICES_H_
#define ORIL_MSGS_KINOVA_SERVICES_H_

#include <ros/serialization.h>
#include <ros/service_traits.h>

#include <string>

namespace oril_msgs {
namespace kinova {

template <typename Tag>
struct TriggerRequest {};
template <typename Tag>
struct TriggerResponse {
  std::string result;  // stop_result, start_result, homearm_result
};
template <typename Tag>
struct TriggerService {
  using Request = TriggerRequest<Tag>;
  using Response = TriggerResponse<Tag>;
  Request request;
  Response response;
};

struct StopTag {
  static const char* Type() { return "kinova_msgs/Stop"; }
  static const char* Md5() { return "585dc4164508d473dff8f8b67a05d2ad"; }
  static const char* ResponseDefinition() { return "string stop_result\n"; }
};
struct StartTag {
  static const char* Type() { return "kinova_msgs/Start"; }
  static const char* Md5() { return "e762e31d813526eaaa6a12e8354174fc"; }
  static const char* ResponseDefinition() { return "string start_result\n"; }
};
struct HomeArmTag {
  static const char* Type() { return "kinova_msgs/HomeArm"; }
  static const char* Md5() { return "46e470f2c1a7177398c57a43eafe8d67"; }
  static const char* ResponseDefinition() { return "string homearm_result\n"; }
};

using Stop = TriggerService<StopTag>;
using Start = TriggerService<StartTag>;
using HomeArm = TriggerService<HomeArmTag>;

}  // namespace kinova
}  // namespace oril_msgs

namespace ros {
namespace message_traits {

template <typename Tag>
struct MD5Sum<oril_msgs::kinova::TriggerRequest<Tag>> {
  static const char* value() { return "d41d8cd98f00b204e9800998ecf8427e"; }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct DataType<oril_msgs::kinova::TriggerRequest<Tag>> {
  static const char* value() {
    static const std::string name = std::string(Tag::Type()) + "Request";
    return name.c_str();
  }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct Definition<oril_msgs::kinova::TriggerRequest<Tag>> {
  static const char* value() { return ""; }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct MD5Sum<oril_msgs::kinova::TriggerResponse<Tag>> {
  // Of the response alone; services are matched by the service md5sum.
  static const char* value() { return Tag::Md5(); }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct DataType<oril_msgs::kinova::TriggerResponse<Tag>> {
  static const char* value() {
    static const std::string name = std::string(Tag::Type()) + "Response";
    return name.c_str();
  }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct Definition<oril_msgs::kinova::TriggerResponse<Tag>> {
  static const char* value() { return Tag::ResponseDefinition(); }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};

}  // namespace message_traits

namespace serialization {

template <typename Tag>
struct Serializer<oril_msgs::kinova::TriggerRequest<Tag>> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream&, T) {}
  ROS_DECLARE_ALLINONE_SERIALIZER
};
template <typename Tag>
struct Serializer<oril_msgs::kinova::TriggerResponse<Tag>> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.result);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization

namespace service_traits {

// The service, its request and its response all carry the service's
// md5sum and type (as gencpp writes them).
template <typename Tag>
struct MD5Sum<oril_msgs::kinova::TriggerService<Tag>> {
  static const char* value() { return Tag::Md5(); }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct DataType<oril_msgs::kinova::TriggerService<Tag>> {
  static const char* value() { return Tag::Type(); }
  template <typename M>
  static const char* value(const M&) {
    return value();
  }
};
template <typename Tag>
struct MD5Sum<oril_msgs::kinova::TriggerRequest<Tag>>
    : MD5Sum<oril_msgs::kinova::TriggerService<Tag>> {};
template <typename Tag>
struct DataType<oril_msgs::kinova::TriggerRequest<Tag>>
    : DataType<oril_msgs::kinova::TriggerService<Tag>> {};
template <typename Tag>
struct MD5Sum<oril_msgs::kinova::TriggerResponse<Tag>>
    : MD5Sum<oril_msgs::kinova::TriggerService<Tag>> {};
template <typename Tag>
struct DataType<oril_msgs::kinova::TriggerResponse<Tag>>
    : DataType<oril_msgs::kinova::TriggerService<Tag>> {};

}  // namespace service_traits
}  // namespace ros

#endif  // ORIL_MSGS_KINOVA_SERVICES_H_
