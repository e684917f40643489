// Test helper node: republishes every oril_msgs message it receives on
// `<topic>` as `echo/<topic>`, and serves `reset_episode` by echoing the
// request into the response. The round-trip test talks to it from another
// process, so every type crosses a real ROS connection.
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/ResetEpisode.h>
#include <oril_msgs/TaskStatus.h>
#include <ros/ros.h>

#include <string>
#include <vector>

namespace {

template <typename M>
ros::Subscriber Echo(ros::NodeHandle& nh, const std::string& topic,
                     std::vector<ros::Publisher>& publishers) {
  publishers.push_back(nh.advertise<M>("echo/" + topic, 10));
  ros::Publisher& publisher = publishers.back();
  return nh.subscribe<M>(topic, 10,
                         [&publisher](const boost::shared_ptr<const M>& msg) {
                           publisher.publish(*msg);
                         });
}

bool Reset(oril_msgs::ResetEpisode::Request& request,
           oril_msgs::ResetEpisode::Response& response) {
  response.ok = !request.task.empty();
  response.message = request.source;
  response.episode_id = request.task + "_" + std::to_string(request.seed);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "message_echo");
  ros::NodeHandle nh;
  std::vector<ros::Publisher> publishers;
  publishers.reserve(3);  // subscribers hold references into this vector
  const std::vector<ros::Subscriber> subscribers = {
      Echo<oril_msgs::EpisodeEvent>(nh, "episode", publishers),
      Echo<oril_msgs::ActionCommand>(nh, "command", publishers),
      Echo<oril_msgs::TaskStatus>(nh, "task_status", publishers),
  };
  const ros::ServiceServer reset = nh.advertiseService("reset_episode", Reset);
  ros::spin();
  return 0;
}
