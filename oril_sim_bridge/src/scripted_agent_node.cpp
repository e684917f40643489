// A scripted agent that speaks the `command` topic like a policy would. It
// configures itself per episode from the START event's task and source
// ("scripted/expert", "scripted/noisy_0.5", "scripted/other_task",
// "scripted/random"), stays silent for any other source, and answers every
// observation (joint_states + object_poses of one stamp) with one command.
#include <geometry_msgs/PoseArray.h>
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <memory>

#include "oril_sim_bridge/episode_plan.h"
#include "oril_sim_bridge/msg_conversion.h"
#include "oril_sim_bridge/scripted_agents.h"

namespace oril_sim_bridge {
namespace {

class ScriptedAgentNode {
 public:
  ScriptedAgentNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    // Like a vision policy: also wait for the camera image of each step.
    pnh.param("subscribe_image", use_image_, false);
    if (use_image_) {
      image_sub_ = nh.subscribe(kImageTopic, 10, &ScriptedAgentNode::OnImage,
                                this, hints);
    }
    command_pub_ = nh.advertise<oril_msgs::ActionCommand>(kCommandTopic, 10);
    episode_sub_ = nh.subscribe(kEpisodeTopic, 10,
                                &ScriptedAgentNode::OnEpisode, this, hints);
    joints_sub_ = nh.subscribe(kJointStatesTopic, 10,
                               &ScriptedAgentNode::OnJoints, this, hints);
    poses_sub_ = nh.subscribe(kObjectPosesTopic, 10,
                              &ScriptedAgentNode::OnPoses, this, hints);
  }

 private:
  void OnEpisode(const oril_msgs::EpisodeEvent& event) {
    if (event.event == oril_msgs::EpisodeEvent::END) {
      if (event.episode_id == episode_id_) active_ = false;
      return;
    }
    episode_id_ = event.episode_id;
    active_ = false;
    if (!IsScriptedSource(event.source)) {
      ROS_INFO("episode %s: source '%s' is not scripted; staying silent",
               event.episode_id.c_str(), event.source.c_str());
      return;
    }
    try {
      task_ = ParseTask(event.task);
    } catch (const std::invalid_argument& error) {
      ROS_WARN("episode %s: %s; staying silent", event.episode_id.c_str(),
               error.what());
      return;
    }
    agent_ = MakeScriptedAgent(event.source);
    agent_->Reset(task_, SeedOfEpisodeId(event.episode_id));
    start_ = event.header.stamp;
    steps_answered_ = 0;
    active_ = true;
    TryAct();
  }

  void OnJoints(const sensor_msgs::JointState& msg) {
    joints_ = msg;
    TryAct();
  }
  void OnPoses(const geometry_msgs::PoseArray& msg) {
    poses_ = msg;
    TryAct();
  }

  void OnImage(const sensor_msgs::Image::ConstPtr& msg) {
    image_stamp_ = msg->header.stamp;
    TryAct();
  }

  void TryAct() {
    const ros::Time stamp = joints_.header.stamp;
    if (!active_ || stamp != poses_.header.stamp || stamp < start_ ||
        stamp == answered_)
      return;
    if (use_image_ && image_stamp_ != stamp) return;
    AgentObservation obs;
    const std::string problem =
        FromMessages(task_, steps_answered_, joints_, poses_, &obs);
    if (!problem.empty()) {
      ROS_WARN_THROTTLE(1.0, "scripted agent: %s", problem.c_str());
      return;
    }
    const JointVector velocity = agent_->Act(obs);
    oril_msgs::ActionCommand command;
    command.header.stamp = stamp;
    command.name.assign(kJointNames.begin(), kJointNames.end());
    command.velocity.assign(velocity.begin(), velocity.end());
    command_pub_.publish(command);
    answered_ = stamp;
    ++steps_answered_;
  }

  ros::Publisher command_pub_;
  ros::Subscriber episode_sub_, joints_sub_, poses_sub_, image_sub_;
  bool use_image_ = false;
  ros::Time image_stamp_;
  std::unique_ptr<ScriptedAgent> agent_;
  Task task_ = Task::kReach;
  std::string episode_id_;
  bool active_ = false;
  ros::Time start_, answered_;
  int steps_answered_ = 0;  // observations answered since START
  sensor_msgs::JointState joints_;
  geometry_msgs::PoseArray poses_;
};

}  // namespace
}  // namespace oril_sim_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "scripted_agent");
  ros::NodeHandle nh, pnh("~");
  oril_sim_bridge::ScriptedAgentNode node(nh, pnh);
  ros::spin();
  return 0;
}
