#!/usr/bin/env python3
"""Closed-loop learning: policies trained from bags recorded through ROS do
the task in the simulator. A learner is tested by what its policy does, not
by its losses (the GMM head whose scale floor let the likelihood ignore the
moving steps trained to a low loss and never reached the target).

Two small reach datasets are recorded through ROS (oril_bringup's run_demo:
simulator + scripted agents + recorder), trained with `rosrun oril_learning
train` with the default agent settings and few updates, and evaluated with
evaluate_in_sim on seeds apart from the dataset's:
  (a) BC on 30 expert demonstrations (half with action noise 0.3, all
      successful) reaches the target in >= 12 of 20 episodes;
  (b) CRR with the ground-truth reward on the same data in >= 8 of 20;
  (c) on the demo's mixed dataset (60 episodes of sim_runner.yaml's mix:
      expert, noisy, other-task and random; 6 successes picked as
      demonstrations) ORIL_P succeeds in at least 4 more episodes of 20 than
      BC_all, which imitates everything.
Thresholds leave margin below what the suite measures here (README of
oril_learning, "Closed-loop tests"), so they hold across machines.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rostest

TASK = "reach"
EPISODE_LENGTH = 200
EVAL_EPISODES = 20
EVAL_BASE_SEED = 100000  # apart from every dataset seed
# The default agent settings (cpu preset); only the budget is small.
NETWORK = {"preset": "cpu"}
EXPERT_EPISODES = 30
EXPERT_STEPS = {"BC_all": 3000, "CRR_GT": 3000}
MIXED_EPISODES = 60
MIXED_DEMOS = 6
MIXED_STEPS = {"ORIL_P": 5000, "BC_all": 5000}
# The reward model of the simulator presets (oril_bringup/config).
REWARD = {"observation_keys": ["tool_in_object", "object_in_goal"]}


def package(name):
    return rospkg.RosPack().get_path(name)


def record(run_dir, episodes, runner_config, min_demos, base_seed):
    """run_demo's generate and split stages: bags through ROS, then D_E =
    `min_demos` successful episodes, the rest unlabeled."""
    command = ["/usr/bin/python3",
               os.path.join(package("oril_bringup"), "scripts", "run_demo"),
               "--run-dir", run_dir, "--stages", "generate,split",
               "--task", TASK, "--episodes", str(episodes),
               "--episode-length", str(EPISODE_LENGTH),
               "--base-seed", str(base_seed),
               "--demo-fraction", "0", "--min-demos", str(min_demos),
               "--reference", ""]
    if runner_config:
        command += ["--runner-config", runner_config]
    return subprocess.run(command, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=300)


def train_and_evaluate(run_dir, agent, steps, demos, unlabeled):
    """Trains `agent` on the bag globs; returns (successes, output)."""
    out = os.path.join(run_dir, "train", agent)
    config = os.path.join(run_dir, "train_%s.yaml" % agent)
    with open(config, "w") as f:
        f.write("dataset: %s\n" % os.path.join(
            package("oril_bringup"), "config", "dataset_sim_state.yaml"))
        f.write("agent: %s\n" % json.dumps(
            {"agent": agent, "seed": 0, "device": "cpu",
             "intra_op_threads": 1, "network": NETWORK, "reward": REWARD}))
        f.write("training: {output_dir: %s, steps: %d, log_every: %d, "
                "checkpoint_every: %d, resume: false}\n"
                "annotate_bags: false\n" % (out, steps, steps // 4, steps))
    trained = subprocess.run(
        ["rosrun", "oril_learning", "train", "--config", config,
         "-d", demos, "-u", unlabeled],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        timeout=600)
    if trained.returncode != 0:
        return None, trained.stdout[-3000:]
    report = os.path.join(run_dir, "eval", agent)
    config_dir = os.path.join(package("oril_bringup"), "config")
    evaluated = subprocess.run(
        ["rosrun", "oril_study", "evaluate_in_sim",
         "--policy", os.path.join(out, "policy"), "--task", TASK,
         "--episodes", str(EVAL_EPISODES),
         "--base-seed", str(EVAL_BASE_SEED),
         "--episode-length", str(EPISODE_LENGTH),
         "--sim-config", os.path.join(config_dir, "sim.yaml"),
         "--deploy-config", os.path.join(config_dir, "deploy.yaml"),
         "--quiet", "--report-dir", report],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        timeout=300)
    if evaluated.returncode != 0:
        return None, evaluated.stdout[-3000:]
    with open(os.path.join(report, "summary.json")) as f:
        summary = json.load(f)
    return summary["successes"], "%s: %d/%d successes, return %.1f" % (
        agent, summary["successes"], summary["episodes"],
        summary["return_mean"])


class ClosedLoopLearning(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="oril_closed_loop_")
        cls.expert_dir = os.path.join(cls.dir, "expert")
        cls.mixed_dir = os.path.join(cls.dir, "mixed")
        here = os.path.dirname(os.path.realpath(__file__))
        cls.expert_recording = record(
            cls.expert_dir, EXPERT_EPISODES,
            os.path.join(here, "expert_runner.yaml"), 1, 0)
        # "": sim_runner.yaml, the demo's mix.
        cls.mixed_recording = record(cls.mixed_dir, MIXED_EPISODES, "",
                                     MIXED_DEMOS, 0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def expert_run(self, agent):
        self.assertEqual(self.expert_recording.returncode, 0,
                         self.expert_recording.stdout[-3000:])
        # Every episode is the expert's: BC_all and CRR_GT learn from all
        # of them (D_E + D_U).
        split = os.path.join(self.expert_dir, "split")
        successes, text = train_and_evaluate(
            self.expert_dir, agent, EXPERT_STEPS[agent],
            os.path.join(split, "demos", "*.bag"),
            os.path.join(split, "unlabeled", "*.bag"))
        print(text)
        self.assertIsNotNone(successes, text)
        return successes

    def test_a_bc_on_expert_episodes_reaches_the_target(self):
        self.assertGreaterEqual(self.expert_run("BC_all"), 12)

    def test_b_crr_with_the_true_reward_reaches_the_target(self):
        self.assertGreaterEqual(self.expert_run("CRR_GT"), 8)

    def test_c_oril_uses_the_unlabeled_data_where_bc_all_cannot(self):
        self.assertEqual(self.mixed_recording.returncode, 0,
                         self.mixed_recording.stdout[-3000:])
        split = os.path.join(self.mixed_dir, "split")
        counts = {}
        for agent in ("ORIL_P", "BC_all"):
            successes, text = train_and_evaluate(
                self.mixed_dir, agent, MIXED_STEPS[agent],
                os.path.join(split, "demos", "*.bag"),
                os.path.join(split, "unlabeled", "*.bag"))
            print(text)
            self.assertIsNotNone(successes, text)
            counts[agent] = successes
        self.assertGreaterEqual(counts["ORIL_P"], counts["BC_all"] + 4,
                                counts)


if __name__ == "__main__":
    rostest.rosrun("oril_study", "closed_loop_learning", ClosedLoopLearning,
                   sys.argv)
