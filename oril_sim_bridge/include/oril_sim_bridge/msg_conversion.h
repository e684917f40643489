// Conversions between the simulation core's types and ROS messages, as free
// functions tested without a master.
#ifndef ORIL_SIM_BRIDGE_MSG_CONVERSION_H_
#define ORIL_SIM_BRIDGE_MSG_CONVERSION_H_

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <oril_msgs/robot_frames.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <cstdint>
#include <string>
#include <vector>

#include "oril_sim_bridge/frames.h"
#include "oril_sim_bridge/simulator.h"

namespace oril_sim_bridge {

// Default topic and frame names; topics are relative, to be remapped.
constexpr char kImageTopic[] = "camera/image_raw";
constexpr char kCameraInfoTopic[] = "camera/camera_info";
// image_transport's name for the compressed twin of kImageTopic.
constexpr char kCompressedImageTopic[] = "camera/image_raw/compressed";
constexpr char kSideImageTopic[] = "side_camera/image_raw";
constexpr char kSideCameraInfoTopic[] = "side_camera/camera_info";
constexpr char kSideCompressedImageTopic[] = "side_camera/image_raw/compressed";
constexpr char kJointStatesTopic[] = "joint_states";
constexpr char kObjectPosesTopic[] = "object_poses";
constexpr char kCommandTopic[] = "command";
constexpr char kEpisodeTopic[] = "episode";
constexpr char kTaskStatusTopic[] = "task_status";
constexpr char kResetService[] = "reset_episode";
// Frame names: frames.h; the multi-robot prefix: oril_msgs/robot_frames.h.

// A scene camera (SceneXml) and what the bridge publishes of it.
struct CameraTopics {
  const char* camera;  // MJCF camera name
  const char* frame;   // its optical frame
  const char *image, *info, *compressed;
};
inline constexpr CameraTopics kFrontCamera{"front", kCameraFrame, kImageTopic,
                                           kCameraInfoTopic,
                                           kCompressedImageTopic};
inline constexpr CameraTopics kSideCamera{"side", kSideCameraFrame,
                                          kSideImageTopic, kSideCameraInfoTopic,
                                          kSideCompressedImageTopic};
// The cameras of a scene built with `side_camera`.
std::vector<CameraTopics> SceneCameras(bool side_camera);
// The camera whose image (or compressed image) `topic` names, compared by
// the name's end so a namespaced topic matches; nullptr if none.
const CameraTopics* CameraOfImageTopic(const std::string& topic);

// Every frame_id below is oril_msgs::RobotFrame(frame_prefix, <default name>).

// All 9 joints: position [rad], velocity [rad/s]; effort empty.
sensor_msgs::JointState ToJointState(const AgentObservation& obs,
                                     const ros::Time& stamp,
                                     const std::string& frame_prefix = "");
// Task objects in frame `world`, in ObjectNames(task) order.
geometry_msgs::PoseArray ToPoseArray(const std::vector<Pose>& objects,
                                     const ros::Time& stamp,
                                     const std::string& frame_prefix = "");
// Back to an AgentObservation of control step `step` (counted from the
// episode's START, as Simulator::Observe() counts); joints matched by name.
// Returns "" or the problem (a joint missing).
std::string FromMessages(Task task, int step,
                         const sensor_msgs::JointState& joints,
                         const geometry_msgs::PoseArray& objects,
                         AgentObservation* obs);

// `frame`: the camera's optical frame (kFrontCamera's by default).
sensor_msgs::Image ToImage(const std::vector<std::uint8_t>& rgb, int width,
                           int height, const ros::Time& stamp,
                           const std::string& frame_prefix = "",
                           const std::string& frame = kCameraFrame);
// The same image as image_transport's compressed plugin sends it: "jpeg"
// (quality 0..100) or "png"; throws std::invalid_argument on another format.
sensor_msgs::CompressedImage ToCompressedImage(
    const std::vector<std::uint8_t>& rgb, int width, int height,
    const ros::Time& stamp, const std::string& format = "jpeg",
    int jpeg_quality = 90, const std::string& frame_prefix = "",
    const std::string& frame = kCameraFrame);
// Pinhole model of a MuJoCo camera with vertical field of view `fovy_deg`.
sensor_msgs::CameraInfo ToCameraInfo(double fovy_deg, int width, int height,
                                     const ros::Time& stamp,
                                     const std::string& frame_prefix = "",
                                     const std::string& frame = kCameraFrame);

// The arm's moving frames, for /tf each step: base_link -> j2n6s300_link_1
// .. _6 -> each finger link, one transform per joint (what
// robot_state_publisher computes from joint_states and ArmUrdf). With a
// prefix every frame is prefixed, `world` too: each simulation is a world
// of its own.
std::vector<geometry_msgs::TransformStamped> ArmTransforms(
    const mjModel* model, const mjData* data, const ros::Time& stamp,
    const std::string& frame_prefix = "");

// The fixed frames, for /tf_static once: world -> base_link, world ->
// camera_optical_frame (z forward, x right, y down; and
// side_camera_optical_frame if the scene has it), world -> basket and,
// `with_arm`, the arm's own: j2n6s300_link_6 -> tool_frame (false: a
// robot_state_publisher publishes those from the URDF).
std::vector<geometry_msgs::TransformStamped> StaticTransforms(
    const mjModel* model, const mjData* data, const ros::Time& stamp,
    const std::string& frame_prefix = "", bool with_arm = true);

// Everything the simulator puts on /tf each step: ArmTransforms (if
// `with_arm`) plus world -> object and world -> goal
// (Simulator::ObjectPose / GoalPose).
std::vector<geometry_msgs::TransformStamped> SimulatorTransforms(
    const Simulator& sim, const ros::Time& stamp,
    const std::string& frame_prefix = "", bool with_arm = true);

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_MSG_CONVERSION_H_
