// rostest node: a lockstep episode has exactly episode_length steps whose
// messages (both cameras' images too) share one stamp; the reset service;
// bad commands; the runner.
#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/ResetEpisode.h>
#include <oril_msgs/TaskStatus.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace {

using oril_msgs::EpisodeEvent;

// Everything one test sees on the bridge's topics.
class Observer {
 public:
  // `cameras`: also wait for both cameras' images (lockstep.test turns on
  // the side camera; runner.test has none).
  explicit Observer(bool cameras = false) {
    joints_ = nh_.subscribe("joint_states", 100, &Observer::OnJoints, this);
    status_ = nh_.subscribe("task_status", 100, &Observer::OnStatus, this);
    poses_ = nh_.subscribe("object_poses", 100, &Observer::OnPoses, this);
    commands_ = nh_.subscribe("command", 100, &Observer::OnCommand, this);
    episodes_ = nh_.subscribe("episode", 100, &Observer::OnEpisode, this);
    if (cameras) {
      image_ = nh_.subscribe("camera/image_raw", 100, &Observer::OnImage, this);
      side_image_ = nh_.subscribe("side_camera/image_raw", 100,
                                  &Observer::OnSideImage, this);
    }
    reset_ = nh_.serviceClient<oril_msgs::ResetEpisode>("reset_episode");
    command_pub_ = nh_.advertise<oril_msgs::ActionCommand>("command", 10);
    reset_.waitForExistence();
    // Every connection up (the scripted agent's too), then a moment to settle.
    const bool connected = WaitFor(
        [&] {
          return joints_.getNumPublishers() > 0 &&
                 status_.getNumPublishers() > 0 &&
                 poses_.getNumPublishers() > 0 &&
                 episodes_.getNumPublishers() > 0 &&
                 (!cameras || (image_.getNumPublishers() > 0 &&
                               side_image_.getNumPublishers() > 0)) &&
                 commands_.getNumPublishers() > 1;
        },
        10.0);
    if (!connected) {
      ADD_FAILURE() << "the bridge's topics (and the scripted agent's "
                       "command) did not connect within 10 s";
    }
    WaitFor([] { return false; }, 1.0);
  }

  // Spins until `done` or `timeout` [s, wall]; returns done().
  bool WaitFor(const std::function<bool()>& done, double timeout) {
    const ros::WallTime start = ros::WallTime::now();
    while (!done()) {
      if ((ros::WallTime::now() - start).toSec() > timeout) return false;
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
    }
    return true;
  }

  oril_msgs::ResetEpisode Reset(const std::string& task, unsigned seed,
                                const std::string& source) {
    oril_msgs::ResetEpisode srv;
    srv.request.task = task;
    srv.request.seed = seed;
    srv.request.source = source;
    EXPECT_TRUE(reset_.call(srv));
    if (srv.response.ok) episode_ = srv.response.episode_id;
    return srv;
  }

  void Send(const ros::Time& stamp, const std::vector<std::string>& names,
            const std::vector<double>& velocities) {
    oril_msgs::ActionCommand msg;
    msg.header.stamp = stamp;
    msg.name = names;
    msg.velocity = velocities;
    command_pub_.publish(msg);
  }

  bool Ended() const { return ended_.count(episode_) > 0; }

  // Stamps of the current episode's messages: those in [START, END) (topics
  // race each other, so this is decided once the episode is over).
  std::set<ros::Time> Window(const std::set<ros::Time>& stamps) const {
    std::set<ros::Time> out;
    if (!started_.count(episode_) || !ended_stamp_.count(episode_)) return out;
    for (const ros::Time& t : stamps) {
      if (t >= started_.at(episode_) && t < ended_stamp_.at(episode_))
        out.insert(t);
    }
    return out;
  }

  std::set<ros::Time> joint_stamps, status_stamps, pose_stamps, command_stamps,
      image_stamps, side_image_stamps;
  std::set<std::string> image_frames;  // both cameras'
  // Joint states in arrival order, one per stamp.
  std::vector<sensor_msgs::JointState> joints;
  std::vector<EpisodeEvent> events;

 private:
  void OnJoints(const sensor_msgs::JointState& m) {
    if (joint_stamps.insert(m.header.stamp).second) joints.push_back(m);
  }
  void OnStatus(const oril_msgs::TaskStatus& m) {
    status_stamps.insert(m.header.stamp);
  }
  void OnPoses(const geometry_msgs::PoseArray& m) {
    pose_stamps.insert(m.header.stamp);
  }
  void OnImage(const sensor_msgs::Image& m) {
    image_stamps.insert(m.header.stamp);
    image_frames.insert(m.header.frame_id);
  }
  void OnSideImage(const sensor_msgs::Image& m) {
    side_image_stamps.insert(m.header.stamp);
    image_frames.insert(m.header.frame_id);
  }
  void OnCommand(const oril_msgs::ActionCommand& m) {
    command_stamps.insert(m.header.stamp);
  }
  void OnEpisode(const EpisodeEvent& e) {
    events.push_back(e);
    if (e.event == EpisodeEvent::START) {
      started_[e.episode_id] = e.header.stamp;
    } else {
      ended_.insert(e.episode_id);
      ended_stamp_[e.episode_id] = e.header.stamp;
    }
  }

  ros::NodeHandle nh_;
  ros::Subscriber joints_, status_, poses_, commands_, episodes_, image_,
      side_image_;
  ros::ServiceClient reset_;
  ros::Publisher command_pub_;
  std::string episode_;
  std::map<std::string, ros::Time> started_, ended_stamp_;
  std::set<std::string> ended_;
};

constexpr int kEpisodeLength = 30;  // lockstep.test sets it

TEST(Lockstep, AnEpisodeHasEpisodeLengthStepsSharingOneStampEach) {
  Observer o(/*cameras=*/true);
  const auto srv = o.Reset("lift", 3, "scripted/expert");
  ASSERT_TRUE(srv.response.ok) << srv.response.message;
  EXPECT_FALSE(srv.response.episode_id.empty());
  ASSERT_TRUE(o.WaitFor([&] { return o.Ended(); }, 30.0));
  o.WaitFor([] { return false; }, 0.2);  // late messages, if any
  const auto steps = o.Window(o.joint_stamps);
  EXPECT_EQ(steps.size(), static_cast<std::size_t>(kEpisodeLength));
  EXPECT_EQ(o.Window(o.status_stamps), steps);
  EXPECT_EQ(o.Window(o.pose_stamps), steps);
  EXPECT_EQ(o.Window(o.command_stamps), steps);
  // Both cameras' images of every step, each in its own optical frame.
  EXPECT_EQ(o.Window(o.image_stamps), steps);
  EXPECT_EQ(o.Window(o.side_image_stamps), steps);
  EXPECT_EQ(o.image_frames,
            (std::set<std::string>{"camera_optical_frame",
                                   "side_camera_optical_frame"}));
  ASSERT_FALSE(o.joints.empty());
  EXPECT_EQ(o.joints.front().name.size(), 9u);
  EXPECT_EQ(o.joints.front().velocity.size(), 9u);
  // The END event carries the source and a ground-truth outcome.
  const EpisodeEvent& end = o.events.back();
  EXPECT_EQ(end.event, EpisodeEvent::END);
  EXPECT_EQ(end.source, "scripted/expert");
  EXPECT_EQ(end.task, "lift");
  EXPECT_NE(end.outcome, EpisodeEvent::OUTCOME_UNKNOWN);
}

TEST(Lockstep, ResetRefusesAnUnknownTaskAndNamesIt) {
  Observer o;
  const auto srv = o.Reset("juggle", 1, "scripted/expert");
  EXPECT_FALSE(srv.response.ok);
  EXPECT_NE(srv.response.message.find("juggle"), std::string::npos)
      << srv.response.message;
  EXPECT_TRUE(srv.response.episode_id.empty());
}

TEST(Lockstep, BadCommandsAreRejectedAndTheSimulationKeepsRunning) {
  Observer o;
  // A source no scripted agent answers: this test is the agent.
  ASSERT_TRUE(o.Reset("reach", 2, "policy/test").response.ok);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::vector<std::string>, std::vector<double>>>
      bad = {
          {{"gripper"}, {1.0}},
          {{"j2n6s300_joint_1"}, {nan}},
          {{"j2n6s300_joint_1", "j2n6s300_joint_2"}, {0.1}},
          {{"j2n6s300_joint_1", "j2n6s300_joint_1"}, {0.1, 0.1}},
      };
  // Answers the latest step until the next one arrives (the first message
  // on a new connection may be lost, so re-send like a robust agent).
  auto answer = [&](const std::vector<std::string>& names,
                    const std::vector<double>& v) {
    const std::size_t before = o.joints.size();
    for (int attempt = 0; attempt < 20; ++attempt) {
      o.Send(o.joints.back().header.stamp, names, v);
      if (o.WaitFor([&] { return o.joints.size() > before; }, 0.25))
        return true;
    }
    return false;
  };
  ASSERT_TRUE(o.WaitFor([&] { return !o.joints.empty(); }, 5.0));
  for (std::size_t k = 0; k < bad.size(); ++k) {
    // Each rejected command is answered with zero velocity: the next step
    // comes.
    ASSERT_TRUE(answer(bad[k].first, bad[k].second)) << k;
  }
  ASSERT_EQ(o.joints.size(), bad.size() + 1);
  const auto& first = o.joints.front().position;
  const auto last = o.joints.back().position;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(first[i], last[i], 5e-3) << i;
  // A good command moves joint 1 (torque-limited: less than 0.5 rad/s x 0.05 s
  // in the first step).
  ASSERT_TRUE(answer({"j2n6s300_joint_1"}, {0.5}));
  EXPECT_GT(o.joints.back().position[0] - last[0], 0.005);
  EXPECT_LT(o.joints.back().position[0] - last[0], 0.5 * 0.05 + 1e-3);
}

TEST(Runner, DrivesItsEpisodesToTheEnd) {
  Observer o;
  ros::NodeHandle nh;
  bool done = false;
  ASSERT_TRUE(o.WaitFor(
      [&] { return nh.getParam("/episode_runner/done", done) && done; }, 50.0));
  // runner.test asks for 4 episodes and makes the runner wait for us.
  std::vector<std::string> started, ended;
  for (const auto& e : o.events) {
    if (e.event == EpisodeEvent::START) {
      started.push_back(e.episode_id);
      continue;
    }
    ended.push_back(e.episode_id);
    EXPECT_EQ(e.task, "lift");
    EXPECT_EQ(e.source.rfind("scripted/", 0), 0u) << e.source;
    EXPECT_NE(e.outcome, EpisodeEvent::OUTCOME_UNKNOWN);
  }
  EXPECT_EQ(ended.size(), 4u);
  EXPECT_EQ(started, ended) << "every episode started and ended, in order";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_bridge_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
