// The kinova-ros driver's finger action, kinova_msgs/SetFingersPosition
// (<driver>/fingers_action/finger_positions), for actionlib without
// kinova_msgs (not in Debian). The action's goal, result and feedback each
// hold one kinova_msgs/FingerPosition (float32 finger1..finger3, in the
// driver's turns). The md5sums and definitions are genmsg's of kinova-ros's
// SetFingersPosition.action after genaction.py (comments dropped from the
// definitions; md5sums do not read them), so actionlib's client and server
// templates speak the driver's own types. Header-only: the Jaco bridge's
// client and the tests' stand-in driver use it.
#ifndef ORIL_MSGS_KINOVA_FINGER_ACTION_H_
#define ORIL_MSGS_KINOVA_FINGER_ACTION_H_

#include <actionlib_msgs/GoalID.h>
#include <actionlib_msgs/GoalStatus.h>
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>
#include <string>

namespace oril_msgs {
namespace kinova {

struct FingerPosition {
  float finger1 = 0.0f, finger2 = 0.0f, finger3 = 0.0f;  // [turns]
};

// Goal, result and feedback have the same single field; the tag keeps
// them distinct types, as genaction makes them.
template <typename Tag>
struct FingerPositionOnly {
  using Ptr = boost::shared_ptr<FingerPositionOnly>;
  using ConstPtr = boost::shared_ptr<const FingerPositionOnly>;
  FingerPosition fingers;
};
struct GoalTag {};
struct ResultTag {};
struct FeedbackTag {};
using SetFingersPositionGoal = FingerPositionOnly<GoalTag>;
using SetFingersPositionResult = FingerPositionOnly<ResultTag>;
using SetFingersPositionFeedback = FingerPositionOnly<FeedbackTag>;

struct SetFingersPositionActionGoal {
  using _goal_type = SetFingersPositionGoal;
  using Ptr = boost::shared_ptr<SetFingersPositionActionGoal>;
  using ConstPtr = boost::shared_ptr<const SetFingersPositionActionGoal>;
  std_msgs::Header header;
  actionlib_msgs::GoalID goal_id;
  SetFingersPositionGoal goal;
};
struct SetFingersPositionActionResult {
  using _result_type = SetFingersPositionResult;
  using Ptr = boost::shared_ptr<SetFingersPositionActionResult>;
  using ConstPtr = boost::shared_ptr<const SetFingersPositionActionResult>;
  std_msgs::Header header;
  actionlib_msgs::GoalStatus status;
  SetFingersPositionResult result;
};
struct SetFingersPositionActionFeedback {
  using _feedback_type = SetFingersPositionFeedback;
  using Ptr = boost::shared_ptr<SetFingersPositionActionFeedback>;
  using ConstPtr = boost::shared_ptr<const SetFingersPositionActionFeedback>;
  std_msgs::Header header;
  actionlib_msgs::GoalStatus status;
  SetFingersPositionFeedback feedback;
};
// The action specification actionlib's templates take.
struct SetFingersPositionAction {
  using _action_goal_type = SetFingersPositionActionGoal;
  using _action_result_type = SetFingersPositionActionResult;
  using _action_feedback_type = SetFingersPositionActionFeedback;
  SetFingersPositionActionGoal action_goal;
  SetFingersPositionActionResult action_result;
  SetFingersPositionActionFeedback action_feedback;
};

// The definitions in genmsg's full-text layout (a message's own fields,
// then each type it uses once, in order of first use), without comments
// and with constants written "NAME=value".
namespace definition {

inline std::string Section(const std::string& type, const std::string& body) {
  return "\n" + std::string(80, '=') + "\nMSG: " + type + "\n" + body;
}
inline std::string Finger() {
  return "float32 finger1\nfloat32 finger2\nfloat32 finger3\n";
}
inline std::string Header() {
  return "uint32 seq\ntime stamp\nstring frame_id\n";
}
inline std::string GoalId() { return "time stamp\nstring id\n"; }
inline std::string GoalStatus() {
  return "GoalID goal_id\nuint8 status\nuint8 PENDING=0\nuint8 ACTIVE=1\n"
         "uint8 PREEMPTED=2\nuint8 SUCCEEDED=3\nuint8 ABORTED=4\n"
         "uint8 REJECTED=5\nuint8 PREEMPTING=6\nuint8 RECALLING=7\n"
         "uint8 RECALLED=8\nuint8 LOST=9\nstring text\n";
}
inline std::string Inner() { return "FingerPosition fingers\n"; }
inline std::string WithFinger() {
  return Inner() + Section("kinova_msgs/FingerPosition", Finger());
}
// An action message's own fields: "Header header", the goal id or
// status, and the inner message.
inline std::string Wrapper(const std::string& middle, const char* inner,
                           const char* field) {
  return "Header header\n" + middle + "\nSetFingersPosition" + inner + " " +
         field + "\n";
}
inline std::string ActionGoalFields() {
  return Wrapper("actionlib_msgs/GoalID goal_id", "Goal", "goal");
}
inline std::string ActionResultFields() {
  return Wrapper("actionlib_msgs/GoalStatus status", "Result", "result");
}
inline std::string ActionFeedbackFields() {
  return Wrapper("actionlib_msgs/GoalStatus status", "Feedback", "feedback");
}
inline std::string ActionGoal() {
  return ActionGoalFields() + Section("std_msgs/Header", Header()) +
         Section("actionlib_msgs/GoalID", GoalId()) +
         Section("kinova_msgs/SetFingersPositionGoal", WithFinger());
}
inline std::string StatusWrapped(const std::string& fields,
                                 const std::string& inner) {
  return fields + Section("std_msgs/Header", Header()) +
         Section("actionlib_msgs/GoalStatus", GoalStatus()) +
         Section("actionlib_msgs/GoalID", GoalId()) +
         Section("kinova_msgs/SetFingersPosition" + inner, WithFinger());
}
inline std::string ActionResult() {
  return StatusWrapped(ActionResultFields(), "Result");
}
inline std::string ActionFeedback() {
  return StatusWrapped(ActionFeedbackFields(), "Feedback");
}
inline std::string Action() {
  return "SetFingersPositionActionGoal action_goal\n"
         "SetFingersPositionActionResult action_result\n"
         "SetFingersPositionActionFeedback action_feedback\n" +
         Section("kinova_msgs/SetFingersPositionActionGoal",
                 ActionGoalFields()) +
         Section("std_msgs/Header", Header()) +
         Section("actionlib_msgs/GoalID", GoalId()) +
         Section("kinova_msgs/SetFingersPositionGoal", WithFinger()) +
         Section("kinova_msgs/SetFingersPositionActionResult",
                 ActionResultFields()) +
         Section("actionlib_msgs/GoalStatus", GoalStatus()) +
         Section("kinova_msgs/SetFingersPositionResult", Inner()) +
         Section("kinova_msgs/SetFingersPositionActionFeedback",
                 ActionFeedbackFields()) +
         Section("kinova_msgs/SetFingersPositionFeedback", Inner());
}

}  // namespace definition

// Name, md5sum and definition of each type, read by the traits below.
template <typename M>
struct Described;

#define ORIL_KINOVA_DESCRIBED(Type, name, md5, text) \
  template <>                                        \
  struct Described<Type> {                           \
    static const char* Name() { return name; }       \
    static const char* Md5() { return md5; }         \
    static const char* Text() {                      \
      static const std::string value = text;         \
      return value.c_str();                          \
    }                                                \
  };
ORIL_KINOVA_DESCRIBED(FingerPosition, "kinova_msgs/FingerPosition",
                      "f56891e5dcd1900989f764a9b845c8e5", definition::Finger())
ORIL_KINOVA_DESCRIBED(SetFingersPositionGoal,
                      "kinova_msgs/SetFingersPositionGoal",
                      "bdbf88b45be6ef8cd65f0b4fc487d49d",
                      definition::WithFinger())
ORIL_KINOVA_DESCRIBED(SetFingersPositionResult,
                      "kinova_msgs/SetFingersPositionResult",
                      "bdbf88b45be6ef8cd65f0b4fc487d49d",
                      definition::WithFinger())
ORIL_KINOVA_DESCRIBED(SetFingersPositionFeedback,
                      "kinova_msgs/SetFingersPositionFeedback",
                      "bdbf88b45be6ef8cd65f0b4fc487d49d",
                      definition::WithFinger())
ORIL_KINOVA_DESCRIBED(SetFingersPositionActionGoal,
                      "kinova_msgs/SetFingersPositionActionGoal",
                      "03a27b43057751da237ef6f97e30dbf9",
                      definition::ActionGoal())
ORIL_KINOVA_DESCRIBED(SetFingersPositionActionResult,
                      "kinova_msgs/SetFingersPositionActionResult",
                      "0a2da074d5bec989ac2f4ba43b591cd9",
                      definition::ActionResult())
ORIL_KINOVA_DESCRIBED(SetFingersPositionActionFeedback,
                      "kinova_msgs/SetFingersPositionActionFeedback",
                      "702b31946e1309e031c45475a6716263",
                      definition::ActionFeedback())
ORIL_KINOVA_DESCRIBED(SetFingersPositionAction,
                      "kinova_msgs/SetFingersPositionAction",
                      "81d84b11233a19b356267455d91f68ba", definition::Action())
#undef ORIL_KINOVA_DESCRIBED

}  // namespace kinova
}  // namespace oril_msgs

namespace ros {
namespace message_traits {

// Generic over every described type (a partial specialisation on the
// `Described` parameter is not possible: these read it per type).
#define ORIL_KINOVA_TRAITS(Type)                              \
  template <>                                                 \
  struct IsMessage<Type> : TrueType {};                       \
  template <>                                                 \
  struct IsMessage<const Type> : TrueType {};                 \
  template <>                                                 \
  struct MD5Sum<Type> {                                       \
    static const char* value() {                              \
      return oril_msgs::kinova::Described<Type>::Md5();       \
    }                                                         \
    static const char* value(const Type&) { return value(); } \
  };                                                          \
  template <>                                                 \
  struct DataType<Type> {                                     \
    static const char* value() {                              \
      return oril_msgs::kinova::Described<Type>::Name();      \
    }                                                         \
    static const char* value(const Type&) { return value(); } \
  };                                                          \
  template <>                                                 \
  struct Definition<Type> {                                   \
    static const char* value() {                              \
      return oril_msgs::kinova::Described<Type>::Text();      \
    }                                                         \
    static const char* value(const Type&) { return value(); } \
  };
ORIL_KINOVA_TRAITS(oril_msgs::kinova::FingerPosition)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionGoal)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionResult)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionFeedback)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionActionGoal)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionActionResult)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionActionFeedback)
ORIL_KINOVA_TRAITS(oril_msgs::kinova::SetFingersPositionAction)
#undef ORIL_KINOVA_TRAITS

// The types with a std_msgs/Header first (roscpp stamps and numbers them).
template <>
struct HasHeader<oril_msgs::kinova::SetFingersPositionActionGoal> : TrueType {};
template <>
struct HasHeader<oril_msgs::kinova::SetFingersPositionActionResult> : TrueType {
};
template <>
struct HasHeader<oril_msgs::kinova::SetFingersPositionActionFeedback>
    : TrueType {};

}  // namespace message_traits

namespace serialization {

template <>
struct Serializer<oril_msgs::kinova::FingerPosition> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.finger1);
    stream.next(m.finger2);
    stream.next(m.finger3);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
template <typename Tag>
struct Serializer<oril_msgs::kinova::FingerPositionOnly<Tag>> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.fingers);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
template <>
struct Serializer<oril_msgs::kinova::SetFingersPositionActionGoal> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.goal_id);
    stream.next(m.goal);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
template <>
struct Serializer<oril_msgs::kinova::SetFingersPositionActionResult> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.status);
    stream.next(m.result);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
template <>
struct Serializer<oril_msgs::kinova::SetFingersPositionActionFeedback> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.status);
    stream.next(m.feedback);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
template <>
struct Serializer<oril_msgs::kinova::SetFingersPositionAction> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.action_goal);
    stream.next(m.action_result);
    stream.next(m.action_feedback);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization
}  // namespace ros

#endif  // ORIL_MSGS_KINOVA_FINGER_ACTION_H_
