#!/usr/bin/env python3
"""evaluate_in_sim == evaluate.launch, episode by episode."""

import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rostest

EPISODES = 6
EPISODE_LENGTH = 80
EVAL_EPISODES = 3
AGENTS = ["BC_pos", "BC_all"]


def episodes(path):
    with open(path) as f:
        return [(r["seed"], r["length"], r["return"], r["success"])
                for r in csv.DictReader(f)]


class EvaluationMatchesRos(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.run_dir = tempfile.mkdtemp(prefix="oril_study_eval_test_")
        cls.config = os.path.join(
            rospkg.RosPack().get_path("oril_bringup"), "config")
        script = os.path.join(rospkg.RosPack().get_path("oril_bringup"),
                              "scripts", "run_demo")
        cls.demo = subprocess.run(
            ["/usr/bin/python3", script, "--run-dir", cls.run_dir,
             "--task", "reach", "--episodes", str(EPISODES),
             "--episode-length", str(EPISODE_LENGTH), "--min-demos", "1",
             "--steps", "300", "--checkpoint-every", "300",
             "--eval-episodes", str(EVAL_EPISODES), "--reference", "",
             "--agents", ",".join(AGENTS)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            timeout=170)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.run_dir, ignore_errors=True)

    def evaluate(self, agent):
        report = os.path.join(self.run_dir, "inproc", agent)
        result = subprocess.run(
            ["rosrun", "oril_study", "evaluate_in_sim",
             "--policy", os.path.join(self.run_dir, "train", agent, "policy"),
             "--task", "reach", "--episodes", str(EVAL_EPISODES),
             "--base-seed", "100000", "--episode-length",
             str(EPISODE_LENGTH),
             "--sim-config", os.path.join(self.config, "sim.yaml"),
             "--deploy-config", os.path.join(self.config, "deploy.yaml"),
             "--report-dir", report],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            timeout=60)
        self.assertEqual(result.returncode, 0, result.stdout)
        return episodes(os.path.join(report, "episodes.csv"))

    def test_same_episodes_as_evaluate_launch(self):
        self.assertEqual(self.demo.returncode, 0, self.demo.stdout[-3000:])
        for agent in AGENTS:
            ros = episodes(os.path.join(self.run_dir, "eval", agent,
                                        "episodes.csv"))
            self.assertEqual(len(ros), EVAL_EPISODES)
            self.assertEqual(self.evaluate(agent), ros, agent)

    def test_missing_policy_is_a_clear_error(self):
        result = subprocess.run(
            ["rosrun", "oril_study", "evaluate_in_sim", "--policy",
             os.path.join(self.run_dir, "no_such_policy")],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            timeout=60)
        self.assertEqual(result.returncode, 1)
        self.assertIn("no_such_policy", result.stdout)


if __name__ == "__main__":
    rostest.rosrun("oril_study", "evaluation_matches_ros",
                   EvaluationMatchesRos, sys.argv)
