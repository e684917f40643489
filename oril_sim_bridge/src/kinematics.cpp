#include "oril_sim_bridge/kinematics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace oril_sim_bridge {
namespace {

// Damping of the least-squares inverse [unitless]: keeps velocities bounded
// near singularities.
constexpr double kDamping = 0.03;
// Cartesian gains [1/s] and rotation speed cap [rad/s].
constexpr double kPositionGain = 6.0;
constexpr double kRotationGain = 4.0;
constexpr double kMaxAngularSpeed = 1.0;

void Cap(double v[3], double max_norm) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > max_norm) {
    for (int i = 0; i < 3; ++i) v[i] *= max_norm / n;
  }
}

void Cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

Kinematics::Kinematics(Task task)
    : model_(
          MujocoModel::FromXmlString(BuildSceneXml(task), "kinematics.xml")) {
  site_ = model_.Id(mjOBJ_SITE, "tool_frame");
  for (int i = 0; i < kNumJoints; ++i) {
    const int joint = model_.Id(mjOBJ_JOINT, kJointNames[i]);
    qpos_adr_[i] = model_.model()->jnt_qposadr[joint];
    dof_adr_[i] = model_.model()->jnt_dofadr[joint];
  }
}

void Kinematics::SetJoints(const std::array<double, kNumJoints>& q) {
  for (int i = 0; i < kNumJoints; ++i) model_.data()->qpos[qpos_adr_[i]] = q[i];
  mj_kinematics(model_.model(), model_.data());
  mj_comPos(model_.model(), model_.data());
}

const double* Kinematics::ToolPosition() const {
  return model_.data()->site_xpos + 3 * site_;
}

const double* Kinematics::ToolRotation() const {
  return model_.data()->site_xmat + 9 * site_;
}

double Kinematics::ToolYaw() const {
  const double* r = ToolRotation();
  return std::atan2(r[3], r[0]);
}

std::array<double, kNumArmJoints> Kinematics::ArmVelocities(
    const double linear[3], const double angular[3]) {
  const mjModel* m = model_.model();
  std::vector<double> jacp(3 * m->nv), jacr(3 * m->nv);
  mj_jacSite(m, model_.data(), jacp.data(), jacr.data(), site_);
  // J: 6 x 6 over the arm dofs.
  double j[6][kNumArmJoints];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < kNumArmJoints; ++c) {
      j[r][c] = jacp[r * m->nv + dof_adr_[c]];
      j[r + 3][c] = jacr[r * m->nv + dof_adr_[c]];
    }
  }
  // qdot = J^T (J J^T + lambda^2 I)^-1 twist.
  double a[36];
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      double s = 0;
      for (int k = 0; k < kNumArmJoints; ++k) s += j[r][k] * j[c][k];
      a[r * 6 + c] = s + (r == c ? kDamping * kDamping : 0.0);
    }
  }
  const double twist[6] = {linear[0],  linear[1],  linear[2],
                           angular[0], angular[1], angular[2]};
  double y[6];
  mju_cholFactor(a, 6, 1e-12);
  mju_cholSolve(y, a, twist, 6);
  std::array<double, kNumArmJoints> qdot{};
  double scale = 1.0;
  for (int c = 0; c < kNumArmJoints; ++c) {
    for (int r = 0; r < 6; ++r) qdot[c] += j[r][c] * y[r];
    scale = std::max(scale, std::abs(qdot[c]) / kVelocityLimits[c]);
  }
  for (double& v : qdot) v /= scale;
  return qdot;
}

void Kinematics::PointDownTwist(const double* tool_pos, const double* tool_rot,
                                const double position[3], double yaw,
                                double linear[3], double angular[3],
                                double max_speed) {
  for (int i = 0; i < 3; ++i) {
    linear[i] = kPositionGain * (position[i] - tool_pos[i]);
  }
  Cap(linear, max_speed);
  // Desired axes: x at yaw in the horizontal plane, z down, y = z cross x.
  const double xd[3] = {std::cos(yaw), std::sin(yaw), 0};
  const double zd[3] = {0, 0, -1};
  double yd[3];
  Cross(zd, xd, yd);
  const double* desired[3] = {xd, yd, zd};
  angular[0] = angular[1] = angular[2] = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double current[3] = {tool_rot[axis], tool_rot[3 + axis],
                               tool_rot[6 + axis]};
    double c[3];
    Cross(current, desired[axis], c);
    for (int i = 0; i < 3; ++i) angular[i] += 0.5 * kRotationGain * c[i];
  }
  Cap(angular, kMaxAngularSpeed);
}

}  // namespace oril_sim_bridge
