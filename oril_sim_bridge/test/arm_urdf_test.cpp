// The URDF written by ArmUrdf is the MJCF's arm: urdfdom parses it, its
// joints carry the MJCF's names, axes and limits, and forward kinematics
// through its joint origins puts every link and the tool frame where MuJoCo
// does, for random joint positions.
#include "oril_sim_bridge/arm_urdf.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <map>
#include <random>
#include <string>

#include "oril_sim_bridge/mujoco_model.h"
#include "oril_sim_bridge/scene.h"

namespace oril_sim_bridge {
namespace {

struct WorldPose {
  double pos[3] = {0, 0, 0};
  double quat[4] = {1, 0, 0, 0};
};

WorldPose Compose(const WorldPose& parent, const urdf::Pose& local,
                  const double extra_quat[4]) {
  const double lq[4] = {local.rotation.w, local.rotation.x, local.rotation.y,
                        local.rotation.z};
  const double lp[3] = {local.position.x, local.position.y, local.position.z};
  WorldPose out;
  mju_rotVecQuat(out.pos, lp, parent.quat);
  for (int i = 0; i < 3; ++i) out.pos[i] += parent.pos[i];
  double q[4];
  mju_mulQuat(q, parent.quat, lq);
  mju_mulQuat(out.quat, q, extra_quat);
  return out;
}

// World pose of every link for joint positions `q` (by joint name); the
// root sits at the world origin, as base_link does in the scene.
std::map<std::string, WorldPose> ForwardKinematics(
    const urdf::ModelInterface& model, const std::map<std::string, double>& q) {
  std::map<std::string, WorldPose> poses;
  std::vector<urdf::LinkConstSharedPtr> stack = {model.getRoot()};
  poses[model.getRoot()->name] = WorldPose{};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    for (const urdf::LinkSharedPtr& child : link->child_links) {
      const urdf::JointSharedPtr& joint = child->parent_joint;
      double rotation[4] = {1, 0, 0, 0};
      if (joint->type != urdf::Joint::FIXED) {
        const double axis[3] = {joint->axis.x, joint->axis.y, joint->axis.z};
        mju_axisAngle2Quat(rotation, axis, q.at(joint->name));
      }
      poses[child->name] =
          Compose(poses.at(link->name), joint->parent_to_joint_origin_transform,
                  rotation);
      stack.push_back(child);
    }
  }
  return poses;
}

class ArmUrdfTest : public ::testing::Test {
 protected:
  ArmUrdfTest()
      : scene_(MujocoModel::FromXmlString(BuildSceneXml(Task::kLift))),
        urdf_(urdf::parseURDF(ArmUrdf(scene_.model()))) {}
  MujocoModel scene_;
  urdf::ModelInterfaceSharedPtr urdf_;
};

TEST_F(ArmUrdfTest, JointsCarryTheMjcfNamesAxesAndLimits) {
  ASSERT_TRUE(urdf_) << "urdfdom could not parse the URDF";
  const mjModel* m = scene_.model();
  EXPECT_EQ(urdf_->getRoot()->name, "base_link");
  int hinges = 0;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    ++hinges;
    const std::string name = mj_id2name(m, mjOBJ_JOINT, j);
    const urdf::JointConstSharedPtr joint = urdf_->getJoint(name);
    ASSERT_TRUE(joint) << name;
    const int body = m->jnt_bodyid[j];
    EXPECT_EQ(joint->child_link_name, mj_id2name(m, mjOBJ_BODY, body));
    EXPECT_EQ(joint->parent_link_name,
              mj_id2name(m, mjOBJ_BODY, m->body_parentid[body]));
    EXPECT_DOUBLE_EQ(joint->axis.x, m->jnt_axis[3 * j]);
    EXPECT_DOUBLE_EQ(joint->axis.y, m->jnt_axis[3 * j + 1]);
    EXPECT_DOUBLE_EQ(joint->axis.z, m->jnt_axis[3 * j + 2]);
    ASSERT_TRUE(joint->limits) << name;
    if (m->jnt_limited[j]) {
      EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE) << name;
      EXPECT_DOUBLE_EQ(joint->limits->lower, m->jnt_range[2 * j]);
      EXPECT_DOUBLE_EQ(joint->limits->upper, m->jnt_range[2 * j + 1]);
    } else {
      EXPECT_EQ(joint->type, urdf::Joint::CONTINUOUS) << name;
    }
    EXPECT_NEAR(joint->limits->velocity, kVelocityLimits.at(hinges - 1), 1e-12)
        << name;
  }
  EXPECT_EQ(hinges, kNumJoints);
  for (int i = 0; i < kNumJoints; ++i)
    EXPECT_TRUE(urdf_->getJoint(kJointNames[i])) << kJointNames[i];
  EXPECT_TRUE(urdf_->getLink("tool_frame"));
  EXPECT_EQ(urdf_->getLink("tool_frame")->parent_joint->type,
            urdf::Joint::FIXED);
  EXPECT_FALSE(urdf_->getLink("j2n6s300_link_3")->visual_array.empty());
}

TEST_F(ArmUrdfTest, ForwardKinematicsMatchesMujocoEverywhere) {
  ASSERT_TRUE(urdf_);
  mjModel* m = scene_.model();
  mjData* d = scene_.data();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::map<std::string, double> q;
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE) continue;
      const double low = m->jnt_limited[j] ? m->jnt_range[2 * j] : -3.1;
      const double high = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : 3.1;
      const double value = std::uniform_real_distribution<>(low, high)(rng);
      d->qpos[m->jnt_qposadr[j]] = value;
      q[mj_id2name(m, mjOBJ_JOINT, j)] = value;
    }
    mj_kinematics(m, d);
    const auto poses = ForwardKinematics(*urdf_, q);
    int checked = 0;
    for (const auto& [link, pose] : poses) {
      const double* pos;
      double quat[4];
      const int body = mj_name2id(m, mjOBJ_BODY, link.c_str());
      if (body >= 0) {
        pos = d->xpos + 3 * body;
        mju_copy4(quat, d->xquat + 4 * body);
      } else {
        const int site = mj_name2id(m, mjOBJ_SITE, link.c_str());
        ASSERT_GE(site, 0) << link << " is neither a body nor a site";
        pos = d->site_xpos + 3 * site;
        mju_mat2Quat(quat, d->site_xmat + 9 * site);
      }
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(pose.pos[i], pos[i], 1e-12) << link << " trial " << trial;
      // q and -q are one rotation.
      const double dot = pose.quat[0] * quat[0] + pose.quat[1] * quat[1] +
                         pose.quat[2] * quat[2] + pose.quat[3] * quat[3];
      EXPECT_NEAR(std::abs(dot), 1.0, 1e-12) << link << " trial " << trial;
      ++checked;
    }
    EXPECT_EQ(checked, 11);  // base, 6 links, 3 fingers, tool
  }
}

TEST_F(ArmUrdfTest, FramePrefixNamesLinksNotJoints) {
  const auto prefixed = urdf::parseURDF(ArmUrdf(scene_.model(), "robot_2"));
  ASSERT_TRUE(prefixed);
  EXPECT_EQ(prefixed->getRoot()->name, "robot_2/base_link");
  EXPECT_TRUE(prefixed->getLink("robot_2/tool_frame"));
  const auto joint = prefixed->getJoint("j2n6s300_joint_1");
  ASSERT_TRUE(joint);
  EXPECT_EQ(joint->child_link_name, "robot_2/j2n6s300_link_1");
}

}  // namespace
}  // namespace oril_sim_bridge
