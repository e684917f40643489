// What the rostests against the stand-in kinova-ros driver share: the
// j2n6s300's joint names as the policy commands them, and condition waits
// on the steady clock (callbacks run on the test's AsyncSpinner).
#ifndef ORIL_LEARNING_TEST_JACO_TEST_SUPPORT_H_
#define ORIL_LEARNING_TEST_JACO_TEST_SUPPORT_H_

#include <ros/ros.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace oril_learning {
namespace jaco_test {

// The policy's 9 joints: 6 arm joints, 3 fingers.
inline const std::vector<std::string> kJoints = {
    "j2n6s300_joint_1",        "j2n6s300_joint_2",
    "j2n6s300_joint_3",        "j2n6s300_joint_4",
    "j2n6s300_joint_5",        "j2n6s300_joint_6",
    "j2n6s300_joint_finger_1", "j2n6s300_joint_finger_2",
    "j2n6s300_joint_finger_3"};

// Steady clock [s].
inline double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Polls `done` until it holds or `timeout` [s] passes; true when it holds.
inline bool SpinUntil(const std::function<bool()>& done, double timeout) {
  const double end = Now() + timeout;
  while (Now() < end) {
    if (done()) return true;
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

}  // namespace jaco_test
}  // namespace oril_learning

#endif  // ORIL_LEARNING_TEST_JACO_TEST_SUPPORT_H_
