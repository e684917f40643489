// The policy node's safety math and latency window, without ROS.
#include "oril_learning/safety/command_safety.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "oril_learning/safety/latency_stats.h"

namespace oril_learning {
namespace {

constexpr double kTimeout = 0.1;  // [s]
constexpr double kFresh = 0.01;   // [s] an observation age below the timeout

SafetyOptions Options() {
  SafetyOptions o;
  o.max_velocity = {1.0, 0.5};
  o.action_low = {-2.0, -0.2};
  o.action_high = {0.8, 2.0};
  o.max_delta = 10.0;  // effectively off unless a test sets it
  o.observation_timeout = kTimeout;
  return o;
}

TEST(CommandSafety, TighterLimitWinsOnEachSide) {
  const VelocityRange range = CombinedRange(Options(), 2);
  EXPECT_EQ(range.low, (std::vector<double>{-1.0, -0.2}));
  EXPECT_EQ(range.high, (std::vector<double>{0.8, 0.5}));
}

TEST(CommandSafety, RangeAlwaysContainsZero) {
  SafetyOptions o;
  o.action_low = {0.1};
  o.action_high = {0.3};
  const VelocityRange range = CombinedRange(o, 1);
  EXPECT_EQ(range.low[0], 0.0);
  EXPECT_EQ(range.high[0], 0.3);
}

TEST(CommandSafety, ClipsToVelocityLimits) {
  CommandSafety safety(Options(), 2);
  const SafeCommand c = safety.Filter(std::vector<float>{3.0f, -3.0f},
                                      ZeroReason::kNone, kFresh, true);
  EXPECT_EQ(c.reason, ZeroReason::kNone);
  EXPECT_TRUE(c.clipped);
  EXPECT_EQ(c.velocity, (std::vector<double>{0.8, -0.2}));
  const SafeCommand inside = safety.Filter(std::vector<float>{0.25f, 0.125f},
                                           ZeroReason::kNone, kFresh, true);
  EXPECT_FALSE(inside.clipped);
  EXPECT_EQ(inside.velocity, (std::vector<double>{0.25, 0.125}));
}

TEST(CommandSafety, LimitsTheChangePerStep) {
  SafetyOptions o = Options();
  o.max_delta = 0.25;
  CommandSafety safety(o, 2);
  const std::vector<float> target = {0.8f, -0.2f};
  SafeCommand c = safety.Filter(target, ZeroReason::kNone, kFresh, true);
  EXPECT_TRUE(c.delta_limited);
  EXPECT_DOUBLE_EQ(c.velocity[0], 0.25);
  EXPECT_FLOAT_EQ(c.velocity[1], -0.2f);  // within the delta already
  c = safety.Filter(target, ZeroReason::kNone, kFresh, true);
  EXPECT_DOUBLE_EQ(c.velocity[0], 0.5);
  c = safety.Filter(target, ZeroReason::kNone, kFresh, true);
  EXPECT_DOUBLE_EQ(c.velocity[0], 0.75);
  c = safety.Filter(target, ZeroReason::kNone, kFresh, true);
  EXPECT_FLOAT_EQ(c.velocity[0], 0.8f);
  EXPECT_FALSE(c.delta_limited);
  // Down again: limited the same way.
  c = safety.Filter(std::vector<float>{-1.0f, 0.0f}, ZeroReason::kNone, kFresh,
                    true);
  EXPECT_NEAR(c.velocity[0], 0.55, 1e-6);
}

TEST(CommandSafety, StopIsImmediateAndTheRampRestartsFromZero) {
  SafetyOptions o = Options();
  o.max_delta = 0.25;
  CommandSafety safety(o, 2);
  for (int i = 0; i < 4; ++i) {
    safety.Filter(std::vector<float>{0.8f, 0.0f}, ZeroReason::kNone, kFresh,
                  true);
  }
  ASSERT_FLOAT_EQ(safety.last()[0], 0.8f);
  const SafeCommand stop = safety.Filter(std::vector<float>{0.8f, 0.0f},
                                         ZeroReason::kNone, 2 * kTimeout, true);
  EXPECT_EQ(stop.reason, ZeroReason::kStale);
  EXPECT_EQ(stop.velocity, (std::vector<double>{0.0, 0.0}));
  const SafeCommand again = safety.Filter(std::vector<float>{0.8f, 0.0f},
                                          ZeroReason::kNone, kFresh, true);
  EXPECT_DOUBLE_EQ(again.velocity[0], 0.25);
}

TEST(CommandSafety, StaleObservationGivesZero) {
  CommandSafety safety(Options(), 2);
  EXPECT_EQ(safety
                .Filter(std::vector<float>{0.1f, 0.1f}, ZeroReason::kNone,
                        kTimeout + 1e-6, true)
                .reason,
            ZeroReason::kStale);
  // NaN age (never seen) is stale too.
  EXPECT_EQ(safety
                .Filter(std::vector<float>{0.1f, 0.1f}, ZeroReason::kNone,
                        std::nan(""), true)
                .reason,
            ZeroReason::kStale);
  EXPECT_EQ(safety
                .Filter(std::vector<float>{0.1f, 0.1f}, ZeroReason::kNone,
                        kTimeout, true)
                .reason,
            ZeroReason::kNone);
}

TEST(CommandSafety, DisabledGivesZero) {
  CommandSafety safety(Options(), 2);
  const SafeCommand c = safety.Filter(std::vector<float>{0.3f, 0.3f},
                                      ZeroReason::kNone, kFresh, false);
  EXPECT_EQ(c.reason, ZeroReason::kDisabled);
  EXPECT_EQ(c.velocity, (std::vector<double>{0.0, 0.0}));
}

TEST(CommandSafety, NonFiniteActionGivesZero) {
  CommandSafety safety(Options(), 2);
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()}) {
    const SafeCommand c = safety.Filter(std::vector<float>{0.1f, bad},
                                        ZeroReason::kNone, kFresh, true);
    EXPECT_EQ(c.reason, ZeroReason::kNonFinite);
    EXPECT_EQ(c.velocity, (std::vector<double>{0.0, 0.0}));
  }
}

TEST(CommandSafety, MissingActionGivesZeroWithItsReason) {
  CommandSafety safety(Options(), 2);
  EXPECT_EQ(safety.Filter(std::nullopt, ZeroReason::kNone, kFresh, true).reason,
            ZeroReason::kInferenceFailed);
  EXPECT_EQ(
      safety.Filter(std::nullopt, ZeroReason::kRefused, kFresh, true).reason,
      ZeroReason::kRefused);
  // A wrong-sized action is a failed inference, not a command.
  EXPECT_EQ(
      safety.Filter(std::vector<float>{0.1f}, ZeroReason::kNone, kFresh, true)
          .reason,
      ZeroReason::kInferenceFailed);
}

TEST(CommandSafety, BadOptionsAreRefusedByName) {
  SafetyOptions o = Options();
  o.max_velocity = {1.0};
  try {
    CommandSafety safety(o, 2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_velocity"), std::string::npos);
  }
  o = Options();
  o.max_velocity = {1.0, -1.0};
  EXPECT_THROW(CommandSafety(o, 2), std::invalid_argument);
  o = Options();
  o.observation_timeout = 0.0;
  EXPECT_THROW(CommandSafety(o, 2), std::invalid_argument);
}

TEST(LatencyWindow, PercentilesOverTheLastSamples) {
  LatencyWindow window(100);
  for (int i = 1; i <= 200; ++i) window.Add(i);  // keeps 101..200
  EXPECT_EQ(window.size(), 100u);
  EXPECT_EQ(window.last(), 200.0);
  EXPECT_EQ(window.Percentile(0.5), 150.0);
  EXPECT_EQ(window.Percentile(0.99), 199.0);
  EXPECT_EQ(window.Percentile(1.0), 200.0);
  EXPECT_EQ(Percentile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace oril_learning
