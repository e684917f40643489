// The policy node against the live simulator (launched by the .test file):
// a tiny policy is trained here, in the fixture, on bags shaped like the
// simulator's lift task (9 Jaco joints, one object pose, tf to tool_frame),
// then the node binary is started as a child process per case, with the
// parameters and remappings the case needs, and its `command` is checked.
// Cases named Lockstep* need the lockstep simulator, Realtime* the real-time
// one; each .test file selects its cases with --gtest_filter.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr double kRate = 20.0;            // node rate [Hz]
constexpr double kPeriod = 1.0 / kRate;   // [s]
constexpr double kStaleTimeout = 0.1;     // node ~observation_timeout [s]
constexpr double kStartupTimeout = 30.0;  // node load + first command [s]
constexpr int kTrainSteps = 50;
constexpr int kBagSteps = 40;  // control steps per synthetic episode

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

// Spins until `done` or `timeout` [s, wall]; true when done.
bool SpinUntil(const std::function<bool()>& done, double timeout) {
  const double end = Now() + timeout;
  while (Now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.002).sleep();
  }
  ros::spinOnce();
  return done();
}

// Spins for `duration` [s, wall].
void SpinFor(double duration) {
  SpinUntil([] { return false; }, duration);
}

// One synthetic episode in the simulator's layout; actions vary with the
// step so the policy learns non-zero velocities.
void WriteEpisode(const std::string& path, const std::string& id,
                  const std::string& source, double phase) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const double start = 10.0;
  oril_msgs::EpisodeEvent event;
  event.header.stamp = ros::Time(start);
  event.episode_id = id;
  event.task = "lift";
  event.source = source;
  event.event = oril_msgs::EpisodeEvent::START;
  bag.write("/episode", event.header.stamp, event);
  for (int k = 0; k < kBagSteps; ++k) {
    const ros::Time t(start + k * 0.05);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped tool;
    tool.header.stamp = t;
    tool.header.frame_id = "base_link";
    tool.child_frame_id = "tool_frame";
    tool.transform.translation.x = 0.3 + 0.001 * k;
    tool.transform.translation.z = 0.4;
    tool.transform.rotation.w = 1.0;
    tf.transforms.push_back(tool);
    bag.write("/tf", t, tf);
    geometry_msgs::PoseArray poses;
    poses.header.stamp = t;
    poses.header.frame_id = "world";
    geometry_msgs::Pose cube;
    cube.position.x = 0.5;
    cube.position.z = 0.02;
    cube.orientation.w = 1.0;
    poses.poses.push_back(cube);
    bag.write("/object_poses", t, poses);
    sensor_msgs::JointState js;
    js.header.stamp = t;
    js.name = kJoints;
    for (size_t j = 0; j < kJoints.size(); ++j) {
      js.position.push_back(3.0 + 0.01 * k + 0.1 * j);
      js.velocity.push_back(0.05 * std::sin(k * 0.3 + j));
    }
    bag.write("/joint_states", t, js);
    oril_msgs::ActionCommand command;
    command.header.stamp = t;
    command.name = kJoints;
    for (size_t j = 0; j < kJoints.size(); ++j) {
      command.velocity.push_back(0.2 + 0.1 * std::sin(k * 0.2 + j + phase));
    }
    bag.write("/command", t + ros::Duration(0.001), command);
  }
  event.event = oril_msgs::EpisodeEvent::END;
  event.header.stamp = ros::Time(start + kBagSteps * 0.05);
  bag.write("/episode", event.header.stamp, event);
}

std::string g_policy;  // artifact trained once for every case
std::string g_dir;

void TrainTinyPolicy() {
  char pattern[] = "/tmp/oril_policy_node_test_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  g_dir = pattern;
  fs::create_directories(g_dir + "/demos");
  fs::create_directories(g_dir + "/bags");
  WriteEpisode(g_dir + "/demos/d0.bag", "d0", "scripted/expert", 0.0);
  WriteEpisode(g_dir + "/demos/d1.bag", "d1", "scripted/expert", 0.1);
  WriteEpisode(g_dir + "/bags/u0.bag", "u0", "scripted/random", 2.0);
  WriteEpisode(g_dir + "/bags/u1.bag", "u1", "scripted/random", 3.0);
  std::ofstream(g_dir + "/dataset.yaml")
      << "demonstrations: {bags: [demos/*.bag]}\n"
         "unlabeled: {bags: [bags/*.bag]}\n"
         "observation:\n"
         "  proprio:\n"
         "    topic: joint_states\n"
         "    joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,"
         " j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,"
         " j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,"
         " j2n6s300_joint_finger_3]\n"
         "    fields: [position, velocity]\n"
         "  vectors: [{key: object_poses, topic: object_poses, type: "
         "geometry_msgs/PoseArray}]\n"
         "  transforms: [{key: tool_pose, parent: base_link, child: "
         "tool_frame}]\n"
         "action:\n"
         "  topic: command\n"
         "  joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,"
         " j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,"
         " j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,"
         " j2n6s300_joint_finger_3]\n"
         "alignment_tolerance: 0.025\n"
         "reward_topic: \"\"\n";
  // Tiny networks: the cases check the node, not learning.
  std::ofstream(g_dir + "/train.yaml")
      << "dataset: " << g_dir
      << "/dataset.yaml\n"
         "agent:\n"
         "  agent: ORIL_P\n"
         "  seed: 1\n"
         "  network: {preset: cpu, state_embedding: 8, torso_width: 16,"
         " torso_blocks: 1, atoms: 11}\n"
         "  batch: {expert: 4, unlabeled_1: 4, unlabeled_2: 4, early: 2}\n"
         "training: {output_dir: "
      << g_dir << "/run, steps: " << kTrainSteps
      << ", log_every: 50, checkpoint_every: 50}\n"
         "annotate_bags: false\n";
  const std::string command = std::string(ORIL_TRAIN_PATH) + " -c " + g_dir +
                              "/train.yaml > " + g_dir + "/train.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0)
      << command << "\n"
      << std::ifstream(g_dir + "/train.log").rdbuf();
  g_policy = g_dir + "/run/policy";
  ASSERT_TRUE(fs::exists(g_policy + "/policy.json"));
  ASSERT_TRUE(fs::exists(g_policy + "/dataset.yaml"));
}

// The node as a child process; SIGINT and reaped on destruction.
class NodeProcess {
 public:
  // `lists`: private list parameters, set on the server before the start
  // (`_name:=[...]` on the command line would be a string).
  explicit NodeProcess(
      const std::vector<std::string>& args,
      const std::string& policy = g_policy,
      const std::map<std::string, std::vector<double>>& lists = {}) {
    // Private parameters of an earlier run stay on the server: clear them.
    ros::param::del("/policy_node");
    for (const auto& [name, values] : lists) {
      ros::param::set("/policy_node/" + name, values);
    }
    std::vector<std::string> all = {
        ORIL_POLICY_NODE_PATH, "__name:=policy_node", "_policy:=" + policy};
    all.insert(all.end(), args.begin(), args.end());
    pid_ = fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (std::string& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~NodeProcess() {
    if (pid_ <= 0) return;
    kill(pid_, SIGINT);
    for (int i = 0; i < 100; ++i) {  // up to 5 s
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      usleep(50000);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  bool alive() const { return waitpid(pid_, nullptr, WNOHANG) == 0; }
  // Exit status after the process ended within `timeout` [s], else -1.
  // Spins meanwhile, so whatever the process publishes before it exits
  // reaches the test's subscribers.
  int WaitExit(double timeout) {
    const double end = Now() + timeout;
    int status = 0;
    while (Now() < end) {
      ros::spinOnce();
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        SpinFor(0.2);  // messages still in flight
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      usleep(20000);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

bool AllZero(const oril_msgs::ActionCommand& c) {
  for (const double v : c.velocity) {
    if (v != 0.0) return false;
  }
  return true;
}

struct Received {
  double wall;
  oril_msgs::ActionCommand command;
};

class PolicyNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { TrainTinyPolicy(); }
  static void TearDownTestSuite() {
    if (!g_dir.empty()) fs::remove_all(g_dir);
  }

  void SetUp() override {
    ASSERT_FALSE(g_policy.empty());
    commands_sub_ = nh_.subscribe<oril_msgs::ActionCommand>(
        "command", 100, [this](const oril_msgs::ActionCommand::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back({Now(), *m});
        });
    joints_sub_ = nh_.subscribe<sensor_msgs::JointState>(
        "joint_states", 100,
        [this](const sensor_msgs::JointState::ConstPtr& m) {
          joint_stamps_.insert(m->header.stamp);
          if (relay_) relay_(*m);
        });
  }

  size_t Count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_.size();
  }
  std::vector<Received> Commands() {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }

  ros::NodeHandle nh_;
  ros::Subscriber commands_sub_, joints_sub_;
  std::mutex mutex_;
  std::vector<Received> commands_;
  std::set<ros::Time> joint_stamps_;
  std::function<void(const sensor_msgs::JointState&)> relay_;
};

TEST_F(PolicyNodeTest, LockstepAnswersEveryObservationOnce) {
  NodeProcess node({"_trigger:=observation"});
  constexpr size_t kWanted = 60;
  ASSERT_TRUE(SpinUntil([&] { return Count() >= kWanted; }, kStartupTimeout))
      << "commands: " << Count();
  const std::vector<Received> commands = Commands();
  // Let the last joint_states (another connection) arrive too.
  SpinUntil([] { return false; }, 0.3);
  std::map<ros::Time, std::vector<double>> answered;
  bool moving = false;
  for (size_t i = 0; i < commands.size(); ++i) {
    const oril_msgs::ActionCommand& c = commands[i].command;
    EXPECT_EQ(c.name, kJoints);
    EXPECT_TRUE(joint_stamps_.count(c.header.stamp))
        << "command " << i << " answers no observation";
    // A step the simulator re-sent gets the same command again, no new one.
    const auto [it, fresh] = answered.emplace(c.header.stamp, c.velocity);
    if (!fresh) {
      EXPECT_EQ(it->second, c.velocity)
          << "stamp answered twice differently: " << c.header.stamp;
    }
    moving = moving || !AllZero(c);
  }
  EXPECT_TRUE(moving) << "the policy only sent zeros";
  // The simulator's clock advanced once per command.
  EXPECT_GE(answered.size(), kWanted);
}

TEST_F(PolicyNodeTest, LockstepSpecMismatchIsRefusedClearlyWithZeros) {
  std::vector<std::string> fatals;
  ros::Subscriber log = nh_.subscribe<rosgraph_msgs::Log>(
      "/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& m) {
        if (m->level == rosgraph_msgs::Log::FATAL) fatals.push_back(m->msg);
      });
  // The simulator's joint_states with other names, on the node's input.
  ros::Publisher renamed =
      nh_.advertise<sensor_msgs::JointState>("renamed/joint_states", 10);
  relay_ = [&](const sensor_msgs::JointState& m) {
    sensor_msgs::JointState out = m;
    for (std::string& name : out.name) name = "other_" + name;
    renamed.publish(out);
  };
  NodeProcess node(
      {"_trigger:=observation", "joint_states:=renamed/joint_states"});
  ASSERT_TRUE(SpinUntil([&] { return !fatals.empty() && Count() >= 5; },
                        kStartupTimeout))
      << "fatal logs: " << fatals.size() << ", commands: " << Count();
  const std::string& why = fatals.front();
  EXPECT_NE(why.find("renamed/joint_states"), std::string::npos) << why;
  EXPECT_NE(why.find("expected joints [j2n6s300_joint_1"), std::string::npos)
      << why;
  EXPECT_NE(why.find("got names [other_j2n6s300_joint_1"), std::string::npos)
      << why;
  for (const Received& r : Commands()) {
    EXPECT_TRUE(AllZero(r.command)) << "a refused node sent a non-zero command";
  }
  EXPECT_TRUE(node.alive());
  relay_ = nullptr;
}

TEST_F(PolicyNodeTest, LockstepFramePrefixLooksUpTheRobotsFrames) {
  // The simulator's /tf and /tf_static as one robot of several publishes
  // them (the bridge's ~frame_prefix): every frame named robot_1/<frame>.
  const auto prefix = [](tf2_msgs::TFMessage out) {
    for (geometry_msgs::TransformStamped& t : out.transforms) {
      t.header.frame_id = "robot_1/" + t.header.frame_id;
      t.child_frame_id = "robot_1/" + t.child_frame_id;
    }
    return out;
  };
  ros::Publisher prefixed =
      nh_.advertise<tf2_msgs::TFMessage>("/prefixed_tf", 100);
  ros::Publisher prefixed_static = nh_.advertise<tf2_msgs::TFMessage>(
      "/prefixed_tf_static", 10, /*latch=*/true);
  ros::Subscriber tf = nh_.subscribe<tf2_msgs::TFMessage>(
      "/tf", 100, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
        prefixed.publish(prefix(*m));
      });
  ros::Subscriber tf_static = nh_.subscribe<tf2_msgs::TFMessage>(
      "/tf_static", 10, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
        prefixed_static.publish(prefix(*m));
      });
  NodeProcess node({"_trigger:=observation", "_frame_prefix:=robot_1",
                    "/tf:=/prefixed_tf", "/tf_static:=/prefixed_tf_static"});
  constexpr size_t kWanted = 30;
  ASSERT_TRUE(SpinUntil([&] { return Count() >= kWanted; }, kStartupTimeout))
      << "commands: " << Count() << " (the node found no robot_1/ frames?)";
  bool moving = false;
  for (const Received& r : Commands()) {
    EXPECT_TRUE(joint_stamps_.count(r.command.header.stamp));
    moving = moving || !AllZero(r.command);
  }
  EXPECT_TRUE(moving) << "only zeros: the prefixed transform was not found";
}

TEST_F(PolicyNodeTest, LockstepBadArtifactOrParameterExitsNonZero) {
  NodeProcess missing(std::vector<std::string>{}, g_dir + "/no_such_policy");
  EXPECT_EQ(missing.WaitExit(kStartupTimeout), 1);
  NodeProcess bad_limits({}, g_policy, {{"max_velocity", {1.0, 2.0}}});
  EXPECT_EQ(bad_limits.WaitExit(kStartupTimeout), 1);
  NodeProcess bad_trigger({"_trigger:=sometimes"});
  EXPECT_EQ(bad_trigger.WaitExit(kStartupTimeout), 1);
  EXPECT_EQ(Count(), 0u);
}

TEST_F(PolicyNodeTest, LockstepCommandsStayInsideTheVelocityAndChangeLimits) {
  // Tighter than the tiny policy's actions (0.1-0.3 rad/s), so both bind.
  constexpr double kMaxVelocity = 0.1;  // [rad/s]
  constexpr double kMaxDelta = 0.02;    // [rad/s per step]
  NodeProcess node(
      {"_trigger:=observation", "_max_delta:=" + std::to_string(kMaxDelta)},
      g_policy,
      {{"max_velocity", std::vector<double>(kJoints.size(), kMaxVelocity)}});
  constexpr size_t kWanted = 40;
  ASSERT_TRUE(SpinUntil([&] { return Count() >= kWanted; }, kStartupTimeout))
      << "commands: " << Count();
  constexpr double kEps = 1e-9;
  bool at_limit = false, ramp_limited = false;
  std::vector<double> previous(kJoints.size(), 0.0);  // the node starts at 0
  for (const Received& r : Commands()) {
    const std::vector<double>& v = r.command.velocity;
    ASSERT_EQ(v.size(), kJoints.size());
    for (size_t j = 0; j < v.size(); ++j) {
      EXPECT_LE(std::abs(v[j]), kMaxVelocity + kEps) << kJoints[j];
      // A stop is never delayed; every other change is limited.
      if (!AllZero(r.command)) {
        EXPECT_LE(std::abs(v[j] - previous[j]), kMaxDelta + kEps)
            << kJoints[j] << " at " << r.command.header.stamp;
      }
      at_limit |= std::abs(v[j]) > kMaxVelocity - 1e-6;
      ramp_limited |= std::abs(std::abs(v[j] - previous[j]) - kMaxDelta) < 1e-6;
    }
    previous = v;
  }
  EXPECT_TRUE(at_limit) << "the velocity limit never bound: a weak test";
  EXPECT_TRUE(ramp_limited) << "the change limit never bound: a weak test";
}

TEST_F(PolicyNodeTest, LockstepWatchdogStopsTheArmWhenObservationsStop) {
  // Observation mode: the node acts on each observation, and its watchdog
  // sends zeros at its rate once the observations are older than the
  // timeout. The zeros carry the last answered stamp: the lockstep
  // simulator never takes them as an answer to a new step.
  ros::Publisher relayed =
      nh_.advertise<sensor_msgs::JointState>("relay/joint_states", 10);
  bool relaying = true;
  double last_relayed = 0.0;
  ros::Time last_stamp;
  relay_ = [&](const sensor_msgs::JointState& m) {
    if (!relaying) return;
    relayed.publish(m);
    last_relayed = Now();
    last_stamp = m.header.stamp;
  };
  NodeProcess node({"_trigger:=observation", "_rate:=" + std::to_string(kRate),
                    "_observation_timeout:=" + std::to_string(kStaleTimeout),
                    "joint_states:=relay/joint_states"});
  ASSERT_TRUE(SpinUntil(
      [&] {
        const auto c = Commands();
        return c.size() >= 10 && !AllZero(c.back().command);
      },
      kStartupTimeout));
  relaying = false;  // the observation source stops
  const double stopped = last_relayed;
  const ros::Time stopped_stamp = last_stamp;
  SpinFor(kStaleTimeout + 0.5);
  double first_zero = 0.0;
  size_t zeros = 0;
  for (const Received& r : Commands()) {
    if (r.wall <= stopped) continue;
    EXPECT_LE(r.command.header.stamp, stopped_stamp)
        << "a command took the stamp of a step the node did not see";
    // Before the first zero: answers to the last observations, in flight.
    if (first_zero == 0.0 && !AllZero(r.command)) continue;
    EXPECT_TRUE(AllZero(r.command)) << "moving again without observations";
    if (first_zero == 0.0) first_zero = r.wall;
    ++zeros;
  }
  ASSERT_GT(zeros, 0u) << "silence: the arm would keep its last command";
  const double delay = first_zero - stopped;
  std::printf("[ watchdog ] first zero %.1f ms after the last observation\n",
              delay * 1e3);
  EXPECT_LE(delay, kStaleTimeout + 2 * kPeriod + 0.05);
  // Zeros keep coming at the rate (0.5 s minus the timeout, minus slack).
  EXPECT_GE(zeros, static_cast<size_t>(0.5 * kRate) - 4);
  relay_ = nullptr;
}

TEST_F(PolicyNodeTest, RealtimePublishesOnItsTimerOnLiveTopics) {
  std::vector<diagnostic_msgs::DiagnosticStatus> diagnostics;
  ros::Subscriber diag = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10,
      [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        for (const auto& s : m->status) diagnostics.push_back(s);
      });
  NodeProcess node({"_trigger:=timer", "_rate:=" + std::to_string(kRate)});
  ASSERT_TRUE(SpinUntil([&] { return Count() >= 5; }, kStartupTimeout));
  const size_t first = Count();
  const double start = Now();
  // Three seconds of commands at the rate; the wait is a bound for a
  // loaded machine, not the measurement (the rate is printed below).
  constexpr size_t kCommands = static_cast<size_t>(3 * kRate);
  ASSERT_TRUE(
      SpinUntil([&] { return Count() >= first + kCommands; }, kStartupTimeout))
      << "the timer stopped publishing: " << Count() - first << " commands";
  const std::vector<Received> commands = Commands();
  const double elapsed = Now() - start;
  const double rate = (commands.size() - first) / elapsed;
  std::vector<double> periods;
  size_t moving = 0, answered = 0;
  for (size_t i = first; i < commands.size(); ++i) {
    periods.push_back(commands[i].wall - commands[i - 1].wall);
    moving += !AllZero(commands[i].command);
    answered += joint_stamps_.count(commands[i].command.header.stamp);
  }
  std::sort(periods.begin(), periods.end());
  std::printf(
      "[ rate ] %.2f Hz; period p50 %.1f ms, p99 %.1f ms, max %.1f ms\n", rate,
      periods[periods.size() / 2] * 1e3,
      periods[periods.size() * 99 / 100] * 1e3, periods.back() * 1e3);
  EXPECT_GT(moving, (commands.size() - first) * 9 / 10);
  EXPECT_GT(answered, (commands.size() - first) * 9 / 10)
      << "commands are stamped with the joint_states they answer";
  bool found = false;
  for (const auto& s : diagnostics) {
    if (s.name.find("policy") == std::string::npos) continue;
    for (const auto& kv : s.values) {
      found = found || kv.key == "inference latency p99 [ms]";
    }
  }
  EXPECT_TRUE(found) << "no inference latency on /diagnostics";

  // Disabled: zeros at the same rate; enabled again: the policy acts.
  ros::ServiceClient enable =
      nh_.serviceClient<std_srvs::SetBool>("policy_node/enable");
  ASSERT_TRUE(enable.waitForExistence(ros::Duration(5.0)));
  std_srvs::SetBool off;
  off.request.data = false;
  ASSERT_TRUE(enable.call(off));
  const size_t at_off = Count();
  SpinUntil([] { return false; }, 0.5);
  const std::vector<Received> disabled = Commands();
  ASSERT_GT(disabled.size(), at_off + 5);
  for (size_t i = at_off + 2; i < disabled.size(); ++i) {
    EXPECT_TRUE(AllZero(disabled[i].command)) << "disabled but moving";
  }
  std_srvs::SetBool on;
  on.request.data = true;
  ASSERT_TRUE(enable.call(on));
  const size_t at_on = Count();
  ASSERT_TRUE(SpinUntil(
      [&] {
        return Count() > at_on + 3 && !AllZero(Commands().back().command);
      },
      2.0));
}

TEST_F(PolicyNodeTest, RealtimeStaleObservationGivesZeroWithinTwoPeriods) {
  ros::Publisher relayed =
      nh_.advertise<sensor_msgs::JointState>("relay/joint_states", 10);
  double last_relayed = 0.0;
  bool relaying = true;
  relay_ = [&](const sensor_msgs::JointState& m) {
    if (!relaying) return;
    relayed.publish(m);
    last_relayed = Now();
  };
  NodeProcess node({"_trigger:=timer", "_rate:=" + std::to_string(kRate),
                    "_observation_timeout:=" + std::to_string(kStaleTimeout),
                    "joint_states:=relay/joint_states"});
  // Running: the latest commands move the arm.
  ASSERT_TRUE(SpinUntil(
      [&] {
        const auto c = Commands();
        return c.size() >= 10 && !AllZero(c.back().command);
      },
      kStartupTimeout));
  relaying = false;  // the observation source stops
  const double stopped = last_relayed;
  const size_t before = Count();
  ASSERT_TRUE(SpinUntil(
      [&] {
        const auto c = Commands();
        return c.size() > before && AllZero(c.back().command);
      },
      1.0));
  double first_zero = 0.0;
  for (const Received& r : Commands()) {
    if (r.wall > stopped && AllZero(r.command)) {
      first_zero = r.wall;
      break;
    }
  }
  const double delay = first_zero - stopped;
  std::printf(
      "[ stale ] first zero %.1f ms after the last observation "
      "(timeout %.0f ms + 2 periods = %.0f ms)\n",
      delay * 1e3, kStaleTimeout * 1e3, (kStaleTimeout + 2 * kPeriod) * 1e3);
  EXPECT_LE(delay, kStaleTimeout + 2 * kPeriod);
  // Zeros keep coming at the rate (actively, not silence).
  const size_t at_zero = Count();
  SpinUntil([] { return false; }, 0.5);
  const std::vector<Received> later = Commands();
  EXPECT_GE(later.size() - at_zero, static_cast<size_t>(0.5 * kRate) - 2);
  for (size_t i = at_zero; i < later.size(); ++i) {
    EXPECT_TRUE(AllZero(later[i].command));
  }
  relay_ = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "policy_node_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
