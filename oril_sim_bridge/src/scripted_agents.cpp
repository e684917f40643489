#include "oril_sim_bridge/scripted_agents.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace oril_sim_bridge {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Expert geometry [m].
constexpr double kApproachClearance = 0.07;  // above the grasp point
constexpr double kApproachTolerance = 0.01;
constexpr double kDescendTolerance = 0.006;
constexpr double kCentredTolerance = 0.004;
constexpr double kYawTolerance = 0.06;  // [rad]
constexpr double kPlaceTolerance = 0.006;
constexpr double kLostGraspDistance = 0.05;  // object left the hand
constexpr double kRetreatHeight = 0.25;
constexpr int kGraspSteps = 16;  // closing time, control steps
constexpr int kReleaseSteps = 12;
constexpr int kStallSteps = 10;
constexpr int kMaxDescendSteps = 60;
// Pushing (slide) [m, m/s]: tool height, gap behind the block before the
// push, how far the block may leave the push line, how deep into the zone.
constexpr double kPushHeight = 0.02;
constexpr double kPushStandoff = 0.02;
constexpr double kPushDrift = 0.015;
constexpr double kPushMargin = 0.01;
constexpr double kPushSpeed = 0.05;
constexpr double kPushGainHint = 6.0;  // Kinematics' position gain [1/s]
// Grasp point above a cube's centre [m]: the cube sits deep in the hand.
constexpr double kBlockGraspDz = 0.012;
// Finger angle of the open, pre-shaped hand [rad] (tips ~4 cm off centre),
// and the gain that drives the fingers there [1/s].
constexpr double kFingerOpen = 0.55;
constexpr double kFingerGain = 5.0;

double Wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

double Yaw(const Pose& p) {
  const auto& q = p.orientation;
  return std::atan2(2 * (q[1] * q[2] + q[0] * q[3]),
                    1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

double Norm3(const double a[3], const double b[3]) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) +
                   (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// Angle reduced to [-pi/4, pi/4] (square symmetry).
double WrapQuarter(double a) {
  while (a > kPi / 4) a -= kPi / 2;
  while (a < -kPi / 4) a += kPi / 2;
  return a;
}

// Free length from (x, y) to the basket walls along +-(cos a, sin a) [m].
double Room(double x, double y, double a) {
  const double d[2] = {x - kBasketX, y - kBasketY};
  const double u[2] = {std::cos(a), std::sin(a)};
  double room = 1e9;
  for (double sign : {1.0, -1.0}) {
    for (int i = 0; i < 2; ++i) {
      const double ui = sign * u[i];
      if (std::abs(ui) < 1e-9) continue;
      room =
          std::min(room, ((ui > 0 ? kBasketHalf : -kBasketHalf) - d[i]) / ui);
    }
  }
  return room;
}

// Free length from p along +-(cos a, sin a) to a disc (centre c, radius r).
double RoomToDisc(const double p[2], const double c[2], double r, double a) {
  const double u[2] = {std::cos(a), std::sin(a)};
  const double d[2] = {c[0] - p[0], c[1] - p[1]};
  const double perp = std::abs(u[0] * d[1] - u[1] * d[0]);
  if (perp >= r) return 1e9;
  return std::abs(u[0] * d[0] + u[1] * d[1]) - std::sqrt(r * r - perp * perp);
}

// Radius of a disc around the goal that the open fingers should avoid [m].
double GoalRadius(Task task) {
  switch (task) {
    case Task::kBox:
      return 1.3 * (kBoxInnerHalf + kBoxWall);
    case Task::kInsertion:
      return 1.3 * (kHoleHalf + kFixtureWall);
    case Task::kStack:
      return 1.3 * kBaseBlockHalf;
    default:
      return 0.0;
  }
}

}  // namespace

Kinematics& ExpertAgent::KinematicsFor(Task task) {
  auto it = kinematics_.find(task);
  if (it == kinematics_.end()) {
    it = kinematics_.emplace(task, std::make_unique<Kinematics>(task)).first;
  }
  return *it->second;
}

void ExpertAgent::Reset(Task task, std::uint32_t seed) {
  task_ = task;
  rng_.seed(seed ^ 0x9e3779b9u);
  phase_ = Phase::kApproach;
  phase_steps_ = 0;
  stalled_steps_ = 0;
  last_error_ = 1e9;
  other_goal_ = {0, 0, -1};
  start_yaw_known_ = false;
  KinematicsFor(task);
}

void ExpertAgent::SetPhase(Phase phase) {
  phase_ = phase;
  phase_steps_ = 0;
  stalled_steps_ = 0;
  last_error_ = 1e9;
}

bool ExpertAgent::Push(const AgentObservation& obs, const double* tool,
                       double goal[3]) {
  // Closed fingers make a paddle; the tool pushes the block along the line
  // from behind it to the zone's centre, slowly, and re-approaches from
  // behind when the block drifts off that line.
  const double* o = obs.objects.at(0).position.data();
  const double* zone = obs.objects.at(1).position.data();
  double d[2] = {zone[0] - o[0], zone[1] - o[1]};
  const double remaining = std::hypot(d[0], d[1]);
  if (remaining > 1e-9) {
    d[0] /= remaining;
    d[1] /= remaining;
  }
  const double behind = kBlockHalf + kPushStandoff;
  // Block position relative to the tool, along and across the push line.
  const double rel[2] = {o[0] - tool[0], o[1] - tool[1]};
  const double across = std::abs(rel[0] * d[1] - rel[1] * d[0]);
  ++phase_steps_;
  switch (phase_) {
    case Phase::kApproach:  // above the spot behind the block
      goal[0] = o[0] - d[0] * behind;
      goal[1] = o[1] - d[1] * behind;
      goal[2] = kPushHeight + 0.06;
      if (Norm3(tool, goal) < kApproachTolerance) SetPhase(Phase::kDescend);
      break;
    case Phase::kDescend:  // down behind it
      goal[0] = o[0] - d[0] * behind;
      goal[1] = o[1] - d[1] * behind;
      goal[2] = kPushHeight;
      if (Norm3(tool, goal) < kDescendTolerance ||
          phase_steps_ > kMaxDescendSteps) {
        SetPhase(Phase::kCarry);
      }
      break;
    case Phase::kCarry:  // push: the tool goes where it stands when done
      goal[0] = zone[0] - d[0] * (behind - kPushStandoff);
      goal[1] = zone[1] - d[1] * (behind - kPushStandoff);
      goal[2] = kPushHeight;
      if (std::max(std::abs(zone[0] - o[0]), std::abs(zone[1] - o[1])) <
          kZoneHalf - kPushMargin) {
        SetPhase(Phase::kRetreat);
      } else if (across > kPushDrift) {
        SetPhase(Phase::kLift);  // up, then approach again
      }
      break;
    case Phase::kLift:
      goal[2] = kPushHeight + 0.07;
      if (tool[2] > kPushHeight + 0.06) SetPhase(Phase::kApproach);
      break;
    default:  // kRetreat
      SetPhase(Phase::kRetreat);
      goal[2] = kRetreatHeight;
      break;
  }
  // Push slowly so the block slides rather than tumbles.
  if (phase_ == Phase::kCarry) {
    const double dx = goal[0] - tool[0], dy = goal[1] - tool[1];
    const double n = std::hypot(dx, dy);
    const double step = kPushSpeed / kPushGainHint;
    if (n > step) {
      goal[0] = tool[0] + dx / n * step;
      goal[1] = tool[1] + dy / n * step;
    }
  }
  return true;  // fingers closed throughout
}

double ExpertAgent::Uniform(double lo, double hi) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return lo + (hi - lo) * unit(rng_);
}

JointVector ExpertAgent::Act(const AgentObservation& obs) {
  Kinematics& kin = KinematicsFor(obs.task);
  kin.SetJoints(obs.position);
  const double* tool = kin.ToolPosition();
  // The wrist yaw of the episode's first observation is held whenever no
  // grasp asks for another. Taken on the first Act after Reset, not from
  // obs.step, so the agent acts alike whatever builds its observations.
  if (!start_yaw_known_) {
    start_yaw_ = kin.ToolYaw();
    start_yaw_known_ = true;
  }
  double goal[3] = {tool[0], tool[1], tool[2]};
  double yaw = start_yaw_;
  bool close = false;
  if (obs.task == Task::kReach) {
    ReachGoal(obs, goal);
  } else if (obs.task == Task::kSlide && !other_task_) {
    close = Push(obs, tool, goal);
  } else {
    const Plan plan = PickAndPlacePlan(obs);
    PickAndPlaceStep(kin, obs, plan, goal, &yaw, &close);
  }
  double linear[3], angular[3];
  Kinematics::PointDownTwist(tool, kin.ToolRotation(), goal, yaw, linear,
                             angular);
  const auto arm = kin.ArmVelocities(linear, angular);
  JointVector action{};
  for (int i = 0; i < kNumArmJoints; ++i) action[i] = arm[i];
  for (int i = kNumArmJoints; i < kNumJoints; ++i) {
    action[i] = close
                    ? kVelocityLimits[i]
                    : std::clamp(kFingerGain * (kFingerOpen - obs.position[i]),
                                 -kVelocityLimits[i], kVelocityLimits[i]);
  }
  return action;
}

void ExpertAgent::ReachGoal(const AgentObservation& obs, double goal[3]) {
  const auto& target = obs.objects.at(0).position;
  if (!other_task_) {
    std::copy(target.begin(), target.end(), goal);
    return;
  }
  if (other_goal_[2] < 0) {  // drawn once per episode
    do {
      other_goal_ = {kBasketX + Uniform(-0.08, 0.08),
                     kBasketY + Uniform(-0.08, 0.08), Uniform(0.05, 0.2)};
    } while (Norm3(other_goal_.data(), target.data()) < 0.1);
  }
  std::copy(other_goal_.begin(), other_goal_.end(), goal);
}

ExpertAgent::Plan ExpertAgent::PickAndPlacePlan(const AgentObservation& obs) {
  const double* o = obs.objects.at(0).position.data();
  const Pose* target = obs.objects.size() > 1 ? &obs.objects[1] : nullptr;
  Plan plan;
  plan.grasp_dz = kBlockGraspDz;
  auto place_at = [&](double x, double y, double z, double carry) {
    plan.place[0] = x;
    plan.place[1] = y;
    plan.place[2] = z;
    plan.carry_z = carry;
  };
  switch (obs.task) {
    case Task::kReach:
      break;
    case Task::kLift:
      if (other_task_) {
        if (other_goal_[2] < 0) {  // drawn once per episode
          do {
            other_goal_ = {kBasketX + Uniform(-0.06, 0.06),
                           kBasketY + Uniform(-0.06, 0.06), kBlockHalf + 0.004};
          } while (std::hypot(other_goal_[0] - o[0], other_goal_[1] - o[1]) <
                   0.06);
        }
        place_at(other_goal_[0], other_goal_[1], other_goal_[2], 0.06);
      } else {
        plan.hold = true;
      }
      break;
    case Task::kSlide:
      place_at(target->position[0], target->position[1], kBlockHalf + 0.003,
               0.1);
      break;
    case Task::kBox:
      place_at(target->position[0], target->position[1], kBlockHalf + 0.012,
               0.12);
      break;
    case Task::kInsertion:
      // Released square to the hole and 5 mm above the fixture (the
      // fingertips stay clear of its walls), the peg drops in.
      place_at(target->position[0], target->position[1],
               kPegHalfLength + kFixtureHeight + 0.005, 0.15);
      plan.align_to_goal = true;
      break;
    case Task::kStack:
      place_at(target->position[0], target->position[1],
               target->position[2] + kBaseBlockHalf + kBlockHalf + 0.004, 0.13);
      break;
  }
  if (other_task_ && obs.task != Task::kLift) {
    plan.hold = true;
    plan.carry_z = 0.15;
  }
  return plan;
}

double ExpertAgent::GraspYaw(const Kinematics& kin, const AgentObservation& obs,
                             const Plan& plan) const {
  if (!plan.square) return start_yaw_;
  if (phase_ != Phase::kApproach) return yaw_;  // chosen while approaching
  // The object's yaw modulo 90 deg nearest the tool's: close along the face
  // normal with more room to the walls, from the side nearest the tool's
  // yaw.
  const Pose& object = obs.objects.at(0);
  const double* o = object.position.data();
  const Pose* target = obs.objects.size() > 1 ? &obs.objects[1] : nullptr;
  const double current = kin.ToolYaw();
  const double base = Yaw(object);
  auto room = [&](double a) {
    double r = Room(o[0], o[1], a);
    if (target != nullptr && GoalRadius(obs.task) > 0) {
      r = std::min(
          r, RoomToDisc(o, target->position.data(), GoalRadius(obs.task), a));
    }
    return r;
  };
  const double axis =
      room(base) >= room(base + kPi / 2) - 0.005 ? base : base + kPi / 2;
  const double a = Wrap(axis - current);
  const double b = Wrap(axis + kPi - current);
  return current + (std::abs(a) < std::abs(b) ? a : b);
}

void ExpertAgent::PickAndPlaceStep(Kinematics& kin, const AgentObservation& obs,
                                   const Plan& plan, double goal[3],
                                   double* yaw, bool* close) {
  const double* tool = kin.ToolPosition();
  const Pose& object = obs.objects.at(0);
  const double* o = object.position.data();
  const Pose* target = obs.objects.size() > 1 ? &obs.objects[1] : nullptr;
  const double grasp[3] = {o[0], o[1], o[2] + plan.grasp_dz};
  const double grasp_yaw = GraspYaw(kin, obs, plan);
  const bool lost = Norm3(tool, grasp) > kLostGraspDistance;
  // While carrying: the wrist yaw that turns the object square to the goal.
  double carry_yaw = yaw_;
  if (plan.align_to_goal && target != nullptr) {
    carry_yaw = kin.ToolYaw() + WrapQuarter(Yaw(*target) - Yaw(object));
  }
  ++phase_steps_;
  switch (phase_) {
    case Phase::kApproach: {
      goal[0] = grasp[0];
      goal[1] = grasp[1];
      goal[2] = grasp[2] + kApproachClearance;
      *yaw = yaw_ = grasp_yaw;
      if (Norm3(tool, goal) < kApproachTolerance &&
          std::abs(Wrap(kin.ToolYaw() - *yaw)) < kYawTolerance) {
        SetPhase(Phase::kDescend);
      }
      break;
    }
    case Phase::kDescend:
      std::copy(grasp, grasp + 3, goal);
      // Go down only while centred over the grasp point.
      if (std::hypot(tool[0] - grasp[0], tool[1] - grasp[1]) >
          kCentredTolerance) {
        goal[2] = std::max(tool[2], grasp[2]);
      }
      *yaw = yaw_;
      if (Norm3(tool, goal) < kDescendTolerance ||
          phase_steps_ > kMaxDescendSteps) {
        SetPhase(Phase::kGrasp);
      }
      break;
    case Phase::kGrasp:
      std::copy(grasp, grasp + 3, goal);
      *yaw = yaw_;
      *close = true;
      if (phase_steps_ >= kGraspSteps) SetPhase(Phase::kLift);
      break;
    case Phase::kLift:
      *close = true;
      *yaw = yaw_;
      goal[2] = tool[2] + (plan.carry_z - o[2]);
      if (lost) {
        SetPhase(Phase::kApproach);
      } else if (!plan.hold && o[2] > plan.carry_z - 0.01) {
        SetPhase(Phase::kCarry);
      }
      break;
    case Phase::kCarry:
      *close = true;
      *yaw = carry_yaw;
      goal[0] = tool[0] + plan.place[0] - o[0];
      goal[1] = tool[1] + plan.place[1] - o[1];
      goal[2] = tool[2] + plan.carry_z - o[2];
      if (lost) {
        SetPhase(Phase::kApproach);
      } else if (std::hypot(plan.place[0] - o[0], plan.place[1] - o[1]) <
                 kPlaceTolerance) {
        SetPhase(Phase::kLower);
      }
      break;
    case Phase::kLower: {
      *close = true;
      *yaw = carry_yaw;
      goal[0] = tool[0] + plan.place[0] - o[0];
      goal[1] = tool[1] + plan.place[1] - o[1];
      goal[2] = tool[2] + plan.place[2] - o[2];
      const double error = std::abs(plan.place[2] - o[2]);
      stalled_steps_ = error > last_error_ - 5e-4 ? stalled_steps_ + 1 : 0;
      last_error_ = std::min(last_error_, error);
      if (lost) {
        SetPhase(Phase::kApproach);
      } else if (error < kPlaceTolerance || stalled_steps_ >= kStallSteps) {
        SetPhase(Phase::kRelease);
      }
      break;
    }
    case Phase::kRelease:
      *yaw = yaw_;
      if (phase_steps_ >= kReleaseSteps) SetPhase(Phase::kRetreat);
      break;
    case Phase::kRetreat:
      *yaw = yaw_;
      goal[2] = kRetreatHeight;
      break;
  }
}

void NoisyExpertAgent::Reset(Task task, std::uint32_t seed) {
  expert_.Reset(task, seed);
  rng_.seed(seed * 2654435761u + 17);
  pause_left_ = 0;
}

JointVector NoisyExpertAgent::Act(const AgentObservation& obs) {
  JointVector action = expert_.Act(obs);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  if (pause_left_ == 0 && unit(rng_) < 0.03 * level_) {
    pause_left_ = 5 + static_cast<int>(unit(rng_) * 36);
  }
  if (pause_left_ > 0) {
    --pause_left_;
    action.fill(0.0);
    return action;
  }
  for (int i = 0; i < kNumJoints; ++i) {
    action[i] =
        std::clamp(action[i] + level_ * kVelocityLimits[i] * normal(rng_),
                   -kVelocityLimits[i], kVelocityLimits[i]);
  }
  return action;
}

void RandomAgent::Reset(Task, std::uint32_t seed) {
  rng_.seed(seed * 7919u + 3);
  velocity_.fill(0.0);
}

JointVector RandomAgent::Act(const AgentObservation&) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < kNumJoints; ++i) {
    velocity_[i] = std::clamp(
        0.85 * velocity_[i] + 0.35 * kVelocityLimits[i] * normal(rng_),
        -kVelocityLimits[i], kVelocityLimits[i]);
  }
  return velocity_;
}

namespace {
constexpr char kNoisyPrefix[] = "scripted/noisy_";
}

std::unique_ptr<ScriptedAgent> MakeScriptedAgent(const std::string& source) {
  if (source == "scripted/expert") return std::make_unique<ExpertAgent>();
  if (source == "scripted/other_task")
    return std::make_unique<ExpertAgent>(true);
  if (source == "scripted/random") return std::make_unique<RandomAgent>();
  const std::string prefix = kNoisyPrefix;
  if (source.compare(0, prefix.size(), prefix) == 0) {
    const std::string level_text = source.substr(prefix.size());
    std::size_t used = 0;
    double level = -1;
    try {
      level = std::stod(level_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == level_text.size() && used > 0 && level >= 0 && level <= 1) {
      return std::make_unique<NoisyExpertAgent>(level);
    }
  }
  throw std::invalid_argument(
      "unknown agent source '" + source +
      "' (known: scripted/expert, scripted/noisy_<level in [0,1]>, "
      "scripted/other_task, scripted/random)");
}

bool IsScriptedSource(const std::string& source) {
  try {
    MakeScriptedAgent(source);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

int RunEpisode(Simulator& sim, ScriptedAgent& agent, Task task,
               std::uint32_t seed) {
  sim.Reset(task, seed);
  agent.Reset(task, seed);
  while (!sim.Done()) sim.Step(agent.Act(sim.Observe()));
  return sim.rewarded_steps();
}

}  // namespace oril_sim_bridge
