// The simulated Jaco 2 class arm, its 3-finger hand, the basket and the
// objects of each task, as MJCF that we generate ourselves. ROS-free.
#ifndef ORIL_SIM_BRIDGE_SCENE_H_
#define ORIL_SIM_BRIDGE_SCENE_H_

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace oril_sim_bridge {

// The six tasks. See README.md for goals and reward conditions.
enum class Task { kReach, kLift, kSlide, kBox, kInsertion, kStack };

// Task name as used on topics and in parameters ("reach", "lift", ...).
std::string TaskName(Task task);
// Parses a task name; throws std::invalid_argument naming the known tasks.
Task ParseTask(const std::string& name);
// Every task, in declaration order.
const std::vector<Task>& AllTasks();

// Number of joints the arm and hand expose: 6 arm + 3 finger joints.
constexpr int kNumJoints = 9;
constexpr int kNumArmJoints = 6;
// Names as the Kinova driver names a Jaco 2 (j2n6s300).
extern const std::array<const char*, kNumJoints> kJointNames;
// Velocity limit of each joint [rad/s]: 36 deg/s for joints 1-3, 48 deg/s
// for joints 4-6, 1 rad/s for the fingers.
extern const std::array<double, kNumJoints> kVelocityLimits;

// Geometry shared by the scene, the tasks and the scripted agents [m].
constexpr double kBasketX = 0.45;         // basket centre, world x
constexpr double kBasketY = 0.0;          // basket centre, world y
constexpr double kBasketHalf = 0.10;      // 20 x 20 cm inside
constexpr double kBlockHalf = 0.02;       // the main cube's half size
constexpr double kBaseBlockHalf = 0.025;  // stack: the lower cube
constexpr double kPegHalf = 0.02;         // square peg, 4 cm wide
constexpr double kPegHalfLength = 0.03;   // 6 cm tall peg
constexpr double kHoleHalf = 0.027;       // square hole, 5.4 cm wide
constexpr double kFixtureHeight = 0.04;   // insertion fixture height
constexpr double kFixtureWall = 0.008;    // fixture wall thickness
constexpr double kBoxInnerHalf = 0.04;    // box: 8 x 8 cm inside
constexpr double kBoxWallHeight = 0.04;
constexpr double kBoxWall = 0.004;   // box wall thickness
constexpr double kZoneHalf = 0.035;  // slide: 7 x 7 cm target zone

struct SceneOptions {
  // Offscreen framebuffer / camera image size [px].
  int image_width = 64;
  int image_height = 64;
  // true: no shadows, no multisampling (Mesa's software rasteriser; ~40x faster
  // software rendering). false: MuJoCo's default quality.
  bool fast_render = true;
  // Physics timestep [s].
  double timestep = 0.005;
  // The camera "front": its vertical field of view [deg], and the world
  // point it looks at [m] from where it stands (0.85, 0, 0.45); NaN = the
  // default view (towards (0.37, 0, 0) on the table, the whole workspace).
  // A narrower view of the basket makes its objects larger in the image.
  double camera_fovy = 45.0;
  double camera_target_x = std::numeric_limits<double>::quiet_NaN();
  double camera_target_y = std::numeric_limits<double>::quiet_NaN();
  double camera_target_z = std::numeric_limits<double>::quiet_NaN();
  // Shadows of the scene's light [px of its shadow map]; 0 = none. A
  // floating reach target's depth along the camera's view is invisible
  // without its shadow on the basket floor (results/camera_levers/).
  int shadow_size = 0;
  // A second camera "side", looking across the front camera's view at the
  // basket from its side; false = the scene has only "front".
  bool side_camera = false;
};

// The camera's MJCF "xyaxes" (its x axis right, y axis up) looking from
// `from` at `at`, both world [m]; the view must not be vertical.
std::string CameraAxes(const std::array<double, 3>& from,
                       const std::array<double, 3>& at);

// MJCF of the arm, hand, basket, camera "front" and the objects of `task`.
std::string BuildSceneXml(Task task, const SceneOptions& options = {});

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_SCENE_H_
