// Scripted agents with privileged state (joint positions and object poses):
// the data sources of generated datasets. An agent sees only an
// AgentObservation, so the same code runs in-process and in the
// scripted-agent node. ROS-free and deterministic given the seed.
#ifndef ORIL_SIM_BRIDGE_SCRIPTED_AGENTS_H_
#define ORIL_SIM_BRIDGE_SCRIPTED_AGENTS_H_

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "oril_sim_bridge/kinematics.h"
#include "oril_sim_bridge/simulator.h"

namespace oril_sim_bridge {

class ScriptedAgent {
 public:
  virtual ~ScriptedAgent() = default;
  // Starts an episode of `task`; `seed` drives any randomness.
  virtual void Reset(Task task, std::uint32_t seed) = 0;
  // Joint velocities [rad/s] for this step (within the limits).
  virtual JointVector Act(const AgentObservation& observation) = 0;
};

// Expert: Cartesian control through MuJoCo Jacobians and a grasp/place
// state machine (for `slide`, a push state machine). With `other_task` it
// performs a different task in the same scene (lift and hold the object; for
// `lift` carry it low to another spot; for `reach` reach another point).
class ExpertAgent : public ScriptedAgent {
 public:
  explicit ExpertAgent(bool other_task = false) : other_task_(other_task) {}
  void Reset(Task task, std::uint32_t seed) override;
  JointVector Act(const AgentObservation& observation) override;

  enum class Phase {
    kApproach,
    kDescend,
    kGrasp,
    kLift,
    kCarry,
    kLower,
    kRelease,
    kRetreat
  };
  Phase phase() const { return phase_; }

 private:
  // What the expert does with the object of a task.
  struct Plan {
    bool hold = false;            // lift and hold at carry height (no placing)
    double carry_z = 0.15;        // object centre while carrying [m]
    double place[3] = {0, 0, 0};  // object centre at release [m]
    double grasp_dz = 0;          // grasp point above the object centre [m]
    bool square = true;           // cube: grasp yaw modulo 90 deg
    bool align_to_goal = false;   // turn the object's faces to the goal's
  };

  void SetPhase(Phase phase);
  double Uniform(double lo, double hi);  // from rng_
  // Reach: the target, or with other_task a point drawn once per episode.
  void ReachGoal(const AgentObservation& obs, double goal[3]);
  // The slide expert: pushes the block into the zone; returns "close".
  bool Push(const AgentObservation& obs, const double* tool, double goal[3]);
  // The per-task plan of the grasp/place tasks: where the object goes.
  Plan PickAndPlacePlan(const AgentObservation& obs);
  // The wrist yaw to grasp with: chosen while approaching (the object's
  // face with the most room, nearest the tool's yaw), then held.
  double GraspYaw(const Kinematics& kin, const AgentObservation& obs,
                  const Plan& plan) const;
  // One step of the grasp/place phase machine: the tool's goal, its yaw and
  // whether the fingers close.
  void PickAndPlaceStep(Kinematics& kin, const AgentObservation& obs,
                        const Plan& plan, double goal[3], double* yaw,
                        bool* close);
  Kinematics& KinematicsFor(Task task);

  bool other_task_;
  Task task_ = Task::kReach;
  std::map<Task, std::unique_ptr<Kinematics>> kinematics_;
  Phase phase_ = Phase::kApproach;
  int phase_steps_ = 0;
  int stalled_steps_ = 0;
  double last_error_ = 0;
  double yaw_ = 0;        // yaw held during the grasp [rad]
  double start_yaw_ = 0;  // tool yaw at the episode's first Act [rad]
  bool start_yaw_known_ = false;
  std::array<double, 3> other_goal_{};  // goal of the other task [m]
  std::mt19937 rng_;
};

// An expert with action noise and random pauses; `level` in [0, 1]:
// Gaussian noise of level x the joint limit on every joint, and with
// probability 0.03 x level per step a pause of 5-40 steps (all velocities
// zero, so a held object slips).
class NoisyExpertAgent : public ScriptedAgent {
 public:
  explicit NoisyExpertAgent(double level) : level_(level) {}
  void Reset(Task task, std::uint32_t seed) override;
  JointVector Act(const AgentObservation& observation) override;

 private:
  double level_;
  ExpertAgent expert_;
  std::mt19937 rng_;
  int pause_left_ = 0;
};

// Smoothly varying random joint velocities (an Ornstein-Uhlenbeck process).
class RandomAgent : public ScriptedAgent {
 public:
  void Reset(Task task, std::uint32_t seed) override;
  JointVector Act(const AgentObservation& observation) override;

 private:
  std::mt19937 rng_;
  JointVector velocity_{};
};

// Makes the agent of a `source` string: "scripted/expert",
// "scripted/noisy_<level>" (level in [0, 1], e.g. "scripted/noisy_0.5"),
// "scripted/other_task", "scripted/random". Throws std::invalid_argument
// naming the accepted forms.
std::unique_ptr<ScriptedAgent> MakeScriptedAgent(const std::string& source);
// True when `source` names a scripted agent MakeScriptedAgent() accepts.
bool IsScriptedSource(const std::string& source);

// Runs one episode in `sim` with `agent`; returns the number of rewarded
// steps. The outcome is sim.Succeeded() afterwards.
int RunEpisode(Simulator& sim, ScriptedAgent& agent, Task task,
               std::uint32_t seed);

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_SCRIPTED_AGENTS_H_
