// rostest: this test plays the kinova-ros driver of a j2n6s300 against the
// real jaco_driver_bridge node (launched by the .test file). It subscribes
// as the driver would, checks the type names and md5sums as constants
// (the kinova-ros driver's JointVelocity interface, oril_learning/README.md),
// the units (deg/s), the 100 Hz re-send and its hold, zeros within two driver
// periods after the command timeout, the enable switch, and the finger-position
// goals.
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <sys/wait.h>
#include <topic_tools/shape_shifter.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace {

constexpr char kVelocityTopic[] = "/j2n6s300_driver/in/joint_velocity";
constexpr char kFingerGoalTopic[] =
    "/j2n6s300_driver/fingers_action/finger_positions/goal";
constexpr char kJointStateTopic[] = "/j2n6s300_driver/out/joint_state";
// The driver's types, as kinova-ros generates them.
constexpr char kVelocityMd5[] = "bf16c4e5154848a0767d1aaab0a4796b";
constexpr char kFingerGoalMd5[] = "03a27b43057751da237ef6f97e30dbf9";
constexpr double kDriverRate = 100.0;     // [Hz]
constexpr double kCommandTimeout = 0.15;  // the bridge's default [s]
constexpr double kDriverPeriod = 1.0 / kDriverRate;
constexpr double kRadPerTurn = 1.4 / 6400.0;
constexpr double kDegPerRad = 180.0 / M_PI;

const std::vector<std::string> kJoints = {
    "j2n6s300_joint_1",        "j2n6s300_joint_2",
    "j2n6s300_joint_3",        "j2n6s300_joint_4",
    "j2n6s300_joint_5",        "j2n6s300_joint_6",
    "j2n6s300_joint_finger_1", "j2n6s300_joint_finger_2",
    "j2n6s300_joint_finger_3"};

double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool SpinUntil(const std::function<bool()>& done, double timeout) {
  const double end = Now() + timeout;
  while (Now() < end) {
    if (done()) return true;
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

std::vector<float> Floats(const uint8_t* data, size_t count) {
  std::vector<float> out(count);
  std::memcpy(out.data(), data, count * sizeof(float));
  return out;
}

struct Velocity {
  double wall;
  std::vector<float> deg;  // joint1..joint7
};

class Driver : public ::testing::Test {
 protected:
  void SetUp() override {
    velocity_sub_ = nh_.subscribe<topic_tools::ShapeShifter>(
        kVelocityTopic, 1000,
        [this](const topic_tools::ShapeShifter::ConstPtr& m) {
          std::vector<uint8_t> bytes(m->size());
          ros::serialization::OStream stream(bytes.data(), bytes.size());
          m->write(stream);
          std::lock_guard<std::mutex> lock(mutex_);
          types_.push_back(m->getDataType() + " " + m->getMD5Sum());
          if (bytes.size() == 7 * sizeof(float)) {
            velocities_.push_back({Now(), Floats(bytes.data(), 7)});
          }
        });
    goal_sub_ = nh_.subscribe<topic_tools::ShapeShifter>(
        kFingerGoalTopic, 100,
        [this](const topic_tools::ShapeShifter::ConstPtr& m) {
          std::vector<uint8_t> bytes(m->size());
          ros::serialization::OStream stream(bytes.data(), bytes.size());
          m->write(stream);
          std::lock_guard<std::mutex> lock(mutex_);
          goal_types_.push_back(m->getDataType() + " " + m->getMD5Sum());
          // The goal ends with FingerPosition: 3 float32.
          if (bytes.size() >= 3 * sizeof(float)) {
            goals_.push_back(
                Floats(bytes.data() + bytes.size() - 3 * sizeof(float), 3));
          }
        });
    command_pub_ = nh_.advertise<oril_msgs::ActionCommand>("command", 10);
    joint_state_pub_ =
        nh_.advertise<sensor_msgs::JointState>(kJointStateTopic, 10, true);
    spinner_.start();
    ASSERT_TRUE(SpinUntil(
        [&] {
          return velocity_sub_.getNumPublishers() > 0 &&
                 goal_sub_.getNumPublishers() > 0 &&
                 command_pub_.getNumSubscribers() > 0 &&
                 joint_state_pub_.getNumSubscribers() > 0;
        },
        20.0))
        << "the bridge is not connected";
  }

  void SendCommand(const std::vector<double>& velocity) {
    oril_msgs::ActionCommand c;
    c.header.stamp = ros::Time::now();
    c.name = kJoints;
    c.velocity = velocity;
    command_pub_.publish(c);
  }
  std::vector<Velocity> Velocities() {
    std::lock_guard<std::mutex> lock(mutex_);
    return velocities_;
  }
  std::vector<std::vector<float>> Goals() {
    std::lock_guard<std::mutex> lock(mutex_);
    return goals_;
  }
  bool Enable(bool on) {
    ros::ServiceClient client =
        nh_.serviceClient<std_srvs::SetBool>("/jaco_driver_bridge/enable");
    if (!client.waitForExistence(ros::Duration(5.0))) return false;
    std_srvs::SetBool call;
    call.request.data = on;
    return client.call(call) && call.response.success;
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{1};
  ros::Subscriber velocity_sub_, goal_sub_;
  ros::Publisher command_pub_, joint_state_pub_;
  std::mutex mutex_;
  std::vector<std::string> types_, goal_types_;
  std::vector<Velocity> velocities_;
  std::vector<std::vector<float>> goals_;
};

bool AllZero(const std::vector<float>& v) {
  for (float x : v) {
    if (x != 0.0f) return false;
  }
  return true;
}

TEST_F(Driver, JointVelocityInDegreesHeldBetweenUpdatesThenZeroWhenStale) {
  const std::vector<double> rad = {0.1,  -0.2, 0.3, -0.4, 0.5,
                                   -0.6, 0.0,  0.0, 0.0};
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
        const auto v = Velocities();
        return !v.empty() && v.back().wall > stopped + kCommandTimeout + 0.2;
      },
      5.0));
  const std::vector<Velocity> all = Velocities();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_FALSE(types_.empty());
    EXPECT_EQ(types_.front(),
              std::string("kinova_msgs/JointVelocity ") + kVelocityMd5);
  }
  // Rate over the 2 s of commands (the first 0.5 s left out: connection).
  size_t in_window = 0;
  size_t moving = 0;
  for (const Velocity& v : all) {
    if (v.wall < start + 0.5 || v.wall > stopped) continue;
    ++in_window;
    if (AllZero(v.deg)) continue;
    ++moving;
    for (size_t j = 0; j < 6; ++j) {
      EXPECT_NEAR(v.deg[j], rad[j] * kDegPerRad, 1e-3) << "joint" << j + 1;
    }
    EXPECT_EQ(v.deg[6], 0.0f) << "joint7: the j2n6s300 has 6 arm joints";
  }
  // The rate itself depends on the machine's load: printed, not asserted.
  // What the driver relies on: the command is re-sent between the policy's
  // updates, so it sees more messages than the policy sent.
  const double rate = in_window / (stopped - start - 0.5);
  std::printf(
      "[ driver ] %.1f Hz (%zu messages, %zu moving, %zu policy "
      "commands)\n",
      rate, in_window, moving, sent_in_window);
  EXPECT_GT(in_window, sent_in_window) << "not re-sent between updates";
  EXPECT_GE(moving, in_window - 2) << "the command is held between updates";
  // Held until the timeout, zeros within two driver periods after it.
  double first_zero = 0.0;
  for (const Velocity& v : all) {
    if (v.wall <= stopped) continue;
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
  EXPECT_LE(delay, kCommandTimeout + 2 * kDriverPeriod + 0.05);
  // And zeros keep coming (the arm must be told, not left to its buffer).
  size_t zeros_after = 0;
  for (const Velocity& v : all) zeros_after += v.wall > first_zero;
  EXPECT_GE(zeros_after, 10u);
}

TEST_F(Driver, DisableSendsZerosAtOnce) {
  ASSERT_TRUE(Enable(false));
  const double off = Now();
  while (Now() - off < 0.5) {
    SendCommand({0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.0, 0.0, 0.0});
    ros::WallDuration(0.05).sleep();
  }
  size_t seen = 0;
  for (const Velocity& v : Velocities()) {
    if (v.wall < off + 2 * kDriverPeriod) continue;
    ++seen;
    EXPECT_TRUE(AllZero(v.deg)) << "disabled but moving";
  }
  EXPECT_GT(seen, 20u);
  ASSERT_TRUE(Enable(true));
}

TEST_F(Driver, FingerVelocitiesBecomeClampedPositionGoals) {
  // The driver reports the fingers at 2000 turns (in rad, as it does).
  sensor_msgs::JointState state;
  state.header.stamp = ros::Time::now();
  state.name = kJoints;
  state.position.assign(kJoints.size(), 0.0);
  for (size_t f = 6; f < 9; ++f) state.position[f] = 2000 * kRadPerTurn;
  state.velocity.assign(kJoints.size(), 0.0);  // the driver sends 0
  joint_state_pub_.publish(state);
  ros::WallDuration(0.3).sleep();
  // Close at 1 rad/s (~4570 turns/s) for 1.5 s: the goal climbs, then stops
  // at the driver's closed position.
  const double start = Now();
  while (Now() - start < 1.5) {
    SendCommand({0, 0, 0, 0, 0, 0, 1.0, 1.0, 1.0});
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.3).sleep();
  const std::vector<std::vector<float>> goals = Goals();
  ASSERT_GE(goals.size(), 3u) << "finger goals";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(goal_types_.front(),
              std::string("kinova_msgs/SetFingersPositionActionGoal ") +
                  kFingerGoalMd5);
  }
  EXPECT_GT(goals.front()[0], 2000.0f) << "starts from the measured position";
  for (size_t i = 1; i < goals.size(); ++i) {
    EXPECT_GE(goals[i][0], goals[i - 1][0]) << "closing: goals only climb";
    for (float f : goals[i]) EXPECT_LE(f, 6400.0f) << "clamped to closed";
  }
  EXPECT_FLOAT_EQ(goals.back()[0], 6400.0f);
  // Goals only while the target moves: none more once it is clamped.
  const size_t settled = Goals().size();
  const double hold = Now();
  while (Now() - hold < 0.5) {
    SendCommand({0, 0, 0, 0, 0, 0, 1.0, 1.0, 1.0});
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(Goals().size(), settled) << "a goal although nothing moved";
  // Rate-limited: at most one goal per 0.1 s over the closing.
  EXPECT_LE(goals.size(), 1.5 / 0.1 + 2);
}

// Ctrl-C on the bridge: its last messages to the driver are zeros, so
// neither the last command nor the arm's buffer keeps the arm moving.
TEST_F(Driver, ShutdownEndsWithZeros) {
  std::vector<std::vector<float>> received;
  std::mutex received_mutex;
  ros::Subscriber other = nh_.subscribe<topic_tools::ShapeShifter>(
      "/stop_test_driver/in/joint_velocity", 1000,
      [&](const topic_tools::ShapeShifter::ConstPtr& m) {
        std::vector<uint8_t> bytes(m->size());
        ros::serialization::OStream stream(bytes.data(), bytes.size());
        m->write(stream);
        if (bytes.size() != 7 * sizeof(float)) return;
        std::lock_guard<std::mutex> lock(received_mutex);
        received.push_back(Floats(bytes.data(), 7));
      });
  const pid_t pid = fork();
  if (pid == 0) {
    execl(ORIL_JACO_BRIDGE_PATH, ORIL_JACO_BRIDGE_PATH,
          "__name:=stop_test_bridge", "_driver:=stop_test_driver",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_TRUE(SpinUntil([&] { return other.getNumPublishers() > 0; }, 20.0));
  const auto moving = [&] {
    std::lock_guard<std::mutex> lock(received_mutex);
    return !received.empty() && !AllZero(received.back());
  };
  const double start = Now();
  while (Now() - start < 10.0 && !moving()) {
    SendCommand({0.2, 0, 0, 0, 0, 0, 0, 0, 0});
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_TRUE(moving()) << "the second bridge never moved";
  SendCommand({0.2, 0, 0, 0, 0, 0, 0, 0, 0});  // fresh when the signal comes
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_TRUE(
      SpinUntil([&] { return waitpid(pid, &status, WNOHANG) == pid; }, 10.0));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ros::WallDuration(0.2).sleep();  // the last messages in flight
  std::lock_guard<std::mutex> lock(received_mutex);
  ASSERT_FALSE(received.empty());
  EXPECT_TRUE(AllZero(received.back())) << "the last word was a motion";
  size_t trailing_zeros = 0;
  for (auto it = received.rbegin(); it != received.rend() && AllZero(*it);
       ++it) {
    ++trailing_zeros;
  }
  EXPECT_GE(trailing_zeros, 5u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "jaco_driver_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
