#include "oril_sim_bridge/scene.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace oril_sim_bridge {

const std::array<const char*, kNumJoints> kJointNames = {
    "j2n6s300_joint_1",        "j2n6s300_joint_2",
    "j2n6s300_joint_3",        "j2n6s300_joint_4",
    "j2n6s300_joint_5",        "j2n6s300_joint_6",
    "j2n6s300_joint_finger_1", "j2n6s300_joint_finger_2",
    "j2n6s300_joint_finger_3"};

namespace {
constexpr double kLargeJointLimit = 36.0 * 3.14159265358979323846 / 180.0;
constexpr double kSmallJointLimit = 48.0 * 3.14159265358979323846 / 180.0;
constexpr double kFingerLimit = 1.0;
}  // namespace

const std::array<double, kNumJoints> kVelocityLimits = {
    kLargeJointLimit, kLargeJointLimit, kLargeJointLimit,
    kSmallJointLimit, kSmallJointLimit, kSmallJointLimit,
    kFingerLimit,     kFingerLimit,     kFingerLimit};

std::string TaskName(Task task) {
  switch (task) {
    case Task::kReach:
      return "reach";
    case Task::kLift:
      return "lift";
    case Task::kSlide:
      return "slide";
    case Task::kBox:
      return "box";
    case Task::kInsertion:
      return "insertion";
    case Task::kStack:
      return "stack";
  }
  return "unknown";
}

const std::vector<Task>& AllTasks() {
  static const std::vector<Task> tasks = {Task::kReach,     Task::kLift,
                                          Task::kSlide,     Task::kBox,
                                          Task::kInsertion, Task::kStack};
  return tasks;
}

Task ParseTask(const std::string& name) {
  std::string known;
  for (Task task : AllTasks()) {
    if (TaskName(task) == name) return task;
    known += (known.empty() ? "" : ", ") + TaskName(task);
  }
  throw std::invalid_argument("unknown task '" + name + "' (known: " + known +
                              ")");
}

namespace {

// Arm link lengths [m], after the Jaco 2 (D1 0.2755, D2 0.41, D3 0.2073,
// wrist offsets 0.0743, hand 0.1687), with orthogonal wrist axes.
constexpr char kArm[] = R"(
    <body name="base_link" pos="0 0 0">
      <geom class="arm_visual" type="cylinder" size="0.045 0.075" pos="0 0 0.075" mass="1"/>
      <body name="j2n6s300_link_1" pos="0 0 0.15">
        <joint name="j2n6s300_joint_1" class="large" axis="0 0 1"/>
        <geom class="arm_visual" type="cylinder" size="0.04 0.06" pos="0 0 0.06" mass="0.75"/>
        <body name="j2n6s300_link_2" pos="0 0 0.1255">
          <joint name="j2n6s300_joint_2" class="large" axis="0 1 0" ref="3.14159265" range="0.82 5.46" limited="true"/>
          <geom class="arm_visual" type="capsule" fromto="0 0 0 0 0 0.41" size="0.035" mass="0.9"/>
          <body name="j2n6s300_link_3" pos="0 0 0.41">
            <joint name="j2n6s300_joint_3" class="large" axis="0 1 0" ref="3.14159265" range="0.33 5.95" limited="true"/>
            <geom class="arm_visual" type="capsule" fromto="0 0 0 0 0 0.2073" size="0.03" mass="0.6"/>
            <body name="j2n6s300_link_4" pos="0 0 0.2073">
              <joint name="j2n6s300_joint_4" class="small" axis="0 0 1"/>
              <geom class="arm_visual" type="capsule" fromto="0 0 0 0 0 0.0743" size="0.028" mass="0.4"/>
              <body name="j2n6s300_link_5" pos="0 0 0.0743">
                <joint name="j2n6s300_joint_5" class="small" axis="0 1 0"/>
                <geom class="arm_visual" type="capsule" fromto="0 0 0 0 0 0.0743" size="0.028" mass="0.4"/>
                <body name="j2n6s300_link_6" pos="0 0 0.0743">
                  <joint name="j2n6s300_joint_6" class="small" axis="0 0 1"/>
                  <geom class="hand" type="cylinder" size="0.035 0.04" pos="0 0 0.045" mass="0.5" rgba="0.15 0.15 0.17 1"/>
                  <site name="tool_frame" pos="0 0 0.15" size="0.005" rgba="1 1 0 0"/>
                  <body name="j2n6s300_link_finger_1" pos="0.03 0 0.09" axisangle="0 1 0 0.7">
                    <joint name="j2n6s300_joint_finger_1" class="finger" axis="0 -1 0"/>
                    <geom class="finger" fromto="0 0 0 0 0 0.075"/>
                  </body>
                  <body name="j2n6s300_link_finger_2" pos="-0.03 0.012 0.09" axisangle="0 1 0 -0.7">
                    <joint name="j2n6s300_joint_finger_2" class="finger" axis="0 1 0"/>
                    <geom class="finger" fromto="0 0 0 0 0 0.075"/>
                  </body>
                  <body name="j2n6s300_link_finger_3" pos="-0.03 -0.012 0.09" axisangle="0 1 0 -0.7">
                    <joint name="j2n6s300_joint_finger_3" class="finger" axis="0 1 0"/>
                    <geom class="finger" fromto="0 0 0 0 0 0.075"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
)";

std::string Format(const char* format, double a, double b, double c,
                   double d = 0, double e = 0, double f = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c, d, e, f);
  return buffer;
}

// Four walls around a square of inner half size `inner`, thickness `t`,
// height `h`, as geoms of the current body (origin at the floor centre).
std::string Walls(double inner, double t, double h, const std::string& cls) {
  std::ostringstream out;
  const double o = inner + t;
  const double sizes[4][2] = {{t, o}, {t, o}, {inner, t}, {inner, t}};
  const double centres[4][2] = {{o, 0}, {-o, 0}, {0, o}, {0, -o}};
  for (int i = 0; i < 4; ++i) {
    out << "<geom class=\"" << cls << "\" type=\"box\" size=\"" << sizes[i][0]
        << " " << sizes[i][1] << " " << h / 2 << "\" pos=\"" << centres[i][0]
        << " " << centres[i][1] << " " << h / 2 << "\"/>\n";
  }
  return out.str();
}

std::string TaskObjects(Task task) {
  std::string out;
  const std::string block = Format(
      "<body name=\"object\" pos=\"%g %g %g\"><freejoint name=\"object\"/>"
      "<geom class=\"object\" type=\"box\" size=\"%g %g %g\" "
      "rgba=\"0.85 0.2 0.15 1\" mass=\"0.1\"/></body>\n",
      kBasketX, kBasketY, kBlockHalf, kBlockHalf, kBlockHalf, kBlockHalf);
  switch (task) {
    case Task::kReach:
      out += Format(
          "<body name=\"target\" pos=\"%g %g 0.1\"><site name=\"target\" "
          "type=\"sphere\" size=\"0.015\" rgba=\"0.9 0.15 0.1 1\"/></body>\n",
          kBasketX, kBasketY, 0);
      break;
    case Task::kLift:
      out += block;
      break;
    case Task::kSlide:
      out += block;
      out += Format(
          "<body name=\"target\" pos=\"%g %g 0\"><geom name=\"zone\" "
          "type=\"box\" size=\"%g %g 0.001\" pos=\"0 0 0.001\" contype=\"0\" "
          "conaffinity=\"0\" rgba=\"0.2 0.75 0.25 1\"/></body>\n",
          kBasketX, kBasketY, kZoneHalf, kZoneHalf);
      break;
    case Task::kBox:
      out += block;
      out += Format("<body name=\"target\" pos=\"%g %g 0\">\n", kBasketX,
                    kBasketY, 0);
      out += Walls(kBoxInnerHalf, kBoxWall, kBoxWallHeight, "box_wall");
      out += "</body>\n";
      break;
    case Task::kInsertion:
      out += Format(
          "<body name=\"object\" pos=\"%g %g %g\"><freejoint name=\"object\"/>"
          "<geom class=\"object\" type=\"box\" size=\"%g %g %g\" "
          "rgba=\"0.85 0.2 0.15 1\" mass=\"0.1\"/></body>\n",
          kBasketX, kBasketY, kPegHalfLength, kPegHalf, kPegHalf,
          kPegHalfLength);
      out += Format("<body name=\"target\" pos=\"%g %g 0\">\n", kBasketX,
                    kBasketY, 0);
      out += Walls(kHoleHalf, kFixtureWall, kFixtureHeight, "fixture");
      out += "</body>\n";
      break;
    case Task::kStack:
      out += block;
      out += Format(
          "<body name=\"target\" pos=\"%g %g %g\"><freejoint name=\"target\"/>"
          "<geom class=\"object\" type=\"box\" size=\"%g %g %g\" "
          "rgba=\"0.2 0.35 0.85 1\" mass=\"0.3\"/></body>\n",
          kBasketX, kBasketY, kBaseBlockHalf, kBaseBlockHalf, kBaseBlockHalf,
          kBaseBlockHalf);
      break;
  }
  return out;
}

}  // namespace

std::string CameraAxes(const std::array<double, 3>& from,
                       const std::array<double, 3>& at) {
  const double f[3] = {at[0] - from[0], at[1] - from[1], at[2] - from[2]};
  // x = forward x up (right), y = x x forward (up); MuJoCo normalises.
  const double x[3] = {f[1], -f[0], 0.0};
  const double norm = std::hypot(x[0], x[1]);
  if (!(norm > 1e-9)) {
    throw std::invalid_argument("camera: a vertical view has no up direction");
  }
  const double y[3] = {x[1] * f[2] - x[2] * f[1], x[2] * f[0] - x[0] * f[2],
                       x[0] * f[1] - x[1] * f[0]};
  char text[160];
  std::snprintf(text, sizeof(text), "%.6g %.6g %.6g %.6g %.6g %.6g",
                x[0] / norm, x[1] / norm, x[2] / norm, y[0], y[1], y[2]);
  return text;
}

std::string BuildSceneXml(Task task, const SceneOptions& options) {
  std::ostringstream xml;
  xml << "<mujoco model=\"oril_jaco_" << TaskName(task) << "\">\n";
  xml << "<compiler angle=\"radian\"/>\n";
  xml << "<option timestep=\"" << options.timestep
      << "\" integrator=\"Euler\" cone=\"elliptic\"/>\n";
  xml << "<visual><global offwidth=\"" << options.image_width
      << "\" offheight=\"" << options.image_height << "\"/>";
  if (options.shadow_size < 0) {
    throw std::invalid_argument("shadow_size must be >= 0 [px]");
  }
  if (options.fast_render) {
    xml << "<quality shadowsize=\"" << options.shadow_size
        << "\" offsamples=\"0\" numslices=\"12\" numstacks=\"6\" "
           "numquads=\"1\"/>";
  } else if (options.shadow_size > 0) {
    xml << "<quality shadowsize=\"" << options.shadow_size << "\"/>";
  }
  xml << "<headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.5 0.5 0.5\"/>";
  xml << "</visual>\n";
  xml << R"(<default>
  <joint damping="0.01"/>
  <default class="large"><joint armature="4"/></default>
  <default class="small"><joint armature="2"/></default>
  <default class="finger">
    <joint armature="0.1" damping="0.1" range="0 1.4" limited="true"/>
    <geom type="capsule" size="0.009" mass="0.03" friction="1.5 0.02 0.002" condim="4" solref="0.01 1" rgba="0.2 0.2 0.22 1"/>
  </default>
  <default class="arm_visual"><geom contype="0" conaffinity="0" rgba="0.25 0.27 0.3 1"/></default>
  <default class="hand"><geom contype="1" conaffinity="1"/></default>
  <default class="object"><geom friction="1.5 0.02 0.002" condim="4" solref="0.01 1"/></default>
  <default class="basket"><geom rgba="0.55 0.45 0.3 1"/></default>
  <default class="box_wall"><geom rgba="0.3 0.55 0.8 1"/></default>
  <default class="fixture"><geom rgba="0.3 0.55 0.8 1"/></default>
</default>
<worldbody>
)";
  xml << "  <light directional=\"true\" pos=\"0.4 0.4 2\" dir=\"-0.2 -0.2 -1\" "
         "diffuse=\"0.5 0.5 0.5\" castshadow=\""
      << (options.shadow_size > 0 ? "true" : "false") << "\"/>\n";
  xml << "  <geom name=\"table\" type=\"plane\" size=\"1.5 1.5 1.5\" "
         "rgba=\"0.72 0.72 0.7 1\"/>\n";
  const bool aimed = std::isfinite(options.camera_target_x) &&
                     std::isfinite(options.camera_target_y) &&
                     std::isfinite(options.camera_target_z);
  if (!(options.camera_fovy > 0.0 && options.camera_fovy < 180.0)) {
    throw std::invalid_argument("camera_fovy must be in (0, 180) [deg]");
  }
  xml << "  <camera name=\"front\" pos=\"0.85 0 0.45\" xyaxes=\""
      << (aimed ? CameraAxes({0.85, 0.0, 0.45},
                             {options.camera_target_x, options.camera_target_y,
                              options.camera_target_z})
                : "0 1 0 -0.681 0 0.732")
      << "\" fovy=\"" << options.camera_fovy << "\"/>\n";
  if (options.side_camera) {
    xml << "  <camera name=\"side\" pos=\"0.45 0.45 0.28\" xyaxes=\""
        << CameraAxes({0.45, 0.45, 0.28}, {0.45, 0.0, 0.1})
        << "\" fovy=\"45\"/>\n";
  }
  xml << kArm;
  xml << Format("<body name=\"basket\" pos=\"%g %g 0\">\n", kBasketX, kBasketY,
                0);
  xml << Walls(kBasketHalf, 0.01, 0.06, "basket");
  xml << "</body>\n";
  xml << TaskObjects(task);
  xml << "</worldbody>\n<actuator>\n";
  for (int i = 0; i < kNumJoints; ++i) {
    const bool finger = i >= kNumArmJoints;
    const double kv = finger ? 10 : 500;
    // The thumb (finger 1) opposes two fingers: twice their force keeps a
    // grasped object centred.
    const double force =
        finger ? (i == kNumArmJoints ? 0.6 : 0.3) : (i < 3 ? 30.5 : 6.8);
    char line[320];
    std::snprintf(line, sizeof(line),
                  "<velocity name=\"%s\" joint=\"%s\" kv=\"%g\" "
                  "ctrllimited=\"true\" ctrlrange=\"%.12g %.12g\" "
                  "forcelimited=\"true\" forcerange=\"%g %g\"/>\n",
                  kJointNames[i], kJointNames[i], kv, -kVelocityLimits[i],
                  kVelocityLimits[i], -force, force);
    xml << line;
  }
  xml << "</actuator>\n</mujoco>\n";
  return xml.str();
}

}  // namespace oril_sim_bridge
