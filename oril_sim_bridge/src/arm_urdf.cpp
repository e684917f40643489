#include "oril_sim_bridge/arm_urdf.h"

#include <oril_msgs/robot_frames.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "oril_sim_bridge/frames.h"

namespace oril_sim_bridge {
namespace {

// The shortest text that reads back as the same double: the URDF's frames
// equal the MJCF's to double precision, which the URDF test holds them to.
std::string Num(double value) {
  value += 0.0;  // -0 prints as 0
  char text[32];
  for (const int digits : {15, 16, 17}) {
    std::snprintf(text, sizeof(text), "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::string Triple(const double* v) {
  return Num(v[0]) + " " + Num(v[1]) + " " + Num(v[2]);
}

// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), from a MuJoCo quaternion.
std::string Rpy(const double quat[4]) {
  double r[9];
  mju_quat2Mat(r, quat);
  const double cos_pitch = std::hypot(r[7], r[8]);
  double rpy[3];
  rpy[1] = std::atan2(-r[6], cos_pitch);
  if (cos_pitch > 1e-12) {
    rpy[0] = std::atan2(r[7], r[8]);
    rpy[2] = std::atan2(r[3], r[0]);
  } else {  // pitch +-90 deg: only roll -+ yaw is defined; take yaw 0.
    rpy[0] = std::atan2(-r[5], r[4]);
    rpy[2] = 0.0;
  }
  return Triple(rpy);
}

std::string Origin(const double pos[3], const double quat[4]) {
  return "<origin xyz=\"" + Triple(pos) + "\" rpy=\"" + Rpy(quat) + "\"/>";
}

// MJCF colours are floats: their own precision.
std::string Color(const float* rgba) {
  char text[64];
  std::snprintf(text, sizeof(text), "%g %g %g %g", rgba[0], rgba[1], rgba[2],
                rgba[3]);
  return text;
}

// One <visual> (a capsule: a cylinder and two end spheres) per visible geom.
void WriteVisuals(const mjModel* m, int body, std::ostringstream* out) {
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != body || m->geom_rgba[4 * g + 3] <= 0) continue;
    const double* size = m->geom_size + 3 * g;
    const double* pos = m->geom_pos + 3 * g;
    const double* quat = m->geom_quat + 4 * g;
    const std::string material =
        "<material name=\"geom_" + std::to_string(g) + "\"><color rgba=\"" +
        Color(m->geom_rgba + 4 * g) + "\"/></material>";
    auto visual = [&](const double* p, const std::string& shape) {
      *out << "    <visual>" << Origin(p, quat) << "<geometry>" << shape
           << "</geometry>" << material << "</visual>\n";
    };
    switch (m->geom_type[g]) {
      case mjGEOM_CAPSULE:
        for (const double side : {-1.0, 1.0}) {
          double axis[3] = {0, 0, side * size[1]}, end[3];
          mju_rotVecQuat(end, axis, quat);
          for (int i = 0; i < 3; ++i) end[i] += pos[i];
          visual(end, "<sphere radius=\"" + Num(size[0]) + "\"/>");
        }
        [[fallthrough]];
      case mjGEOM_CYLINDER:
        visual(pos, "<cylinder radius=\"" + Num(size[0]) + "\" length=\"" +
                        Num(2 * size[1]) + "\"/>");
        break;
      case mjGEOM_BOX: {
        const double full[3] = {2 * size[0], 2 * size[1], 2 * size[2]};
        visual(pos, "<box size=\"" + Triple(full) + "\"/>");
        break;
      }
      case mjGEOM_SPHERE:
        visual(pos, "<sphere radius=\"" + Num(size[0]) + "\"/>");
        break;
      default:  // planes, meshes, ellipsoids: not on the arm
        break;
    }
  }
}

// The actuator driving `joint`, or -1.
int ActuatorOf(const mjModel* m, int joint) {
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] == mjTRN_JOINT &&
        m->actuator_trnid[2 * a] == joint)
      return a;
  }
  return -1;
}

class UrdfWriter {
 public:
  UrdfWriter(const mjModel* m, std::string prefix)
      : m_(m), prefix_(std::move(prefix)) {}

  std::string Write(int root) {
    out_ << "<?xml version=\"1.0\"?>\n"
         << "<!-- Written by oril_sim_bridge's arm_urdf from the compiled "
            "MuJoCo scene; do not edit. -->\n"
         << "<robot name=\"oril_jaco_sim\">\n";
    WriteLink(root);
    out_ << "</robot>\n";
    return out_.str();
  }

 private:
  std::string Link(const char* name) const {
    return oril_msgs::RobotFrame(prefix_, name);
  }

  void WriteLink(int body) {
    const char* name = mj_id2name(m_, mjOBJ_BODY, body);
    out_ << "  <link name=\"" << Link(name) << "\">\n";
    WriteVisuals(m_, body, &out_);
    out_ << "  </link>\n";
    for (int s = 0; s < m_->nsite; ++s) {
      if (m_->site_bodyid[s] != body) continue;
      const char* site = mj_id2name(m_, mjOBJ_SITE, s);
      out_ << "  <link name=\"" << Link(site) << "\"/>\n"
           << "  <joint name=\"" << site << "_joint\" type=\"fixed\">"
           << "<parent link=\"" << Link(name) << "\"/><child link=\""
           << Link(site) << "\"/>"
           << Origin(m_->site_pos + 3 * s, m_->site_quat + 4 * s)
           << "</joint>\n";
    }
    for (int child = 0; child < m_->nbody; ++child) {
      if (child == body || m_->body_parentid[child] != body) continue;
      WriteJoint(body, child);
      WriteLink(child);
    }
  }

  void WriteJoint(int parent, int child) {
    const char* child_name = mj_id2name(m_, mjOBJ_BODY, child);
    const double* pos = m_->body_pos + 3 * child;
    const double* quat = m_->body_quat + 4 * child;
    const std::string links = "<parent link=\"" +
                              Link(mj_id2name(m_, mjOBJ_BODY, parent)) +
                              "\"/><child link=\"" + Link(child_name) + "\"/>";
    if (m_->body_jntnum[child] == 0) {
      out_ << "  <joint name=\"" << child_name << "_fixed\" type=\"fixed\">"
           << links << Origin(pos, quat) << "</joint>\n";
      return;
    }
    const int j = m_->body_jntadr[child];
    const double* anchor = m_->jnt_pos + 3 * j;
    if (m_->body_jntnum[child] != 1 || m_->jnt_type[j] != mjJNT_HINGE ||
        anchor[0] != 0 || anchor[1] != 0 || anchor[2] != 0) {
      throw std::invalid_argument(
          std::string("arm_urdf: body '") + child_name +
          "' needs one hinge at its origin to become a URDF joint");
    }
    const double* axis = m_->jnt_axis + 3 * j;
    // MuJoCo rotates the body by (q - ref) about the axis: fold -ref into
    // the origin so that URDF's rotation by q gives the same frame.
    double unref[4], origin[4];
    mju_axisAngle2Quat(unref, axis, -m_->qpos0[m_->jnt_qposadr[j]]);
    mju_mulQuat(origin, quat, unref);
    const bool limited = m_->jnt_limited[j];
    const int actuator = ActuatorOf(m_, j);
    const double velocity =
        actuator >= 0 ? m_->actuator_ctrlrange[2 * actuator + 1] : 0.0;
    const double effort =
        actuator >= 0 ? m_->actuator_forcerange[2 * actuator + 1] : 0.0;
    out_ << "  <joint name=\"" << mj_id2name(m_, mjOBJ_JOINT, j) << "\" type=\""
         << (limited ? "revolute" : "continuous") << "\">" << links
         << Origin(pos, origin) << "<axis xyz=\"" << Triple(axis)
         << "\"/><limit ";
    if (limited) {
      out_ << "lower=\"" << Num(m_->jnt_range[2 * j]) << "\" upper=\""
           << Num(m_->jnt_range[2 * j + 1]) << "\" ";
    }
    out_ << "effort=\"" << Num(effort) << "\" velocity=\"" << Num(velocity)
         << "\"/></joint>\n";
  }

  const mjModel* m_;
  const std::string prefix_;
  std::ostringstream out_;
};

}  // namespace

std::string ArmUrdf(const mjModel* m, const std::string& frame_prefix) {
  const int root = mj_name2id(m, mjOBJ_BODY, kBaseFrame);
  if (root < 0)
    throw std::invalid_argument("arm_urdf: the model has no body 'base_link'");
  return UrdfWriter(m, frame_prefix).Write(root);
}

}  // namespace oril_sim_bridge
