#include "oril_sim_bridge/simulator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "oril_sim_bridge/kinematics.h"

namespace oril_sim_bridge {
namespace {

constexpr double kPi = 3.14159265358979323846;
// MuJoCo's warnings of a diverged state (it resets its data after each).
struct Divergence {
  int warning;
  const char* name;
};
constexpr std::array<Divergence, 3> kDivergences = {{
    {mjWARN_BADQPOS, "bad joint positions"},
    {mjWARN_BADQVEL, "bad joint velocities"},
    {mjWARN_BADQACC, "bad accelerations"},
}};
// Home: the tool this far above the basket centre, pointing down [m].
constexpr double kHomeHeight = 0.25;
// Initial arm joints are home plus uniform noise of this size [rad].
constexpr double kHomeNoise = 0.05;
// Placement area: object centres stay this far inside the basket walls [m].
constexpr double kPlaceHalf = 0.05;
constexpr double kSlideBlockHalf = 0.03;  // slide: the block's area

// Reward conditions [m].
constexpr double kReachTolerance = 0.03;
constexpr double kLiftHeight = 0.10;  // object centre above the table
constexpr double kOnFloorTolerance = 0.01;
constexpr double kInsertionXyTolerance = 0.012;
constexpr double kInsertionDepth = 0.02;  // peg bottom below fixture top
constexpr double kStackXyTolerance = 0.02;
constexpr double kStackZTolerance = 0.01;

Pose YawPose(double x, double y, double z, double yaw) {
  Pose p;
  p.position = {x, y, z};
  p.orientation = {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
  return p;
}

double Chebyshev(const Pose& a, const Pose& b) {
  return std::max(std::abs(a.position[0] - b.position[0]),
                  std::abs(a.position[1] - b.position[1]));
}

double HorizontalDistance(const Pose& a, const Pose& b) {
  return std::hypot(a.position[0] - b.position[0],
                    a.position[1] - b.position[1]);
}

JointVector FindHome(Task task) {
  Kinematics kin(task);
  JointVector q = {0, kPi + 0.3, kPi + 1.9, 0, 1.0, 0, 0, 0, 0};
  const double target[3] = {kBasketX, kBasketY, kHomeHeight};
  for (int it = 0; it < 3000; ++it) {
    kin.SetJoints(q);
    double lin[3], ang[3];
    Kinematics::PointDownTwist(kin.ToolPosition(), kin.ToolRotation(), target,
                               0.0, lin, ang, 1.0);
    const auto qd = kin.ArmVelocities(lin, ang);
    for (int i = 0; i < kNumArmJoints; ++i) q[i] += 0.05 * qd[i];
  }
  kin.SetJoints(q);
  const double* p = kin.ToolPosition();
  const double err =
      std::hypot(p[0] - target[0], p[1] - target[1], p[2] - target[2]);
  if (err > 1e-3) {
    throw std::runtime_error("home pose: inverse kinematics did not converge");
  }
  return q;
}

}  // namespace

std::vector<std::string> ObjectNames(Task task) {
  switch (task) {
    case Task::kReach:
      return {"target"};
    case Task::kLift:
      return {"object"};
    case Task::kSlide:
      return {"object", "zone"};
    case Task::kBox:
      return {"object", "box"};
    case Task::kInsertion:
      return {"peg", "hole"};
    case Task::kStack:
      return {"object", "base_block"};
  }
  return {};
}

Simulator::Simulator(const SimOptions& options) : options_(options) {
  if (!(options_.control_period > 0) || options_.episode_length <= 0) {
    throw std::invalid_argument(
        "SimOptions: control_period and episode_length must be positive");
  }
  substeps_ =
      std::max(1, static_cast<int>(std::lround(options_.control_period /
                                               options_.scene.timestep)));
  InstallMujocoErrorHandler();
  Reset(Task::kReach, 0);
}

MujocoModel& Simulator::SceneFor(Task task) {
  auto it = scenes_.find(task);
  if (it == scenes_.end()) {
    auto scene = std::make_unique<MujocoModel>(MujocoModel::FromXmlString(
        BuildSceneXml(task, options_.scene), TaskName(task) + ".xml"));
    it = scenes_.emplace(task, std::move(scene)).first;
  }
  return *it->second;
}

void Simulator::Reset(Task task, std::uint32_t seed) {
  MujocoModel& scene = SceneFor(task);
  if (current_ != &scene || task != task_) home_ = FindHome(task);
  current_ = &scene;
  task_ = task;
  seed_ = seed;
  for (int i = 0; i < kNumJoints; ++i) {
    const int joint = scene.Id(mjOBJ_JOINT, kJointNames[i]);
    qpos_adr_[i] = scene.model()->jnt_qposadr[joint];
    dof_adr_[i] = scene.model()->jnt_dofadr[joint];
  }
  mj_resetData(scene.model(), scene.data());
  PlaceObjects(seed);
  mj_forward(scene.model(), scene.data());
  step_ = 0;
  rewarded_steps_ = 0;
  aborted_ = false;
  ScoreObservation();
}

void Simulator::PlaceObjects(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * unit(rng);
  };
  JointVector q = home_;
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] += uniform(-kHomeNoise, kHomeNoise);
  }
  SetJointPositions(q);

  auto spot = [&](double half, double z) {
    return YawPose(kBasketX + uniform(-half, half),
                   kBasketY + uniform(-half, half), z, uniform(0, kPi / 2));
  };
  // Draws the goal, then the object until they are `separation` apart.
  auto pair = [&](double goal_half, double goal_z, double object_z,
                  double separation, double object_half = kPlaceHalf) {
    Pose goal = spot(goal_half, goal_z);
    Pose object = spot(object_half, object_z);
    while (Chebyshev(goal, object) < separation) {
      goal = spot(goal_half, goal_z);
      object = spot(object_half, object_z);
    }
    SetObjectPose("target", goal);
    SetObjectPose("object", object);
  };
  switch (task_) {
    case Task::kReach:
      SetObjectPose("target", YawPose(kBasketX + uniform(-0.08, 0.08),
                                      kBasketY + uniform(-0.08, 0.08),
                                      uniform(0.05, 0.2), 0));
      break;
    case Task::kLift: {
      const Pose object = spot(kPlaceHalf, kBlockHalf);
      SetObjectPose("object", object);
      lift_goal_ =
          YawPose(object.position[0], object.position[1], kLiftHeight, 0.0);
      break;
    }
    case Task::kSlide:
      // The block near the middle leaves room to push it from any side.
      pair(0.065, 0, kBlockHalf, 0.07, kSlideBlockHalf);
      break;
    case Task::kBox:
      pair(0.055, 0, kBlockHalf, kBoxInnerHalf + kBoxWall + 0.05);
      break;
    case Task::kInsertion:
      pair(0.06, 0, kPegHalfLength, kHoleHalf + kFixtureWall + 0.055);
      break;
    case Task::kStack:
      pair(kPlaceHalf, kBaseBlockHalf, kBlockHalf, 0.08);
      break;
  }
}

void Simulator::SetJointPositions(const JointVector& position) {
  mjData* d = current_->data();
  for (int i = 0; i < kNumJoints; ++i) {
    d->qpos[qpos_adr_[i]] = position[i];
    d->qvel[dof_adr_[i]] = 0;
  }
  mj_forward(current_->model(), d);
}

void Simulator::SetObjectPose(const std::string& body, const Pose& pose) {
  mjModel* m = current_->model();
  mjData* d = current_->data();
  const int id = current_->Id(mjOBJ_BODY, body);
  if (m->body_jntnum[id] == 1 &&
      m->jnt_type[m->body_jntadr[id]] == mjJNT_FREE) {
    const int joint = m->body_jntadr[id];
    double* qpos = d->qpos + m->jnt_qposadr[joint];
    for (int i = 0; i < 3; ++i) qpos[i] = pose.position[i];
    for (int i = 0; i < 4; ++i) qpos[3 + i] = pose.orientation[i];
    double* qvel = d->qvel + m->jnt_dofadr[joint];
    for (int i = 0; i < 6; ++i) qvel[i] = 0;
  } else {
    // A fixed body (zone, box, fixture, reach target): move it in the model.
    for (int i = 0; i < 3; ++i) m->body_pos[3 * id + i] = pose.position[i];
    for (int i = 0; i < 4; ++i) m->body_quat[4 * id + i] = pose.orientation[i];
  }
  mj_forward(m, d);
}

void Simulator::Step(const JointVector& velocity) {
  if (Done()) throw std::logic_error("Simulator::Step on a finished episode");
  const mjModel* m = current_->model();
  mjData* d = current_->data();
  for (int i = 0; i < kNumJoints; ++i) {
    const double v = std::isfinite(velocity[i]) ? velocity[i] : 0.0;
    d->ctrl[i] = std::clamp(v, -kVelocityLimits[i], kVelocityLimits[i]);
  }
  // MuJoCo answers a diverged state by resetting its data and counting a
  // warning: the episode's physics is gone, so the episode is too.
  std::array<int, kDivergences.size()> seen{};
  for (std::size_t w = 0; w < kDivergences.size(); ++w) {
    seen[w] = d->warning[kDivergences[w].warning].number;
  }
  try {
    for (int s = 0; s < substeps_; ++s) {
      // Gravity compensation of the arm and hand, as the Jaco's controller
      // does (bias forces of the previous substep).
      for (int i = 0; i < kNumJoints; ++i) {
        d->qfrc_applied[dof_adr_[i]] = d->qfrc_bias[dof_adr_[i]];
      }
      mj_step(m, d);
      for (std::size_t w = 0; w < kDivergences.size(); ++w) {
        const mjWarningStat& warning = d->warning[kDivergences[w].warning];
        if (warning.number != seen[w]) {
          throw SimulationError(
              std::string("MuJoCo: ") + kDivergences[w].name + " (dof " +
              std::to_string(warning.lastinfo) +
              "): the simulation diverged and MuJoCo reset it");
        }
      }
    }
  } catch (const SimulationError& error) {
    aborted_ = true;
    throw SimulationError(std::string(error.what()) + "; " + TaskName(task_) +
                          " episode (seed " + std::to_string(seed_) +
                          ") aborted at step " + std::to_string(step_));
  }
  // mj_step integrates qpos after computing positions: without this, the
  // frames, poses, images and reward of an observation would lag its joint
  // positions by one substep. The next mj_step recomputes all of it.
  mj_kinematics(m, d);
  mj_camlight(m, d);
  ++step_;
  if (!Done()) ScoreObservation();
}

void Simulator::ScoreObservation() {
  last_reward_ = TaskConditionHolds();
  if (last_reward_) ++rewarded_steps_;
}

bool Simulator::Succeeded() const {
  if (options_.success_fraction <= 0) return last_reward_;
  return rewarded_steps_ >=
         options_.success_fraction * options_.episode_length - 1e-9;
}

double Simulator::time() const { return step_ * options_.control_period; }

Pose Simulator::BodyPose(const std::string& body) const {
  const int id = current_->Id(mjOBJ_BODY, body);
  const mjData* d = current_->data();
  Pose p;
  for (int i = 0; i < 3; ++i) p.position[i] = d->xpos[3 * id + i];
  for (int i = 0; i < 4; ++i) p.orientation[i] = d->xquat[4 * id + i];
  return p;
}

Pose Simulator::ToolPose() const {
  const int id = current_->Id(mjOBJ_SITE, "tool_frame");
  const mjData* d = current_->data();
  Pose p;
  for (int i = 0; i < 3; ++i) p.position[i] = d->site_xpos[3 * id + i];
  mju_mat2Quat(p.orientation.data(), d->site_xmat + 9 * id);
  return p;
}

Pose Simulator::ObjectPose() const {
  return BodyPose(task_ == Task::kReach ? "target" : "object");
}

Pose Simulator::GoalPose() const {
  return task_ == Task::kLift ? lift_goal_ : BodyPose("target");
}

AgentObservation Simulator::Observe() const {
  AgentObservation obs;
  obs.task = task_;
  obs.step = step_;
  const mjData* d = current_->data();
  for (int i = 0; i < kNumJoints; ++i) {
    obs.position[i] = d->qpos[qpos_adr_[i]];
    obs.velocity[i] = d->qvel[dof_adr_[i]];
  }
  if (task_ != Task::kReach) obs.objects.push_back(BodyPose("object"));
  if (task_ != Task::kLift) obs.objects.push_back(BodyPose("target"));
  return obs;
}

bool Simulator::TaskConditionHolds() const {
  const Pose target = task_ == Task::kLift ? Pose{} : BodyPose("target");
  if (task_ == Task::kReach) {
    const Pose tool = ToolPose();
    return std::hypot(tool.position[0] - target.position[0],
                      tool.position[1] - target.position[1],
                      tool.position[2] - target.position[2]) < kReachTolerance;
  }
  const Pose object = BodyPose("object");
  const double z = object.position[2];
  switch (task_) {
    case Task::kReach:
      return false;
    case Task::kLift:
      return z > kLiftHeight;
    case Task::kSlide:
      return Chebyshev(object, target) <= kZoneHalf &&
             z < kBlockHalf + kOnFloorTolerance;
    case Task::kBox:
      return Chebyshev(object, target) < kBoxInnerHalf && z < kBoxWallHeight;
    case Task::kInsertion: {
      // Peg axis = body z axis; its lowest point along it.
      const auto& q = object.orientation;
      const double axis_z = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
      const double bottom = z - kPegHalfLength * std::abs(axis_z);
      return HorizontalDistance(object, target) < kInsertionXyTolerance &&
             bottom < kFixtureHeight - kInsertionDepth;
    }
    case Task::kStack: {
      const double dz = z - target.position[2];
      if (HorizontalDistance(object, target) >= kStackXyTolerance ||
          std::abs(dz - kBlockHalf - kBaseBlockHalf) > kStackZTolerance ||
          target.position[2] > kBaseBlockHalf + kOnFloorTolerance) {
        return false;
      }
      // Released: no finger touches the top block.
      const mjModel* m = current_->model();
      const mjData* d = current_->data();
      const int object_body = current_->Id(mjOBJ_BODY, "object");
      for (int c = 0; c < d->ncon; ++c) {
        const int b1 = m->geom_bodyid[d->contact[c].geom1];
        const int b2 = m->geom_bodyid[d->contact[c].geom2];
        const int other =
            b1 == object_body ? b2 : (b2 == object_body ? b1 : -1);
        if (other >= 0 &&
            std::string(mj_id2name(m, mjOBJ_BODY, other)).find("finger") !=
                std::string::npos) {
          return false;
        }
      }
      return true;
    }
  }
  return false;
}

}  // namespace oril_sim_bridge
