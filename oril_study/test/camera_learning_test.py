#!/usr/bin/env python3
"""Camera learning: a policy trained from camera + joints uses the camera.

A real arm gives the camera and the joints only, so this test reads nothing
from the simulator's object or goal frames (dataset_sim_camera.yaml, with
joint positions and the tool pose from the arm's kinematics). It records
through ROS (run_demo: simulator + scripted expert + recorder):
  - 80 short reach episodes of the expert (40 steps each: the reach itself
    takes about 30), 72 of them demonstrations;
  - 20 held-out expert episodes at other seeds.
BC_pos trains on them twice with the default settings, once with the
camera and once with the image blanked (the same config without it), and:
  (a) on the held-out episodes, the camera agent's action error
      (evaluate_offline) is at most 0.7x the blanked agent's (measured
      here: 0.10 against 0.37, 0.28x);
  (b) in closed loop (evaluate_in_sim, 20 episodes of 40 steps on seeds
      apart from both), the camera agent reaches the target in at least 2
      episodes more than the blanked one (measured: 6 against 0).
Every target placement of the held-out and closed-loop seeds is new: only
an agent that finds the target in the image can head for it.

ORIL_CAMERA_TEST_BLANK=1 blanks the camera agent's image too, to show that
the test fails without the camera.
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rostest
import yaml

TASK = "reach"
EPISODE_LENGTH = 40
TRAIN_EPISODES = 80
DEMOS = 72
HELD_OUT_EPISODES = 20
HELD_OUT_SEED = 300000
EVAL_EPISODES = 20
EVAL_BASE_SEED = 100000  # apart from the dataset's and the held-out seeds
STEPS = 1500
TOPICS = ("[joint_states, object_poses, command, task_status, "
          "camera/image_raw, /tf, /tf_static]")
MAX_ERROR_RATIO = 0.7
MIN_MORE_SUCCESSES = 2


def package(name):
    return rospkg.RosPack().get_path(name)


def run(command, timeout):
    return subprocess.run(command, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True,
                          timeout=timeout)


def record(run_dir, episodes, base_seed, demos):
    """run_demo's generate (and split) stages with the camera recorded."""
    command = ["/usr/bin/python3",
               os.path.join(package("oril_bringup"), "scripts", "run_demo"),
               "--run-dir", run_dir,
               "--stages", "generate,split" if demos else "generate",
               "--task", TASK, "--episodes", str(episodes),
               "--episode-length", str(EPISODE_LENGTH),
               "--base-seed", str(base_seed),
               "--demo-fraction", "0", "--min-demos", str(demos or 1),
               "--runner-config", os.path.join(
                   package("oril_sim_bridge"), "config",
                   "runner_expert.yaml"),
               "--topics", TOPICS, "--reference", ""]
    return run(command, 300)


def dataset_config(path, split, camera):
    """dataset_sim_camera.yaml on the split, joint positions only (a
    velocity would tell the next action without the target); without its
    image when not `camera`."""
    with open(os.path.join(package("oril_bringup"), "config",
                           "dataset_sim_camera.yaml")) as f:
        config = yaml.safe_load(f)
    config["demonstrations"]["bags"] = [os.path.join(split, "demos", "*.bag")]
    config["unlabeled"]["bags"] = [os.path.join(split, "unlabeled", "*.bag")]
    config["observation"]["proprio"]["fields"] = ["position"]
    if not camera:
        del config["observation"]["image"]
    with open(path, "w") as f:
        yaml.safe_dump(config, f)


class CameraLearning(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="oril_camera_learning_")
        cls.recordings = [
            record(os.path.join(cls.dir, "train"), TRAIN_EPISODES, 0, DEMOS),
            record(os.path.join(cls.dir, "held_out"), HELD_OUT_EPISODES,
                   HELD_OUT_SEED, 0)]
        cls.results = {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def agent(self, name):
        """Trains BC_pos with (`camera`) or without the image, once; returns
        (held-out action error, closed-loop successes)."""
        if name in self.results:
            return self.results[name]
        for recording in self.recordings:
            self.assertEqual(recording.returncode, 0,
                             recording.stdout[-3000:])
        camera = name == "camera" and not os.environ.get(
            "ORIL_CAMERA_TEST_BLANK")
        dataset = os.path.join(self.dir, "dataset_%s.yaml" % name)
        dataset_config(dataset, os.path.join(self.dir, "train", "split"),
                       camera)
        out = os.path.join(self.dir, name)
        config = os.path.join(self.dir, "train_%s.yaml" % name)
        with open(config, "w") as f:
            f.write("dataset: %s\n" % dataset)
            f.write("agent: %s\n" % json.dumps(
                {"agent": "BC_pos", "seed": 0, "device": "cpu",
                 "intra_op_threads": 1, "network": {"preset": "cpu"}}))
            f.write("training: {output_dir: %s, steps: %d, log_every: %d, "
                    "checkpoint_every: %d, resume: false}\n"
                    "annotate_bags: false\n" % (out, STEPS, STEPS // 3,
                                                STEPS))
        trained = run(["rosrun", "oril_learning", "train", "--config",
                       config], 900)
        self.assertEqual(trained.returncode, 0, trained.stdout[-3000:])
        policy = os.path.join(out, "policy")
        offline = run(["rosrun", "oril_learning", "evaluate_offline",
                       "--policy", policy, "--bags",
                       os.path.join(self.dir, "held_out", "data", "bags",
                                    "*.bag")], 300)
        self.assertEqual(offline.returncode, 0, offline.stdout[-3000:])
        match = re.search(r"action error ([0-9.]+)", offline.stdout)
        self.assertIsNotNone(match, offline.stdout[-3000:])
        config_dir = os.path.join(package("oril_bringup"), "config")
        report = os.path.join(self.dir, "eval_%s" % name)
        closed = run(["rosrun", "oril_study", "evaluate_in_sim",
                      "--policy", policy, "--task", TASK,
                      "--episodes", str(EVAL_EPISODES),
                      "--base-seed", str(EVAL_BASE_SEED),
                      "--episode-length", str(EPISODE_LENGTH),
                      "--sim-config", os.path.join(config_dir, "sim.yaml"),
                      "--deploy-config", os.path.join(config_dir,
                                                      "deploy.yaml"),
                      "--quiet", "--report-dir", report], 300)
        self.assertEqual(closed.returncode, 0, closed.stdout[-3000:])
        with open(os.path.join(report, "summary.json")) as f:
            successes = json.load(f)["successes"]
        print("%s (%s): held-out action error %s, closed loop %d/%d" % (
            name, "camera + joints" if camera else "image blanked",
            match.group(1), successes, EVAL_EPISODES))
        self.results[name] = (float(match.group(1)), successes)
        return self.results[name]

    def test_a_the_camera_lowers_the_held_out_action_error(self):
        camera, _ = self.agent("camera")
        blanked, _ = self.agent("blanked")
        self.assertLessEqual(
            camera, MAX_ERROR_RATIO * blanked,
            "camera %.4f against blanked %.4f (ratio %.2f, at most %.2f)" % (
                camera, blanked, camera / blanked, MAX_ERROR_RATIO))

    def test_b_the_camera_agent_reaches_new_targets_in_closed_loop(self):
        _, camera = self.agent("camera")
        _, blanked = self.agent("blanked")
        self.assertGreaterEqual(
            camera, blanked + MIN_MORE_SUCCESSES,
            "camera %d/%d against blanked %d/%d" % (
                camera, EVAL_EPISODES, blanked, EVAL_EPISODES))


if __name__ == "__main__":
    rostest.rosrun("oril_study", "camera_learning", CameraLearning, sys.argv)
