// rostest: the real jaco_driver_bridge node (launched by the .test file,
// with deploy_jaco.yaml's limits) against a stand-in for the kinova-ros
// driver of a j2n6s300 (kinova_stand_in.h: its topics, types and md5sums,
// services and finger action). What the arm relies on: no motion before
// enable; deg/s re-sent at the driver's rate and held; the enable switch
// calls in/start and in/stop; faults (stale, non-finite, limits) latch
// until enable; magnitudes clamped; commands only from the commander;
// finger goals through actionlib, cancelled on disable; diagnostics that
// name a missing driver; zeros as the last word on shutdown;
// a released deadman holds. Condition waits, not wall-clock rates.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jaco_test_support.h"
#include "kinova_stand_in.h"

namespace {

using oril_learning::KinovaStandIn;
using oril_learning::jaco_test::kJoints;
using oril_learning::jaco_test::Now;
using oril_learning::jaco_test::SpinUntil;

constexpr char kDriver[] = "j2n6s300_driver";
constexpr char kVelocityMd5[] = "bf16c4e5154848a0767d1aaab0a4796b";
constexpr char kFingerGoalMd5[] = "03a27b43057751da237ef6f97e30dbf9";
constexpr double kDriverRate = 100.0;    // [Hz]
constexpr double kCommandTimeout = 0.5;  // jaco_driver_bridge.test's [s]
constexpr double kDriverPeriod = 1.0 / kDriverRate;
constexpr double kRadPerTurn = 1.4 / 6400.0;
constexpr double kDegPerRad = 180.0 / M_PI;
// deploy_jaco.yaml: the driver's own limits [deg/s].
const std::vector<double> kMaxDeg = {10, 10, 10, 20, 20, 20};

bool AllZero(const std::vector<float>& v) {
  for (float x : v) {
    if (x != 0.0f) return false;
  }
  return true;
}

// A child process of this binary publishing commands under its own node
// name (main() runs it for --publish-as): a stray node, or a second bridge
// of the shutdown test.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

bool Reap(pid_t pid, int* status) {
  kill(pid, SIGINT);
  return SpinUntil([&] { return waitpid(pid, status, WNOHANG) == pid; }, 10.0);
}

std::string g_self;  // this binary, for Spawn

class Driver : public ::testing::Test {
 protected:
  void SetUp() override {
    command_pub_ = nh_.advertise<oril_msgs::ActionCommand>("command", 10);
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 10,
        [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) {
            if (s.name.find("jaco_driver_bridge") == std::string::npos)
              continue;
            std::lock_guard<std::mutex> lock(mutex_);
            diagnostics_.push_back(s);
          }
        });
    spinner_.start();
    ASSERT_TRUE(
        SpinUntil([&] { return command_pub_.getNumSubscribers() > 0; }, 20.0))
        << "the bridge is not connected";
    ASSERT_TRUE(SpinUntil([&] { return !driver_.velocities().empty(); }, 20.0))
        << "the bridge sends nothing to the driver";
    // This test's stand-in driver is new: enable once the bridge has its
    // joint state (a loaded machine may take a while).
    ASSERT_TRUE(WaitHealthy("jaco_driver_bridge"))
        << LastDiagnostics("jaco_driver_bridge");
  }
  void TearDown() override {
    Enable(false);
    spinner_.stop();  // no callback of ours runs while members go
  }

  void SendCommand(const std::vector<double>& velocity) {
    oril_msgs::ActionCommand c;
    c.header.stamp = ros::Time::now();
    c.name = kJoints;
    c.velocity = velocity;
    command_pub_.publish(c);
  }
  // Commands at ~20 Hz until `done` or `timeout` [s].
  bool CommandUntil(const std::vector<double>& velocity,
                    const std::function<bool()>& done, double timeout) {
    const double end = Now() + timeout;
    while (Now() < end) {
      SendCommand(velocity);
      if (done()) return true;
      ros::WallDuration(0.05).sleep();
    }
    return done();
  }
  std::vector<KinovaStandIn::Velocity> Since(double wall) {
    std::vector<KinovaStandIn::Velocity> out;
    for (const auto& v : driver_.velocities()) {
      if (v.wall >= wall) out.push_back(v);
    }
    return out;
  }
  bool MovingSince(double wall) {
    for (const auto& v : Since(wall)) {
      if (!AllZero(v.deg)) return true;
    }
    return false;
  }
  bool Enable(bool on, std::string* message = nullptr) {
    ros::ServiceClient client =
        nh_.serviceClient<std_srvs::SetBool>("/jaco_driver_bridge/enable");
    if (!client.waitForExistence(ros::Duration(5.0))) return false;
    std_srvs::SetBool call;
    call.request.data = on;
    const bool ok = client.call(call) && call.response.success;
    if (message) *message = call.response.message;
    return ok;
  }
  // The next diagnostics of the bridge that satisfy `match`.
  bool DiagnosticsSay(
      const std::function<bool(const diagnostic_msgs::DiagnosticStatus&)>&
          match,
      double timeout, diagnostic_msgs::DiagnosticStatus* out) {
    return SpinUntil(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& s : diagnostics_) {
            if (match(s)) {
              *out = s;
              return true;
            }
          }
          diagnostics_.clear();
          return false;
        },
        timeout);
  }
  // Until the node `name`'s diagnostics are no ERROR (its driver there, a
  // fresh joint state, no refused command).
  bool WaitHealthy(const std::string& name) {
    diagnostic_msgs::DiagnosticStatus s;
    return DiagnosticsSay(
        [&](const auto& d) {
          return d.name.rfind(name + ":", 0) == 0 &&
                 d.level != diagnostic_msgs::DiagnosticStatus::ERROR;
        },
        20.0, &s);
  }
  // The latest diagnostics message of the node `name`, for failures.
  std::string LastDiagnostics(const std::string& name) {
    diagnostic_msgs::DiagnosticStatus s;
    DiagnosticsSay(
        [&](const auto& d) { return d.name.find(name) != std::string::npos; },
        3.0, &s);
    return s.message;
  }
  static std::string Value(const diagnostic_msgs::DiagnosticStatus& s,
                           const std::string& key) {
    for (const auto& kv : s.values) {
      if (kv.key == key) return kv.value;
    }
    return "";
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  KinovaStandIn driver_{nh_, kDriver};
  ros::Publisher command_pub_;
  ros::Subscriber diagnostics_sub_;
  std::mutex mutex_;
  std::vector<diagnostic_msgs::DiagnosticStatus> diagnostics_;
};

const std::vector<double> kSlow = {0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0, 0, 0};

// First in this file: the bridge has just started.
TEST_F(Driver, NoMotionBeforeEnable) {
  const double start = Now();
  CommandUntil(
      kSlow, [] { return false; }, 1.0);
  const auto sent = Since(start);
  EXPECT_GT(sent.size(), 10u) << "zeros are sent, not silence";
  for (const auto& v : sent) ASSERT_TRUE(AllZero(v.deg)) << "moved disabled";
  diagnostic_msgs::DiagnosticStatus s;
  EXPECT_TRUE(DiagnosticsSay(
      [](const auto& d) { return d.message.find("disabled") == 0; }, 10.0, &s));
  EXPECT_EQ(driver_.calls().start, 0) << "in/start before any enable";
}

// A command the bridge took while disabled is not carried over: after
// enable, only a new command moves the arm.
TEST_F(Driver, ACommandFromBeforeEnableDoesNotMoveTheArm) {
  SendCommand(kSlow);
  ros::WallDuration(0.02).sleep();  // taken by the bridge, still fresh
  ASSERT_TRUE(Enable(true));
  const double enabled = Now();
  ros::WallDuration(0.5).sleep();  // no command since
  const auto sent = Since(enabled);
  EXPECT_GT(sent.size(), 10u);
  for (const auto& v : sent) {
    ASSERT_TRUE(AllZero(v.deg)) << "a command from before enable moved it";
  }
}

TEST_F(Driver, JointVelocityInDegreesHeldBetweenUpdatesThenLatchedWhenStale) {
  ASSERT_TRUE(Enable(true));
  EXPECT_EQ(driver_.calls().start, 1) << "enable calls in/start";
  // Within the driver's limits (10 deg/s = 0.17 rad/s joints 1-3).
  const std::vector<double> rad = {0.1,   -0.15, 0.12, -0.3, 0.2,
                                   -0.25, 0.0,   0.0,  0.0};
  // A policy at 20 Hz for 2 s: the bridge re-sends it at its driver rate.
  const double start = Now();
  double stopped = start;  // when the last command went out
  size_t sent_in_window = 0;
  while (Now() - start < 2.0) {
    stopped = Now();
    SendCommand(rad);
    sent_in_window += stopped >= start + 0.5;
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_TRUE(SpinUntil(
      [&] {
        const auto v = driver_.velocities();
        return !v.empty() && v.back().wall > stopped + kCommandTimeout + 0.2;
      },
      5.0));
  ASSERT_FALSE(driver_.velocity_types().empty());
  EXPECT_EQ(driver_.velocity_types().front(),
            std::string("kinova_msgs/JointVelocity ") + kVelocityMd5);
  size_t in_window = 0, moving = 0;
  for (const auto& v : Since(start + 0.5)) {
    if (v.wall > stopped) break;
    ++in_window;
    if (AllZero(v.deg)) continue;
    ++moving;
    for (size_t j = 0; j < 6; ++j) {
      EXPECT_NEAR(v.deg[j], rad[j] * kDegPerRad, 1e-3) << "joint" << j + 1;
    }
    EXPECT_EQ(v.deg[6], 0.0f) << "joint7: the j2n6s300 has 6 arm joints";
  }
  const double rate = in_window / (stopped - start - 0.5);
  std::printf("[ driver ] %.1f Hz (%zu messages, %zu moving, %zu commands)\n",
              rate, in_window, moving, sent_in_window);
  EXPECT_GT(in_window, sent_in_window) << "not re-sent between updates";
  EXPECT_GE(moving, in_window - 2) << "the command is held between updates";
  // Held until the timeout, then zeros, and the stale commander is a fault
  // that calls in/stop.
  double first_zero = 0.0;
  for (const auto& v : Since(stopped)) {
    if (AllZero(v.deg)) {
      if (first_zero == 0.0) first_zero = v.wall;
    } else {
      EXPECT_EQ(first_zero, 0.0) << "moving again after a zero";
    }
  }
  ASSERT_GT(first_zero, 0.0) << "no zero after the policy stopped";
  const double delay = first_zero - stopped;
  std::printf("[ driver ] first zero %.1f ms after the last command\n",
              delay * 1e3);
  EXPECT_GE(delay, kCommandTimeout - 2 * kDriverPeriod)
      << "the command was not held";
  EXPECT_TRUE(SpinUntil([&] { return driver_.calls().stop >= 1; }, 5.0))
      << "a latched fault calls in/stop";
  // Commands again: still zeros (latched) until enable.
  const double again = Now();
  CommandUntil(
      rad, [] { return false; }, 0.5);
  EXPECT_FALSE(MovingSince(again)) << "a stale fault cleared itself";
  ASSERT_TRUE(Enable(true));
  const double enabled = Now();
  EXPECT_TRUE(CommandUntil(
      rad, [&] { return MovingSince(enabled); }, 10.0));
}

TEST_F(Driver, DisableCallsStopAndSendsZerosAtOnce) {
  ASSERT_TRUE(Enable(true));
  const double on = Now();
  ASSERT_TRUE(CommandUntil(
      kSlow, [&] { return MovingSince(on); }, 10.0));
  const int stops = driver_.calls().stop;
  const int cancels = driver_.calls().cancel;
  std::string message;
  ASSERT_TRUE(Enable(false, &message));
  EXPECT_EQ(driver_.calls().stop, stops + 1) << "disable calls in/stop";
  EXPECT_TRUE(driver_.stopped());
  EXPECT_TRUE(SpinUntil([&] { return driver_.calls().cancel > cancels; }, 5.0))
      << "finger goals cancelled on disable";
  // The service answered after the bridge switched: a message sent from
  // here on is zero.
  const double off = Now() + 2 * kDriverPeriod;
  CommandUntil(
      kSlow, [] { return false; }, 0.5);
  const auto after = Since(off);
  EXPECT_GT(after.size(), 10u);
  for (const auto& v : after)
    EXPECT_TRUE(AllZero(v.deg)) << "disabled but moving";
}

TEST_F(Driver, HugeCommandsAreClampedNonFiniteOnesLatch) {
  ASSERT_TRUE(Enable(true));
  const double on = Now();
  const std::vector<double> huge = {1e6, -1e6, 1e6, -1e6, 1e6, -1e6, 0, 0, 0};
  ASSERT_TRUE(CommandUntil(
      huge, [&] { return MovingSince(on); }, 10.0));
  for (const auto& v : Since(on)) {
    if (AllZero(v.deg)) continue;
    for (size_t j = 0; j < 6; ++j) {
      EXPECT_FLOAT_EQ(std::abs(v.deg[j]), kMaxDeg[j]) << "joint " << j + 1;
    }
  }
  // A NaN: refused, latched, in/stop.
  const int stops = driver_.calls().stop;
  std::vector<double> nan = kSlow;
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  SendCommand(nan);
  ASSERT_TRUE(SpinUntil([&] { return driver_.calls().stop > stops; }, 5.0));
  const double latched = Now() + 2 * kDriverPeriod;
  CommandUntil(
      kSlow, [] { return false; }, 0.5);
  EXPECT_FALSE(MovingSince(latched)) << "a NaN fault cleared itself";
  diagnostic_msgs::DiagnosticStatus s;
  EXPECT_TRUE(DiagnosticsSay(
      [](const auto& d) {
        return d.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
               d.message.find("non-finite") != std::string::npos;
      },
      10.0, &s));
}

TEST_F(Driver, AStepPastAJointLimitStopsAndLatches) {
  // Joint 2 just below its upper limit (deploy_jaco.yaml: 313 deg).
  std::array<double, 6> q = KinovaStandIn::kHome;
  q[1] = 313.0 / kDegPerRad - 0.01;
  driver_.SetJointPositions(q);
  ros::WallDuration(0.2).sleep();  // a joint state with it
  ASSERT_TRUE(Enable(true));
  const int stops = driver_.calls().stop;
  // Inward first: allowed.
  const double on = Now();
  ASSERT_TRUE(CommandUntil(
      {0, -0.1, 0, 0, 0, 0, 0, 0, 0}, [&] { return MovingSince(on); }, 10.0));
  driver_.SetJointPositions(q);
  CommandUntil(
      std::vector<double>(9, 0.0), [] { return false; }, 0.2);
  // Outward: stopped and latched.
  ASSERT_TRUE(CommandUntil(
      {0, 0.1, 0, 0, 0, 0, 0, 0, 0},
      [&] { return driver_.calls().stop > stops; }, 10.0));
  diagnostic_msgs::DiagnosticStatus s;
  EXPECT_TRUE(DiagnosticsSay(
      [](const auto& d) {
        return d.message.find("joint-position limit") != std::string::npos &&
               d.message.find("joint 2") != std::string::npos;
      },
      10.0, &s));
  EXPECT_LT(driver_.joint_positions()[1], 313.0 / kDegPerRad)
      << "the arm passed the limit";
  driver_.SetJointPositions(KinovaStandIn::kHome);
}

TEST_F(Driver, TheToolStopsAboveTheTable) {
  ASSERT_TRUE(Enable(true));
  const double on = Now();
  ASSERT_TRUE(CommandUntil(
      kSlow, [&] { return MovingSince(on); }, 10.0));
  const int stops = driver_.calls().stop;
  // The tool descends toward the table plane (deploy_jaco.yaml table_z)
  // from where it is (0.4 m).
  const double start = Now();
  ASSERT_TRUE(CommandUntil(
      kSlow,
      [&] {
        const double z = 0.4 - 0.5 * (Now() - start);  // 0.5 m/s down
        driver_.SetToolPosition({0.2, -0.3, std::max(z, 0.0)});
        return driver_.calls().stop > stops;
      },
      10.0));
  diagnostic_msgs::DiagnosticStatus s;
  EXPECT_TRUE(DiagnosticsSay(
      [](const auto& d) {
        return d.message.find("table plane") != std::string::npos;
      },
      10.0, &s))
      << "the fault names the table";
  driver_.SetToolPosition({0.2, -0.3, 0.4});
}

TEST_F(Driver, CommandsFromAnotherPublisherAreRefusedAndCounted) {
  ASSERT_TRUE(Enable(true));
  const pid_t stray = Spawn(
      {g_self, "--publish-as", "stray_commander", "__name:=stray_commander"});
  const double start = Now();
  diagnostic_msgs::DiagnosticStatus s;
  const bool seen = DiagnosticsSay(
      [](const auto& d) {
        return d.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
               d.message.find("/stray_commander refused") != std::string::npos;
      },
      20.0, &s);
  int status = 0;
  ASSERT_TRUE(Reap(stray, &status));
  ASSERT_TRUE(seen) << "no ERROR naming the stray publisher";
  EXPECT_NE(Value(s, "commands refused (other publisher)"), "0");
  EXPECT_FALSE(MovingSince(start)) << "a stray node moved the arm";
}

TEST_F(Driver, FingerVelocitiesBecomeClampedPositionGoals) {
  driver_.SetFingerTurns({2000, 2000, 2000});
  ros::WallDuration(0.2).sleep();
  ASSERT_TRUE(Enable(true));  // re-syncs the target to the measured fingers
  const size_t before = driver_.finger_goals().size();
  // Close at 1 rad/s (~4570 turns/s) for 1.5 s: the goal climbs, then stops
  // at the driver's closed position.
  const double start = Now();
  while (Now() - start < 1.5) {
    SendCommand({0, 0, 0, 0, 0, 0, 1.0, 1.0, 1.0});
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.3).sleep();
  std::vector<std::array<float, 3>> goals = driver_.finger_goals();
  goals.erase(goals.begin(), goals.begin() + static_cast<long>(before));
  ASSERT_GE(goals.size(), 3u) << "finger goals";
  EXPECT_EQ(driver_.finger_goal_types().front(),
            std::string("kinova_msgs/SetFingersPositionActionGoal ") +
                kFingerGoalMd5);
  EXPECT_GT(goals.front()[0], 2000.0f) << "starts from the measured position";
  for (size_t i = 1; i < goals.size(); ++i) {
    EXPECT_GE(goals[i][0], goals[i - 1][0]) << "closing: goals only climb";
    for (float f : goals[i]) EXPECT_LE(f, 6400.0f) << "clamped to closed";
  }
  EXPECT_FLOAT_EQ(goals.back()[0], 6400.0f);
  const size_t settled = driver_.finger_goals().size();
  const double hold = Now();
  while (Now() - hold < 0.5) {
    SendCommand({0, 0, 0, 0, 0, 0, 1.0, 1.0, 1.0});
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(driver_.finger_goals().size(), settled)
      << "a goal although nothing moved";
  EXPECT_LE(goals.size(), 1.5 / 0.1 + 2) << "at most one goal per 0.1 s";
  // The bridge follows its latest goal to its result (actionlib's client
  // of the stand-in's actionlib server).
  diagnostic_msgs::DiagnosticStatus s;
  EXPECT_TRUE(DiagnosticsSay(
      [](const auto& d) {
        return Value(d, "finger goal status") == "SUCCEEDED" &&
               Value(d, "finger action server") == "connected";
      },
      10.0, &s))
      << Value(s, "finger goal status");
  driver_.SetFingerTurns({0, 0, 0});
}

// A bridge whose driver is not there says so, each reason by name.
TEST_F(Driver, WithoutADriverTheDiagnosticsNameEachReason) {
  const pid_t pid =
      Spawn({ORIL_JACO_BRIDGE_PATH, "__name:=lonely_bridge",
             "_driver:=absent_driver", "_driver_services:=false"});
  diagnostic_msgs::DiagnosticStatus s;
  const bool seen = DiagnosticsSay(
      [](const auto& d) { return d.name.rfind("lonely_bridge:", 0) == 0; },
      20.0, &s);
  int status = 0;
  ASSERT_TRUE(Reap(pid, &status));
  ASSERT_TRUE(seen) << "no diagnostics from the second bridge";
  EXPECT_EQ(s.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  for (const char* reason :
       {"driver not subscribed to /absent_driver/in/joint_velocity",
        "joint state stale on /absent_driver/out/joint_state",
        "finger action server not connected on "
        "/absent_driver/fingers_action/finger_positions"}) {
    EXPECT_NE(s.message.find(reason), std::string::npos)
        << reason << " not in: " << s.message;
  }
  EXPECT_EQ(Value(s, "finger action server"), "not connected");
}

// A second bridge under another driver namespace, with a Joy deadman:
// released -> zeros, without a latch; pressed again -> moving. Then Ctrl-C:
// its last messages to that driver are zeros.
TEST_F(Driver, DeadmanReleasedHoldsAndShutdownEndsWithZeros) {
  KinovaStandIn other(nh_, "deadman_driver");
  ros::Publisher joy = nh_.advertise<sensor_msgs::Joy>("deadman_joy", 10);
  const pid_t pid = Spawn({ORIL_JACO_BRIDGE_PATH, "__name:=deadman_bridge",
                           "_driver:=deadman_driver",
                           "_commander:=" + ros::this_node::getName(),
                           "_deadman/type:=joy", "_deadman/topic:=deadman_joy",
                           "_deadman/button:=4", "_deadman/timeout:=1.0"});
  ASSERT_TRUE(SpinUntil(
      [&] {
        return !other.velocities().empty() && joy.getNumSubscribers() > 0;
      },
      20.0));
  std::atomic<bool> pressed{true}, publishing{true};
  std::thread joystick;
  bool reaped = false;
  // However the test ends: the joystick stops, the second bridge goes.
  struct Cleanup {
    std::function<void()> run;
    ~Cleanup() { run(); }
  } cleanup{[&] {
    publishing = false;
    if (joystick.joinable()) joystick.join();
    int ignored = 0;
    if (!reaped) Reap(pid, &ignored);
  }};
  joystick = std::thread([&] {
    while (publishing) {
      sensor_msgs::Joy j;
      j.header.stamp = ros::Time::now();
      j.buttons.assign(8, 0);
      j.buttons[4] = pressed ? 1 : 0;
      joy.publish(j);
      ros::WallDuration(0.02).sleep();
    }
  });
  ros::ServiceClient enable =
      nh_.serviceClient<std_srvs::SetBool>("/deadman_bridge/enable");
  ASSERT_TRUE(enable.waitForExistence(ros::Duration(10.0)));
  ASSERT_TRUE(WaitHealthy("deadman_bridge"))
      << LastDiagnostics("deadman_bridge");
  std_srvs::SetBool on;
  on.request.data = true;
  ASSERT_TRUE(enable.call(on) && on.response.success) << on.response.message;
  const auto moving_since = [&](double wall) {
    for (const auto& v : other.velocities()) {
      if (v.wall >= wall && !AllZero(v.deg)) return true;
    }
    return false;
  };
  const double held = Now();
  ASSERT_TRUE(CommandUntil(
      kSlow, [&] { return moving_since(held); }, 10.0))
      << "never moved: " << LastDiagnostics("deadman_bridge");
  // Release: a zero arrives, and only zeros after it while released.
  pressed = false;
  const double released = Now();
  double first_zero = 0.0;
  EXPECT_TRUE(CommandUntil(
      kSlow,
      [&] {
        for (const auto& v : other.velocities()) {
          if (v.wall >= released && AllZero(v.deg)) {
            first_zero = v.wall;
            return true;
          }
        }
        return false;
      },
      10.0));
  CommandUntil(
      kSlow, [] { return false; }, 0.5);
  for (const auto& v : other.velocities()) {
    if (v.wall > first_zero) {
      EXPECT_TRUE(AllZero(v.deg)) << "moving released";
    }
  }
  std::printf("[ deadman ] first zero %.1f ms after the release was sent\n",
              (first_zero - released) * 1e3);
  // Pressed again: motion without a new enable (hold to run).
  pressed = true;
  const double again = Now();
  EXPECT_TRUE(CommandUntil(
      kSlow, [&] { return moving_since(again); }, 10.0));
  // Ctrl-C while moving: the last word is zero.
  SendCommand(kSlow);
  int status = 0;
  ASSERT_TRUE(Reap(pid, &status));
  reaped = true;
  publishing = false;
  joystick.join();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ros::WallDuration(0.2).sleep();  // the last messages in flight
  const auto all = other.velocities();
  ASSERT_FALSE(all.empty());
  size_t trailing_zeros = 0;
  for (auto it = all.rbegin(); it != all.rend() && AllZero(it->deg); ++it) {
    ++trailing_zeros;
  }
  EXPECT_GE(trailing_zeros, 5u) << "the last word was a motion";
}

// --publish-as <name>: commands at 20 Hz until SIGINT, as another node.
int PublishAs(int argc, char** argv) {
  ros::init(argc, argv, "stray");
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<oril_msgs::ActionCommand>("command", 10);
  while (ros::ok()) {
    oril_msgs::ActionCommand c;
    c.header.stamp = ros::Time::now();
    c.name = kJoints;
    c.velocity = kSlow;
    pub.publish(c);
    ros::WallDuration(0.05).sleep();
  }
  pub.shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  g_self = argv[0];
  if (argc > 1 && std::string(argv[1]) == "--publish-as") {
    return PublishAs(argc, argv);
  }
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "jaco_driver_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
