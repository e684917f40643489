// Scripted agents with privileged state (joint positions and object poses):
// the data sources of generated datasets. An agent sees only an
// AgentObservation, so the same code runs in-process and in the
// scripted-agent node. ROS-free and deterministic given the seed.
#ifndef ORIL_SIM_BRIDGE_AGENTS_H_
#define ORIL_SIM_BRIDGE_AGENTS_H_

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "oril_sim_bridge/kinematics.h"
#include "oril_sim_bridge/simulator.h"

namespace oril_sim_bridge {

class Agent {
 public:
  virtual ~Agent() = default;
  // Starts an episode of `task`; `seed` drives any randomness.
  virtual void Reset(Task task, std::uint32_t seed) = 0;
  // Joint velocities [rad/s] for this step (within the limits).
  virtual JointVector Act(const AgentObservation& observation) = 0;
};

// Expert: Cartesian control through MuJoCo Jacobians and a grasp/place
// state machine (for `slide`, a push state machine). With `other_task` it
// performs a different task in the same scene (lift and hold the object; for
// `lift` carry it low to another spot; for `reach` reach another point).
class ExpertAgent : public Agent {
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
  void SetPhase(Phase phase);
  // The slide expert: pushes the block into the zone; returns "close".
  bool Push(const AgentObservation& obs, const double* tool, double goal[3]);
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
class NoisyExpertAgent : public Agent {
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
class RandomAgent : public Agent {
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
std::unique_ptr<Agent> MakeAgent(const std::string& source);
// True when `source` names a scripted agent MakeAgent() accepts.
bool IsScriptedSource(const std::string& source);

// Runs one episode in `sim` with `agent`; returns the number of rewarded
// steps. The outcome is sim.Succeeded() afterwards.
int RunEpisode(Simulator& sim, Agent& agent, Task task, std::uint32_t seed);

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_AGENTS_H_
