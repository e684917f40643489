#include "oril_sim_bridge/msg_conversion.h"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "oril_sim_bridge/scripted_agents.h"

namespace oril_sim_bridge {
namespace {

TEST(MsgConversion, JointStatesAndPosesRoundTrip) {
  Simulator sim;
  sim.Reset(Task::kInsertion, 2);
  const AgentObservation obs = sim.Observe();
  const ros::Time stamp(12.5);
  const auto joints = ToJointState(obs, stamp);
  ASSERT_EQ(joints.name.size(), 9u);
  EXPECT_EQ(joints.name[0], "j2n6s300_joint_1");
  EXPECT_EQ(joints.name[8], "j2n6s300_joint_finger_3");
  EXPECT_EQ(joints.header.stamp, stamp);
  const auto poses = ToPoseArray(obs.objects, stamp);
  EXPECT_EQ(poses.header.frame_id, "world");
  AgentObservation back;
  EXPECT_EQ(FromMessages(Task::kInsertion, 7, joints, poses, &back), "");
  EXPECT_EQ(back.step, 7);
  EXPECT_EQ(back.position, obs.position);
  ASSERT_EQ(back.objects.size(), obs.objects.size());
  EXPECT_EQ(back.objects[1].position, obs.objects[1].position);
  // Missing joint or wrong object count: the problem is named.
  auto short_joints = joints;
  short_joints.name.pop_back();
  short_joints.position.pop_back();
  EXPECT_NE(FromMessages(Task::kInsertion, 0, short_joints, poses, &back)
                .find("j2n6s300_joint_finger_3"),
            std::string::npos);
  EXPECT_NE(FromMessages(Task::kLift, 0, joints, poses, &back), "");
}

TEST(MsgConversion, ImageAndCameraInfo) {
  std::vector<std::uint8_t> rgb(4 * 2 * 3, 7);
  const auto image = ToImage(rgb, 4, 2, ros::Time(1));
  EXPECT_EQ(image.encoding, "rgb8");
  EXPECT_EQ(image.step, 12u);
  EXPECT_EQ(image.header.frame_id, "camera_optical_frame");
  const auto info = ToCameraInfo(90.0, 64, 64, ros::Time(1));
  EXPECT_NEAR(info.K[0], 32.0, 1e-9);  // f = (h/2) / tan(45 deg)
  EXPECT_NEAR(info.K[2], 32.0, 1e-9);
}

// What image_transport's compressed plugin sends: png decodes to the same
// pixels, jpeg (quality 90) to nearly the same.
TEST(MsgConversion, CompressedImageDecodesToTheRenderedPixels) {
  std::vector<std::uint8_t> rgb(16 * 8 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = (i * 37) % 251;
  for (const std::string format : {"png", "jpeg"}) {
    const auto msg = ToCompressedImage(rgb, 16, 8, ros::Time(2), format, 90);
    EXPECT_EQ(msg.format, "rgb8; " + format + " compressed bgr8");
    EXPECT_EQ(msg.header.frame_id, "camera_optical_frame");
    const cv::Mat bgr = cv::imdecode(msg.data, cv::IMREAD_COLOR);
    ASSERT_EQ(bgr.cols, 16);
    ASSERT_EQ(bgr.rows, 8);
    if (format == "png") {
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x)
          for (int c = 0; c < 3; ++c)
            EXPECT_EQ(bgr.at<cv::Vec3b>(y, x)[2 - c],
                      rgb[(y * 16 + x) * 3 + c]);
    }
  }
  EXPECT_THROW(ToCompressedImage(rgb, 16, 8, ros::Time(2), "bmp"),
               std::invalid_argument);
}

TEST(MsgConversion, FramePrefixNamesEveryFrameOfOneRobot) {
  EXPECT_EQ(oril_msgs::RobotFrame("", "base_link"), "base_link");
  EXPECT_EQ(oril_msgs::RobotFrame("robot_1", "base_link"), "robot_1/base_link");
  EXPECT_EQ(oril_msgs::RobotFrame("/robot_1/", "base_link"),
            "robot_1/base_link");
  EXPECT_EQ(oril_msgs::RobotFrame("/", "base_link"), "base_link");
  Simulator sim;
  sim.Reset(Task::kReach, 0);
  const auto plain = ArmTransforms(sim.model(), sim.data(), ros::Time(3));
  const auto tfs =
      ArmTransforms(sim.model(), sim.data(), ros::Time(3), "robot_2");
  ASSERT_EQ(tfs.size(), plain.size());
  for (size_t i = 0; i < tfs.size(); ++i) {
    EXPECT_EQ(tfs[i].header.frame_id, "robot_2/" + plain[i].header.frame_id);
    EXPECT_EQ(tfs[i].child_frame_id, "robot_2/" + plain[i].child_frame_id);
    EXPECT_EQ(tfs[i].transform.translation.x, plain[i].transform.translation.x);
  }
  EXPECT_EQ(ToImage({0, 0, 0}, 1, 1, ros::Time(1), "robot_2").header.frame_id,
            "robot_2/camera_optical_frame");
  EXPECT_EQ(ToCameraInfo(45.0, 1, 1, ros::Time(1), "robot_2").header.frame_id,
            "robot_2/camera_optical_frame");
  EXPECT_EQ(ToPoseArray({}, ros::Time(1), "robot_2").header.frame_id,
            "robot_2/world");
  EXPECT_EQ(
      ToJointState(sim.Observe(), ros::Time(1), "robot_2").header.frame_id,
      "robot_2/base_link");
}

// Moving frames on /tf, fixed ones on /tf_static: together one tree from
// world to the tool, whose composition is the simulator's tool pose.
TEST(MsgConversion, TfTreeSplitsIntoMovingAndStaticFramesAndEndsAtTheTool) {
  Simulator sim;
  sim.Reset(Task::kReach, 0);
  const auto moving = ArmTransforms(sim.model(), sim.data(), ros::Time(3));
  const auto fixed = StaticTransforms(sim.model(), sim.data(), ros::Time(3));
  ASSERT_EQ(moving.size(), 9u);  // 6 arm joints, 3 fingers
  EXPECT_EQ(moving.front().header.frame_id, "base_link");
  EXPECT_EQ(moving.front().child_frame_id, "j2n6s300_link_1");
  std::map<std::string, geometry_msgs::TransformStamped> by_child;
  for (const auto* list : {&moving, &fixed}) {
    for (const auto& t : *list) {
      EXPECT_TRUE(by_child.emplace(t.child_frame_id, t).second)
          << t.child_frame_id << " is published twice";
    }
  }
  for (const char* frame : {"base_link", "tool_frame", "camera_optical_frame",
                            "basket", "j2n6s300_link_finger_3"}) {
    EXPECT_TRUE(by_child.count(frame)) << frame;
  }
  EXPECT_EQ(by_child.at("tool_frame").header.frame_id, "j2n6s300_link_6");
  EXPECT_EQ(by_child.at("base_link").header.frame_id, "world");
  // Without the arm's (robot_state_publisher's): world, camera, basket.
  EXPECT_EQ(
      StaticTransforms(sim.model(), sim.data(), ros::Time(3), "", false).size(),
      3u);
  // Compose tool_frame -> ... -> world: the tool position.
  std::vector<const geometry_msgs::TransformStamped*> chain;
  for (std::string frame = "tool_frame"; frame != "world";
       frame = chain.back()->header.frame_id) {
    chain.push_back(&by_child.at(frame));
  }
  double pos[3] = {0, 0, 0}, rot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const auto& t = (*it)->transform;
    const double q[4] = {t.rotation.w, t.rotation.x, t.rotation.y,
                         t.rotation.z};
    double r[9], moved[3],
        local[3] = {t.translation.x, t.translation.y, t.translation.z};
    mju_quat2Mat(r, q);
    mju_mulMatVec(moved, rot, local, 3, 3);
    for (int i = 0; i < 3; ++i) pos[i] += moved[i];
    double next[9];
    mju_mulMatMat(next, rot, r, 3, 3, 3);
    std::copy(next, next + 9, rot);
  }
  EXPECT_EQ(chain.size(), 8u);  // world .. base, 6 links, tool
  const Pose tool = sim.ToolPose();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[i], tool.position[i], 1e-9);
}

// The task's object and goal frames: the reach target is both; lift's goal
// lies kLiftHeight above the table over the object's start.
TEST(MsgConversion, SimulatorTransformsAddTheObjectAndGoalFrames) {
  Simulator sim;
  for (const Task task : {Task::kReach, Task::kLift, Task::kBox}) {
    sim.Reset(task, 4);
    const auto tfs = SimulatorTransforms(sim, ros::Time(2), "robot_1");
    ASSERT_EQ(tfs.size(), 11u);
    const auto& object = tfs[9];
    const auto& goal = tfs[10];
    EXPECT_EQ(object.header.frame_id, "robot_1/world");
    EXPECT_EQ(object.child_frame_id, "robot_1/object");
    EXPECT_EQ(goal.child_frame_id, "robot_1/goal");
    const Pose o = sim.ObjectPose(), g = sim.GoalPose();
    EXPECT_EQ(object.transform.translation.x, o.position[0]);
    EXPECT_EQ(goal.transform.translation.y, g.position[1]);
    EXPECT_EQ(goal.transform.rotation.w, g.orientation[0]);
    const AgentObservation obs = sim.Observe();
    if (task == Task::kReach) {
      EXPECT_EQ(o.position, g.position);
      EXPECT_EQ(o.position, obs.objects[0].position);
    } else if (task == Task::kLift) {
      EXPECT_EQ(g.position[0], obs.objects[0].position[0]);
      EXPECT_EQ(g.position[1], obs.objects[0].position[1]);
      EXPECT_NEAR(g.position[2], 0.10, 1e-12);
    } else {
      EXPECT_EQ(o.position, obs.objects[0].position);
      EXPECT_EQ(g.position, obs.objects[1].position);
    }
  }
}

// The scripted agent node builds the expert's observation from the bridge's
// messages: it must act exactly as the in-process reference expert does,
// or every recorded dataset comes from another controller than the one a
// results table names (its grasp yaw once changed every step).
TEST(MsgConversion, ExpertOnMessagesActsAsTheReferenceExpert) {
  for (const Task task : {Task::kReach, Task::kLift, Task::kBox}) {
    Simulator sim;
    ExpertAgent reference, recorded;
    const std::uint32_t seed = 3;
    sim.Reset(task, seed);
    reference.Reset(task, seed);
    recorded.Reset(task, seed);
    int step = 0;
    while (!sim.Done()) {
      const AgentObservation obs = sim.Observe();
      const ros::Time stamp(10.0 + 0.05 * step);
      AgentObservation from_messages;
      ASSERT_EQ(FromMessages(task, step, ToJointState(obs, stamp),
                             ToPoseArray(obs.objects, stamp), &from_messages),
                "");
      const JointVector expected = reference.Act(obs);
      const JointVector actual = recorded.Act(from_messages);
      for (int j = 0; j < kNumJoints; ++j) {
        ASSERT_DOUBLE_EQ(actual[j], expected[j])
            << TaskName(task) << " step " << step << " joint " << j;
      }
      sim.Step(expected);
      ++step;
    }
  }
}

// The side camera: its optical frame on /tf_static and its topics only in a
// scene that has it; image topics name their camera, namespaced or not.
TEST(MsgConversion, SideCameraHasItsFrameAndTopics) {
  Simulator plain;
  plain.Reset(Task::kReach, 0);
  SimOptions options;
  options.scene.side_camera = true;
  Simulator sided(options);
  sided.Reset(Task::kReach, 0);
  const auto children = [](const Simulator& sim) {
    std::vector<std::string> out;
    for (const auto& t :
         StaticTransforms(sim.model(), sim.data(), ros::Time(3), "", false)) {
      out.push_back(t.child_frame_id);
    }
    return out;
  };
  EXPECT_EQ(children(plain),
            (std::vector<std::string>{"base_link", "camera_optical_frame",
                                      "basket"}));
  EXPECT_EQ(children(sided),
            (std::vector<std::string>{"base_link", "camera_optical_frame",
                                      "side_camera_optical_frame", "basket"}));
  EXPECT_EQ(SceneCameras(false).size(), 1u);
  ASSERT_EQ(SceneCameras(true).size(), 2u);
  EXPECT_STREQ(SceneCameras(true)[1].image, "side_camera/image_raw");
  EXPECT_EQ(CameraOfImageTopic("camera/image_raw"), &kFrontCamera);
  EXPECT_EQ(CameraOfImageTopic("/robot_1/camera/image_raw/compressed"),
            &kFrontCamera);
  EXPECT_EQ(CameraOfImageTopic("side_camera/image_raw"), &kSideCamera);
  EXPECT_EQ(CameraOfImageTopic("/side_camera/image_raw/compressed"),
            &kSideCamera);
  EXPECT_EQ(CameraOfImageTopic("wrist_camera/image_raw"), nullptr);
  EXPECT_EQ(CameraOfImageTopic("mycamera/image_raw"), nullptr);
  EXPECT_EQ(ToImage({0, 0, 0}, 1, 1, ros::Time(1), "", kSideCameraFrame)
                .header.frame_id,
            "side_camera_optical_frame");
}

}  // namespace
}  // namespace oril_sim_bridge
