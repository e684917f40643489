// The bridge's last gate: disabled at start, clamped magnitudes, faults that
// latch until Enable, the deadman, and steps that would leave the joint or
// Cartesian limits.
#include "oril_learning/safety/arm_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace oril_learning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ArmMeasurement Healthy() {
  ArmMeasurement m;
  m.driver_listening = true;
  m.joint_state_age = 0.01;
  m.tool_pose_age = 0.01;
  m.joint_position = {4.8, 2.9, 1.0, 4.2, 1.4, 1.3};  // near the Jaco's home
  m.tool_position = {0.2, -0.3, 0.4};
  return m;
}

JointVelocityDeg Velocity(float v) { return {v, v, v, v, v, v, 0.0f}; }

TEST(ArmGuard, StartsDisabledAndEnableWaitsForACommand) {
  ArmGuard guard{ArmLimits()};
  EXPECT_FALSE(guard.enabled());
  GuardDecision d = guard.Step(Velocity(5), 0.0, Healthy());
  EXPECT_FALSE(d.passing);
  EXPECT_EQ(d.velocity, JointVelocityDeg{});
  EXPECT_EQ(guard.holding(), "disabled");
  guard.Enable();
  d = guard.Step(std::nullopt, std::numeric_limits<double>::infinity(),
                 Healthy());
  EXPECT_FALSE(d.passing) << "no command yet: zeros, not a fault";
  EXPECT_EQ(guard.fault(), ArmFault::kNone);
  d = guard.Step(Velocity(5), 0.0, Healthy());
  EXPECT_TRUE(d.passing);
  EXPECT_EQ(d.velocity, Velocity(5));
  EXPECT_EQ(guard.holding(), "");
  guard.Disable();
  EXPECT_FALSE(guard.Step(Velocity(5), 0.0, Healthy()).passing);
}

TEST(ArmGuard, MagnitudesClampedToTheDriversLimits) {
  ArmGuard guard{ArmLimits()};  // 10 deg/s joints 1-3, 20 deg/s joints 4-6
  guard.Enable();
  const GuardDecision d = guard.Step(Velocity(1e6f), 0.0, Healthy());
  ASSERT_TRUE(d.passing);
  EXPECT_TRUE(d.clamped);
  EXPECT_EQ(d.velocity, (JointVelocityDeg{10, 10, 10, 20, 20, 20, 0}));
  const GuardDecision back = guard.Step(Velocity(-1e6f), 0.0, Healthy());
  EXPECT_EQ(back.velocity, (JointVelocityDeg{-10, -10, -10, -20, -20, -20, 0}));
  EXPECT_FALSE(guard.Step(Velocity(3), 0.0, Healthy()).clamped);
}

TEST(ArmGuard, AFaultLatchesUntilEnableAgain) {
  ArmGuard guard{ArmLimits()};
  guard.Enable();
  ASSERT_TRUE(guard.Step(Velocity(3), 0.0, Healthy()).passing);
  // The commander goes quiet after commanding: a fault, not a wait.
  const GuardDecision stale = guard.Step(Velocity(3), 0.5, Healthy());
  EXPECT_FALSE(stale.passing);
  EXPECT_EQ(stale.latched, ArmFault::kStaleCommand);
  EXPECT_EQ(guard.fault(), ArmFault::kStaleCommand);
  // Fresh commands again do not clear it ...
  const GuardDecision after = guard.Step(Velocity(3), 0.0, Healthy());
  EXPECT_FALSE(after.passing);
  EXPECT_EQ(after.latched, ArmFault::kNone) << "latched once, not again";
  EXPECT_NE(guard.holding().find("enable again"), std::string::npos);
  // ... an Enable does; a Disable too, keeping what it was.
  guard.Enable();
  EXPECT_TRUE(guard.Step(Velocity(3), 0.0, Healthy()).passing);
  guard.Step(Velocity(3), 0.5, Healthy());
  guard.Disable();
  EXPECT_EQ(guard.fault(), ArmFault::kNone);
  EXPECT_EQ(guard.holding(), "disabled");
  EXPECT_EQ(guard.last_fault().rfind("stale command", 0), 0u)
      << guard.last_fault();
}

TEST(ArmGuard, EveryInputFaultLatches) {
  struct Case {
    const char* name;
    void (*spoil)(ArmMeasurement*);
    ArmFault fault;
  };
  const Case cases[] = {
      {"driver gone", [](ArmMeasurement* m) { m->driver_listening = false; },
       ArmFault::kDriverGone},
      {"joint state stale", [](ArmMeasurement* m) { m->joint_state_age = 2; },
       ArmFault::kJointStateStale},
      {"deadman lost", [](ArmMeasurement* m) { m->deadman = Deadman::kLost; },
       ArmFault::kDeadmanLost},
  };
  for (const Case& c : cases) {
    ArmGuard guard{ArmLimits()};
    guard.Enable();
    ASSERT_TRUE(guard.Step(Velocity(3), 0.0, Healthy()).passing) << c.name;
    ArmMeasurement bad = Healthy();
    c.spoil(&bad);
    EXPECT_EQ(guard.Step(Velocity(3), 0.0, bad).latched, c.fault) << c.name;
    EXPECT_FALSE(guard.Step(Velocity(3), 0.0, Healthy()).passing) << c.name;
  }
  // A non-finite command, seen by the bridge or reaching the guard.
  ArmGuard guard{ArmLimits()};
  EXPECT_FALSE(guard.Fault(ArmFault::kNonFiniteCommand, "x"))
      << "disabled: nothing to latch";
  guard.Enable();
  JointVelocityDeg nan = Velocity(3);
  nan[2] = static_cast<float>(kNaN);
  EXPECT_EQ(guard.Step(nan, 0.0, Healthy()).latched,
            ArmFault::kNonFiniteCommand);
  guard.Enable();
  EXPECT_TRUE(guard.Fault(ArmFault::kNonFiniteCommand, "joint 3"));
  EXPECT_FALSE(guard.Step(Velocity(3), 0.0, Healthy()).passing);
}

TEST(ArmGuard, DeadmanReleasedHoldsAtOnceWithoutLatching) {
  ArmGuard guard{ArmLimits()};
  guard.Enable();
  ArmMeasurement m = Healthy();
  m.deadman = Deadman::kHeld;
  ASSERT_TRUE(guard.Step(Velocity(3), 0.0, m).passing);
  m.deadman = Deadman::kReleased;
  const GuardDecision released = guard.Step(Velocity(3), 0.0, m);
  EXPECT_FALSE(released.passing) << "zeros on the first tick released";
  EXPECT_EQ(released.latched, ArmFault::kNone);
  EXPECT_EQ(guard.holding(), "deadman released");
  m.deadman = Deadman::kHeld;
  EXPECT_TRUE(guard.Step(Velocity(3), 0.0, m).passing) << "hold to run";
}

TEST(ArmGuard, AStepThatWouldLeaveAJointLimitIsStopped) {
  ArmLimits limits;
  limits.position_min[1] = 0.82;  // the j2n6s300's joint 2 [rad]
  limits.position_max[1] = 5.46;
  limits.lookahead = 0.2;
  ArmGuard guard{limits};
  guard.Enable();
  ArmMeasurement m = Healthy();
  m.joint_position[1] = 5.44;  // 0.02 rad below its upper limit
  // Inward is allowed, even this close.
  JointVelocityDeg in{};
  in[1] = -10;
  EXPECT_TRUE(guard.Step(in, 0.0, m).passing);
  // 10 deg/s outward would cover 0.035 rad in 0.2 s: stopped, latched.
  JointVelocityDeg out{};
  out[1] = 10;
  const GuardDecision d = guard.Step(out, 0.0, m);
  EXPECT_FALSE(d.passing);
  EXPECT_EQ(d.latched, ArmFault::kJointLimit);
  EXPECT_NE(guard.fault_detail().find("joint 2"), std::string::npos)
      << guard.fault_detail();
  // Other joints are continuous: any motion.
  guard.Enable();
  JointVelocityDeg spin{};
  spin[0] = 10;
  EXPECT_TRUE(guard.Step(spin, 0.0, m).passing);
}

TEST(ArmGuard, TheToolStaysInItsBoxAndAboveTheTable) {
  ArmLimits limits;
  limits.workspace = true;
  limits.workspace_min = {-0.6, -0.7, 0.0};
  limits.workspace_max = {0.6, 0.1, 0.8};
  limits.table_z = 0.05;
  limits.lookahead = 0.2;
  ArmGuard guard{limits};
  guard.Enable();
  ArmMeasurement m = Healthy();
  m.tool_position = {0.2, -0.3, 0.07};
  m.tool_velocity = {0.0, 0.0, -0.15};  // down: 0.03 m in 0.2 s, past 0.05
  GuardDecision d = guard.Step(Velocity(3), 0.0, m);
  EXPECT_EQ(d.latched, ArmFault::kTable);
  guard.Enable();
  m.tool_velocity = {0.0, 0.0, 0.05};  // rising off the table: fine
  EXPECT_TRUE(guard.Step(Velocity(3), 0.0, m).passing);
  m.tool_position = {0.2, 0.09, 0.3};
  m.tool_velocity = {0.0, 0.1, 0.0};  // toward y max
  d = guard.Step(Velocity(3), 0.0, m);
  EXPECT_EQ(d.latched, ArmFault::kWorkspace);
  EXPECT_NE(guard.fault_detail().find("tool y"), std::string::npos);
  // The Cartesian checks need a fresh tool pose.
  guard.Enable();
  m = Healthy();
  m.tool_pose_age = 3.0;
  EXPECT_EQ(guard.Step(Velocity(3), 0.0, m).latched, ArmFault::kToolPoseStale);
}

TEST(ArmGuard, BadLimitsAreRefusedByName) {
  ArmLimits l;
  l.max_velocity_deg[3] = 0;
  EXPECT_THROW(
      {
        try {
          ArmGuard{l};
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("joint 4"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  l = ArmLimits();
  l.position_min[1] = 2.0;
  l.position_max[1] = 1.0;
  EXPECT_THROW(ArmGuard{l}, std::invalid_argument);
  l = ArmLimits();
  l.workspace = true;  // a box with no size
  EXPECT_THROW(ArmGuard{l}, std::invalid_argument);
  l = ArmLimits();
  l.table_z = kNaN;
  EXPECT_THROW(ArmGuard{l}, std::invalid_argument);
}

}  // namespace
}  // namespace oril_learning
