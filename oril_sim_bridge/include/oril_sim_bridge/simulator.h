// The simulation core: one task scene, seeded resets, velocity control with
// physics substeps, sparse ground-truth rewards and episode bookkeeping.
// ROS-free; the bridge node wraps it.
#ifndef ORIL_SIM_BRIDGE_SIMULATOR_H_
#define ORIL_SIM_BRIDGE_SIMULATOR_H_

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "oril_sim_bridge/mujoco_model.h"
#include "oril_sim_bridge/scene.h"

namespace oril_sim_bridge {

using JointVector = std::array<double, kNumJoints>;

// A rigid pose in the world frame: position [m], unit quaternion (w, x, y, z).
struct Pose {
  std::array<double, 3> position{};
  std::array<double, 4> orientation{1, 0, 0, 0};
};

struct SimOptions {
  SceneOptions scene;
  // Control period [s]: one Step() covers it with physics substeps.
  double control_period = 0.05;
  // Control steps per episode.
  int episode_length = 400;
  // Outcome rule. 0: SUCCESS iff the task condition holds on the last
  // observation of the episode. > 0: SUCCESS iff it holds on at least this
  // fraction of the episode's observations (0.5: the paper's "at least half
  // the steps rewarded").
  double success_fraction = 0.0;
};

// The sim.yaml keys of SimOptions, each named once: visit(key, field) for
// every one. The bridge node reads them as parameters, the in-process
// evaluator from the file.
template <typename Visit>
void VisitSimKeys(SimOptions& o, Visit&& visit) {
  visit("control_period", o.control_period);
  visit("timestep", o.scene.timestep);
  visit("episode_length", o.episode_length);
  visit("success_fraction", o.success_fraction);
  visit("image_width", o.scene.image_width);
  visit("image_height", o.scene.image_height);
  visit("fast_render", o.scene.fast_render);
  visit("camera_fovy", o.scene.camera_fovy);
  visit("camera_target_x", o.scene.camera_target_x);
  visit("camera_target_y", o.scene.camera_target_y);
  visit("camera_target_z", o.scene.camera_target_z);
  visit("shadow_size", o.scene.shadow_size);
  visit("side_camera", o.scene.side_camera);
}

// What a scripted agent may read: the joint state and the task objects.
struct AgentObservation {
  Task task = Task::kReach;
  int step = 0;
  JointVector position{};  // [rad]
  JointVector velocity{};  // [rad/s]
  // Task objects (see ObjectNames()): [0] the object the hand moves (the
  // reach target for `reach`), [1] the goal (zone, box, hole, lower block).
  std::vector<Pose> objects;
};

// Names of the poses in AgentObservation::objects / `object_poses`.
std::vector<std::string> ObjectNames(Task task);

class Simulator {
 public:
  explicit Simulator(const SimOptions& options = {});

  // Starts an episode of `task`: same seed, same initial scene.
  void Reset(Task task, std::uint32_t seed);
  // Applies joint velocities [rad/s] (clipped to the limits) for one control
  // period, then scores the new state. Calling it on a finished episode
  // throws std::logic_error. If MuJoCo errs or finds the state diverged (it
  // then resets its data), throws SimulationError naming the step and the
  // episode is over (aborted()); Reset starts a valid one.
  void Step(const JointVector& velocity);

  // State of the current step.
  AgentObservation Observe() const;
  Pose ToolPose() const;
  // Pose of a body of the scene, in the world frame.
  Pose BodyPose(const std::string& body) const;
  // The task's two frames of progress, in the world frame. Object: what the
  // hand moves (the reach target on `reach`). Goal: where the task wants it
  // (the zone, box, hole or lower block; the reach target; for `lift` the
  // point kLiftHeight above the table over the object's start, axes of the
  // world). The tool in the object's frame and the object in the goal's
  // frame measure progress without naming the episode.
  Pose ObjectPose() const;
  Pose GoalPose() const;
  // The task condition on the current state (reward 1 iff true).
  bool TaskConditionHolds() const;
  double Reward() const { return TaskConditionHolds() ? 1.0 : 0.0; }

  Task task() const { return task_; }
  std::uint32_t seed() const { return seed_; }
  // Control steps taken in this episode; observation index of the state.
  int step() const { return step_; }
  bool Done() const { return aborted_ || step_ >= options_.episode_length; }
  // The episode ended in a SimulationError (see Step).
  bool aborted() const { return aborted_; }
  // Rewarded observations so far (observations 0 .. min(step, length-1)).
  int rewarded_steps() const { return rewarded_steps_; }
  // Outcome per SimOptions::success_fraction; meaningful once Done().
  bool Succeeded() const;
  double time() const;  // simulated time in this episode [s]

  const SimOptions& options() const { return options_; }
  void set_episode_length(int steps) { options_.episode_length = steps; }
  int substeps() const { return substeps_; }

  const mjModel* model() const { return current_->model(); }
  const mjData* data() const { return current_->data(); }
  MujocoModel& mujoco() { return *current_; }

  // For tests and demonstrations: place things by hand, then mj_forward.
  void SetJointPositions(const JointVector& position);
  void SetObjectPose(const std::string& body, const Pose& pose);
  // Home joint configuration of the current scene (tool above the basket).
  const JointVector& home() const { return home_; }

 private:
  MujocoModel& SceneFor(Task task);
  void PlaceObjects(std::uint32_t seed);
  void ScoreObservation();

  SimOptions options_;
  std::map<Task, std::unique_ptr<MujocoModel>> scenes_;
  MujocoModel* current_ = nullptr;
  Task task_ = Task::kReach;
  std::uint32_t seed_ = 0;
  int substeps_ = 10;
  int step_ = 0;
  int rewarded_steps_ = 0;
  bool aborted_ = false;
  bool last_reward_ = false;
  JointVector home_{};
  Pose lift_goal_;  // lift: above the object's start
  std::array<int, kNumJoints> qpos_adr_{};
  std::array<int, kNumJoints> dof_adr_{};
};

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_SIMULATOR_H_
