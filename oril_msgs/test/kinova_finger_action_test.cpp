// The kinova finger action's types (kinova_finger_action.h): the names and
// md5sums a driver built from kinova-ros checks, and the wire layout.
#include "oril_msgs/kinova_finger_action.h"

#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <cstring>
#include <string>
#include <vector>

namespace {

namespace k = oril_msgs::kinova;
namespace traits = ros::message_traits;

template <typename M>
std::vector<uint8_t> Serialize(const M& m) {
  namespace ser = ros::serialization;
  std::vector<uint8_t> buffer(ser::serializationLength(m));
  ser::OStream stream(buffer.data(), buffer.size());
  ser::serialize(stream, m);
  return buffer;
}

template <typename M>
M Deserialize(std::vector<uint8_t> bytes) {
  M m;
  ros::serialization::IStream stream(bytes.data(),
                                     static_cast<uint32_t>(bytes.size()));
  ros::serialization::deserialize(stream, m);
  return m;
}

template <typename M>
std::string Described() {
  return std::string(traits::DataType<M>::value()) + " " +
         traits::MD5Sum<M>::value();
}

TEST(KinovaFingerAction, NamesAndMd5sumsAreTheDriversOwn) {
  // genmsg's md5sums of kinova-ros's SetFingersPosition.action.
  EXPECT_EQ(Described<k::SetFingersPositionActionGoal>(),
            "kinova_msgs/SetFingersPositionActionGoal "
            "03a27b43057751da237ef6f97e30dbf9");
  EXPECT_EQ(Described<k::SetFingersPositionActionResult>(),
            "kinova_msgs/SetFingersPositionActionResult "
            "0a2da074d5bec989ac2f4ba43b591cd9");
  EXPECT_EQ(Described<k::SetFingersPositionActionFeedback>(),
            "kinova_msgs/SetFingersPositionActionFeedback "
            "702b31946e1309e031c45475a6716263");
  EXPECT_EQ(Described<k::SetFingersPositionGoal>(),
            "kinova_msgs/SetFingersPositionGoal "
            "bdbf88b45be6ef8cd65f0b4fc487d49d");
  EXPECT_EQ(Described<k::FingerPosition>(),
            "kinova_msgs/FingerPosition f56891e5dcd1900989f764a9b845c8e5");
  EXPECT_TRUE(traits::hasHeader<k::SetFingersPositionActionGoal>());
  EXPECT_FALSE(traits::hasHeader<k::SetFingersPositionGoal>());
}

TEST(KinovaFingerAction, DefinitionsListEachUsedTypeOnce) {
  const std::string goal =
      traits::Definition<k::SetFingersPositionActionGoal>::value();
  EXPECT_EQ(goal.rfind("Header header\nactionlib_msgs/GoalID goal_id\n"
                       "SetFingersPositionGoal goal\n",
                       0),
            0u);
  for (const char* section :
       {"MSG: std_msgs/Header\n", "MSG: actionlib_msgs/GoalID\n",
        "MSG: kinova_msgs/SetFingersPositionGoal\n",
        "MSG: kinova_msgs/FingerPosition\nfloat32 finger1\n"}) {
    const size_t at = goal.find(section);
    ASSERT_NE(at, std::string::npos) << section;
    EXPECT_EQ(goal.find(section, at + 1), std::string::npos) << section;
  }
  const std::string result =
      traits::Definition<k::SetFingersPositionActionResult>::value();
  EXPECT_NE(result.find("MSG: actionlib_msgs/GoalStatus\nGoalID goal_id\n"
                        "uint8 status\nuint8 PENDING=0\n"),
            std::string::npos);
}

TEST(KinovaFingerAction, GoalWireLayout) {
  k::SetFingersPositionActionGoal goal;
  goal.header.stamp = ros::Time(5, 7);
  goal.header.frame_id = "base";
  goal.goal_id.stamp = ros::Time(5, 7);
  goal.goal_id.id = "id";
  goal.goal.fingers.finger1 = 1.0f;
  goal.goal.fingers.finger3 = 3.0f;
  const std::vector<uint8_t> bytes = Serialize(goal);
  // seq, sec, nsec, "base", sec, nsec, "id", 3 floats.
  ASSERT_EQ(bytes.size(), 12u + 4 + 4 + 8 + 4 + 2 + 12);
  uint32_t sec = 0, nsec = 0;
  std::memcpy(&sec, bytes.data() + 4, 4);
  std::memcpy(&nsec, bytes.data() + 8, 4);
  EXPECT_EQ(sec, 5u);
  EXPECT_EQ(nsec, 7u);
  float f3 = 0;
  std::memcpy(&f3, bytes.data() + bytes.size() - 4, 4);
  EXPECT_EQ(f3, 3.0f);
  const auto back = Deserialize<k::SetFingersPositionActionGoal>(bytes);
  EXPECT_EQ(back.goal_id.id, "id");
  EXPECT_EQ(back.goal.fingers.finger1, 1.0f);
}

TEST(KinovaFingerAction, ResultAndFeedbackRoundTrip) {
  k::SetFingersPositionActionResult result;
  result.status.goal_id.id = "g";
  result.status.status = actionlib_msgs::GoalStatus::SUCCEEDED;
  result.status.text = "done";
  result.result.fingers.finger2 = 4200.0f;
  const auto r =
      Deserialize<k::SetFingersPositionActionResult>(Serialize(result));
  EXPECT_EQ(r.status.goal_id.id, "g");
  EXPECT_EQ(r.status.status, actionlib_msgs::GoalStatus::SUCCEEDED);
  EXPECT_EQ(r.status.text, "done");
  EXPECT_EQ(r.result.fingers.finger2, 4200.0f);
  k::SetFingersPositionActionFeedback feedback;
  feedback.feedback.fingers.finger1 = 12.5f;
  EXPECT_EQ(
      Deserialize<k::SetFingersPositionActionFeedback>(Serialize(feedback))
          .feedback.fingers.finger1,
      12.5f);
}

}  // namespace
