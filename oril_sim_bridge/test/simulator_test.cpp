// Scene, tasks, rewards, command checking and determinism of the core.
#include "oril_sim_bridge/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "oril_sim_bridge/command.h"
#include "oril_sim_bridge/scripted_agents.h"

namespace oril_sim_bridge {
namespace {

TEST(Scene, EveryTaskModelLoadsWithTheDriversJointNames) {
  for (Task task : AllTasks()) {
    MujocoModel model = MujocoModel::FromXmlString(BuildSceneXml(task));
    EXPECT_EQ(model.model()->nu, kNumJoints) << TaskName(task);
    for (const char* name : kJointNames) {
      EXPECT_NO_THROW(model.Id(mjOBJ_JOINT, name)) << name;
    }
    EXPECT_NO_THROW(model.Id(mjOBJ_CAMERA, "front"));
    EXPECT_NO_THROW(model.Id(mjOBJ_SITE, "tool_frame"));
    // Velocity actuators limited to the arm's class of limits [rad/s].
    EXPECT_NEAR(model.model()->actuator_ctrlrange[1], 36.0 * M_PI / 180, 1e-9);
    EXPECT_NEAR(model.model()->actuator_ctrlrange[2 * 4 + 1], 48.0 * M_PI / 180,
                1e-9);
  }
}

TEST(Scene, UnknownTaskIsAClearError) {
  try {
    ParseTask("juggle");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("juggle"), std::string::npos) << what;
    EXPECT_NE(what.find("insertion"), std::string::npos) << what;
  }
  for (Task task : AllTasks()) EXPECT_EQ(ParseTask(TaskName(task)), task);
}

// The state that solves each task, placed by hand.
void PlaceSolved(Simulator& sim) {
  const Pose goal = sim.task() == Task::kLift ? Pose{} : sim.BodyPose("target");
  Pose object;
  object.position = goal.position;
  switch (sim.task()) {
    case Task::kReach: {
      Pose target = sim.ToolPose();
      sim.SetObjectPose("target", target);
      return;
    }
    case Task::kLift:
      object.position = {kBasketX, kBasketY, 0.15};
      break;
    case Task::kSlide:
    case Task::kBox:
      object.position[2] = kBlockHalf;
      break;
    case Task::kInsertion:
      object.position[2] = kPegHalfLength;
      object.orientation = goal.orientation;
      break;
    case Task::kStack:
      object.position[2] = goal.position[2] + kBaseBlockHalf + kBlockHalf;
      break;
  }
  sim.SetObjectPose("object", object);
}

TEST(Simulator, RewardFiresOnAHandPlacedSuccessAndNotInitially) {
  Simulator sim;
  for (Task task : AllTasks()) {
    for (std::uint32_t seed : {0u, 1u, 2u}) {
      sim.Reset(task, seed);
      EXPECT_FALSE(sim.TaskConditionHolds())
          << TaskName(task) << " seed " << seed;
      EXPECT_EQ(sim.Reward(), 0.0);
      PlaceSolved(sim);
      EXPECT_TRUE(sim.TaskConditionHolds())
          << TaskName(task) << " seed " << seed;
      EXPECT_EQ(sim.Reward(), 1.0);
    }
  }
}

TEST(Simulator, ObservesNineJointsAndTheTaskObjects) {
  Simulator sim;
  for (Task task : AllTasks()) {
    sim.Reset(task, 3);
    const AgentObservation obs = sim.Observe();
    EXPECT_EQ(obs.objects.size(), ObjectNames(task).size()) << TaskName(task);
    EXPECT_EQ(obs.step, 0);
  }
}

TEST(Simulator, EpisodeLengthStepsThenDone) {
  SimOptions options;
  options.episode_length = 7;
  Simulator sim(options);
  sim.Reset(Task::kLift, 1);
  EXPECT_EQ(sim.substeps(), 10);
  for (int i = 0; i < 7; ++i) {
    EXPECT_FALSE(sim.Done());
    sim.Step(JointVector{});
  }
  EXPECT_TRUE(sim.Done());
  EXPECT_NEAR(sim.time(), 0.35, 1e-12);
  EXPECT_THROW(sim.Step(JointVector{}), std::logic_error);
}

TEST(Simulator, ZeroCommandHoldsTheArm) {
  // Gravity compensation + velocity servos: the arm stays where it is.
  Simulator sim;
  sim.Reset(Task::kReach, 0);
  const Pose before = sim.ToolPose();
  for (int i = 0; i < 40; ++i) sim.Step(JointVector{});
  const Pose after = sim.ToolPose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(before.position[i], after.position[i], 2e-3);
  }
}

// One observation is one state: the tool frame, object pose and rendering
// inputs after a step are those of the joint positions it reports, not of
// the substep before (mj_step integrates after computing positions).
TEST(Simulator, PosesAfterAStepAreThoseOfItsJointPositions) {
  Simulator sim;
  sim.Reset(Task::kLift, 3);
  JointVector moving{};
  moving.fill(0.3);
  for (int i = 0; i < 5; ++i) sim.Step(moving);
  const mjModel* m = sim.model();
  mjData* fresh = mj_makeData(m);
  mj_copyData(fresh, m, sim.data());
  mj_kinematics(m, fresh);
  const int site = mj_name2id(m, mjOBJ_SITE, "tool_frame");
  const Pose tool = sim.ToolPose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(tool.position[i], fresh->site_xpos[3 * site + i]);
  }
  for (int i = 0; i < 3 * m->ngeom; ++i) {
    EXPECT_EQ(sim.data()->geom_xpos[i], fresh->geom_xpos[i]);
  }
  mj_deleteData(fresh);
}

TEST(Simulator, SameSeedSameActionsSameTrajectory) {
  SimOptions options;
  options.episode_length = 120;
  Simulator a(options), b(options);
  auto agent_a = MakeScriptedAgent("scripted/noisy_0.3");
  auto agent_b = MakeScriptedAgent("scripted/noisy_0.3");
  RunEpisode(a, *agent_a, Task::kStack, 11);
  RunEpisode(b, *agent_b, Task::kStack, 11);
  const mjData* da = a.data();
  const mjData* db = b.data();
  ASSERT_EQ(a.model()->nq, b.model()->nq);
  for (int i = 0; i < a.model()->nq; ++i) EXPECT_EQ(da->qpos[i], db->qpos[i]);
  // A different seed gives a different scene.
  b.Reset(Task::kStack, 12);
  a.Reset(Task::kStack, 11);
  EXPECT_NE(a.BodyPose("object").position[0], b.BodyPose("object").position[0]);
}

TEST(Simulator, CommandsAreClippedToTheLimits) {
  Simulator sim;
  sim.Reset(Task::kReach, 0);
  JointVector v{};
  v[0] = 100.0;
  sim.Step(v);
  EXPECT_NEAR(sim.data()->ctrl[0], kVelocityLimits[0], 1e-12);
}

TEST(Simulator, DivergedPhysicsAbortsTheEpisodeAndResetRecovers) {
  Simulator sim;
  sim.Reset(Task::kLift, 3);
  sim.Step(JointVector{});
  // A NaN in the state, as a blown-up contact leaves it.
  sim.mujoco().data()->qvel[0] = std::nan("");
  try {
    sim.Step(JointVector{});
    FAIL() << "a diverged step must throw";
  } catch (const SimulationError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("lift episode (seed 3) aborted "
                        "at step 1"),
              std::string::npos)
        << error.what();
  }
  EXPECT_TRUE(sim.aborted());
  EXPECT_TRUE(sim.Done());
  EXPECT_THROW(sim.Step(JointVector{}), std::logic_error);
  sim.Reset(Task::kLift, 3);
  EXPECT_FALSE(sim.aborted());
  for (int i = 0; i < 5; ++i) sim.Step(JointVector{});
  EXPECT_EQ(sim.step(), 5);
}

TEST(Simulator, MujocoFatalErrorsThrowInsteadOfExiting) {
  Simulator sim;  // installs the handler
  EXPECT_THROW(mju_error("test error"), SimulationError);
  sim.Reset(Task::kReach, 0);
  sim.Step(JointVector{});
  EXPECT_EQ(sim.step(), 1);
}

TEST(Command, NamedJointsMapAndOthersStayZero) {
  JointVector v;
  EXPECT_EQ(ParseCommand({"j2n6s300_joint_finger_2", "j2n6s300_joint_3"},
                         {0.5, -0.25}, &v),
            "");
  EXPECT_EQ(v[7], 0.5);
  EXPECT_EQ(v[2], -0.25);
  EXPECT_EQ(v[0], 0.0);
  // Clipped to the limit.
  EXPECT_EQ(ParseCommand({"j2n6s300_joint_1"}, {9.0}, &v), "");
  EXPECT_NEAR(v[0], kVelocityLimits[0], 1e-12);
}

TEST(Command, BadCommandsAreRejectedWithTheProblem) {
  JointVector v;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string unknown = ParseCommand({"gripper"}, {1.0}, &v);
  EXPECT_NE(unknown.find("gripper"), std::string::npos) << unknown;
  EXPECT_NE(ParseCommand({"j2n6s300_joint_1"}, {1.0, 2.0}, &v).find("entries"),
            std::string::npos);
  EXPECT_NE(ParseCommand({"j2n6s300_joint_1", "j2n6s300_joint_1"}, {1, 1}, &v)
                .find("twice"),
            std::string::npos);
  EXPECT_NE(ParseCommand({"j2n6s300_joint_2"}, {nan}, &v).find("finite"),
            std::string::npos);
  for (double x : v) EXPECT_EQ(x, 0.0);
  // The simulation keeps running on the zero command that replaces it.
  Simulator sim;
  sim.Reset(Task::kLift, 0);
  sim.Step(v);
  EXPECT_EQ(sim.step(), 1);
  // And a NaN that reaches Step directly is treated as zero.
  JointVector bad{};
  bad[3] = nan;
  sim.Step(bad);
  for (int i = 0; i < sim.model()->nq; ++i)
    EXPECT_TRUE(std::isfinite(sim.data()->qpos[i]));
}

}  // namespace
}  // namespace oril_sim_bridge
