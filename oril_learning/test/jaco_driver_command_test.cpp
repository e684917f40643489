// The Jaco driver bridge's core: units, hold and timeout, refusals, finger
// goals, and the wire format of the driver's messages.
#include "oril_learning/safety/jaco_driver_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace oril_learning {
namespace {

JacoCommandOptions Options() {
  JacoCommandOptions o;
  for (int i = 1; i <= 6; ++i) {
    o.arm_joints.push_back("j2n6s300_joint_" + std::to_string(i));
  }
  for (int i = 1; i <= 3; ++i) {
    o.finger_joints.push_back("j2n6s300_joint_finger_" + std::to_string(i));
  }
  return o;
}

std::vector<std::string> Names() {
  JacoCommandOptions o = Options();
  std::vector<std::string> names = o.finger_joints;  // any order is fine
  names.insert(names.end(), o.arm_joints.begin(), o.arm_joints.end());
  return names;
}

TEST(JacoDriverCommand, DegreesPerSecondHeldUntilTheTimeoutThenZero) {
  JacoDriverCommand c(Options());
  EXPECT_EQ(c.Tick(0.0, true), JointVelocityDeg{}) << "zeros before any";
  // Fingers first, then joints 1..6 at 0.1 .. 0.6 rad/s.
  ASSERT_EQ(c.SetCommand(Names(), {0, 0, 0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, 1.0),
            "");
  const JointVelocityDeg v = c.Tick(1.1, true);
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(v[j], 0.1 * (j + 1) * 180.0 / M_PI, 1e-4);
  }
  EXPECT_EQ(v[6], 0.0f);
  EXPECT_EQ(c.Tick(1.15, true), v) << "held up to the timeout";
  EXPECT_EQ(c.Tick(1.16, true), JointVelocityDeg{}) << "stale";
  EXPECT_EQ(c.Tick(1.0, false), JointVelocityDeg{}) << "disabled";
}

TEST(JacoDriverCommand, AForgottenCommandMovesNothing) {
  JacoDriverCommand c(Options());
  ASSERT_EQ(c.SetCommand(Names(), {0, 0, 0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, 1.0),
            "");
  c.ForgetCommand();  // the bridge's enable
  EXPECT_FALSE(c.Latest());
  EXPECT_EQ(c.Tick(1.01, true), JointVelocityDeg{}) << "the old command ran";
  ASSERT_EQ(c.SetCommand(Names(), {0, 0, 0, 0.1, 0, 0, 0, 0, 0}, 1.02), "");
  EXPECT_NE(c.Tick(1.03, true), JointVelocityDeg{}) << "a new one does";
}

TEST(JacoDriverCommand, BadCommandsAreRefusedAndCountAsNone) {
  JacoDriverCommand c(Options());
  std::vector<double> v(9, 0.1);
  EXPECT_NE(c.SetCommand({"a"}, v, 0.0).find("names but"), std::string::npos);
  std::vector<std::string> names = Names();
  names[3] = "other";
  EXPECT_NE(c.SetCommand(names, v, 0.0).find("no joint"), std::string::npos);
  v[4] = std::nan("");
  EXPECT_NE(c.SetCommand(Names(), v, 0.0).find("non-finite"),
            std::string::npos);
  EXPECT_EQ(c.Tick(0.01, true), JointVelocityDeg{});
  JacoCommandOptions bad = Options();
  bad.arm_joints.pop_back();
  EXPECT_THROW(JacoDriverCommand{bad}, std::invalid_argument);
  bad = Options();
  bad.command_timeout = 0.0;
  EXPECT_THROW(JacoDriverCommand{bad}, std::invalid_argument);
}

TEST(JacoDriverCommand, AHoldReSyncsTheTargetToTheMeasuredFingers) {
  JacoCommandOptions o = Options();
  JacoDriverCommand c(o);
  const double turn = o.finger_rad_per_turn;
  c.SetFingerPositions({1000 * turn, 1000 * turn, 1000 * turn});
  // Closing for 1 s: the target runs to 6400 turns ...
  for (double t = 0.0; t <= 1.0; t += 0.05) {
    c.SetCommand(Names(), {1.0, 1.0, 1.0, 0, 0, 0, 0, 0, 0}, t);
    c.Tick(t, true);
    c.FingerGoal(t);
  }
  // ... but an object stopped the fingers at 3000.
  c.SetFingerPositions({3000 * turn, 3000 * turn, 3000 * turn});
  c.SetCommand(Names(), {0, 0, 0, 0, 0, 0, 0, 0, 0}, 1.1);
  c.Tick(1.1, true);
  EXPECT_FALSE(c.FingerGoal(1.2)) << "a hold sends no goal";
  // Opening starts from where the fingers are, not from 6400.
  c.SetCommand(Names(), {-1.0, -1.0, -1.0, 0, 0, 0, 0, 0, 0}, 1.2);
  c.Tick(1.2, true);
  c.Tick(1.25, true);
  const auto goal = c.FingerGoal(1.3);
  ASSERT_TRUE(goal);
  EXPECT_NEAR((*goal)[0], 3000 - 0.15 / turn, 0.5);  // 1.1 s .. 1.25 s
  // ResyncFingers forgets the target: the next measurement sets it.
  c.ResyncFingers();
  EXPECT_FALSE(c.has_finger_positions());
  c.SetFingerPositions({500 * turn, 500 * turn, 500 * turn});
  EXPECT_TRUE(c.has_finger_positions());
  EXPECT_FALSE(c.FingerGoal(5.0)) << "re-synced: nothing to send";
}

TEST(JacoDriverCommand, FingerGoalsIntegrateClampAndOnlyWhenMoving) {
  JacoCommandOptions o = Options();
  JacoDriverCommand c(o);
  ASSERT_EQ(c.SetCommand(Names(), {1.0, 1.0, -1.0, 0, 0, 0, 0, 0, 0}, 0.0), "");
  c.Tick(0.0, true);
  c.Tick(0.05, true);
  EXPECT_FALSE(c.FingerGoal(0.05)) << "no goal before a measured position";
  c.SetFingerPositions({1000 * o.finger_rad_per_turn,
                        1000 * o.finger_rad_per_turn,
                        1000 * o.finger_rad_per_turn});
  EXPECT_FALSE(c.FingerGoal(0.05)) << "nothing moved yet";
  ASSERT_EQ(c.SetCommand(Names(), {1.0, 1.0, -1.0, 0, 0, 0, 0, 0, 0}, 0.1), "");
  c.Tick(0.1, true);  // 0.05 s at 1 rad/s: ~228.6 turns
  const auto goal = c.FingerGoal(0.1);
  ASSERT_TRUE(goal);
  EXPECT_NEAR((*goal)[0], 1000 + 0.05 / o.finger_rad_per_turn, 0.1);
  EXPECT_NEAR((*goal)[2], 1000 - 0.05 / o.finger_rad_per_turn, 0.1);
  c.Tick(0.12, true);
  EXPECT_FALSE(c.FingerGoal(0.12)) << "rate limit: one per period";
  for (double t = 0.15; t < 2.0; t += 0.05) {
    c.SetCommand(Names(), {1.0, 1.0, -1.0, 0, 0, 0, 0, 0, 0}, t);
    c.Tick(t, true);
    c.FingerGoal(t);
  }
  c.SetCommand(Names(), {1.0, 1.0, -1.0, 0, 0, 0, 0, 0, 0}, 2.0);
  c.Tick(2.0, true);
  EXPECT_FALSE(c.FingerGoal(2.5)) << "clamped: the target no longer moves";
}

TEST(JacoDriverCommand, WireFormatOfTheDriversMessages) {
  const std::vector<uint8_t> v =
      SerializeJointVelocity({1.5f, 0, 0, 0, 0, 0, -2.0f});
  ASSERT_EQ(v.size(), 28u);
  float first = 0, last = 0;
  std::memcpy(&first, v.data(), 4);
  std::memcpy(&last, v.data() + 24, 4);
  EXPECT_EQ(first, 1.5f);
  EXPECT_EQ(last, -2.0f);
  EXPECT_STREQ(kJointVelocityMd5, "bf16c4e5154848a0767d1aaab0a4796b");
}

}  // namespace
}  // namespace oril_learning
