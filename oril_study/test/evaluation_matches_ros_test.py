#!/usr/bin/env python3
"""evaluate_in_sim == evaluate.launch, episode by episode and step by step:
the per-step commands and object positions of a policy that moves, recorded
through ROS by oril_recorder, equal the in-process evaluator's trace."""

import csv
import glob
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospkg
import rostest

EPISODES = 6
EPISODE_LENGTH = 80
EVAL_EPISODES = 3
AGENTS = ["BC_pos", "BC_all"]
TRACED = "BC_pos"
# Both paths run the same float32 network on the same inputs; the trace is
# written with round-trip precision.
TOLERANCE = 1e-6


def episodes(path):
    with open(path) as f:
        return [(r["seed"], r["length"], r["return"], r["success"])
                for r in csv.DictReader(f)]


def in_process_steps(trace_path):
    """{episode: [(command, object position)]} from evaluate_in_sim --trace."""
    steps = {}
    with open(trace_path) as f:
        for row in csv.DictReader(f):
            command = [float(v) for k, v in row.items()
                       if k.startswith("cmd_")]
            obj = [float(row["object_" + a]) for a in "xyz"]
            steps.setdefault(int(row["episode"]), []).append((command, obj))
    return steps


def recorded_steps(bag_path):
    """[(command, object position)] of one recorded episode, by stamp."""
    commands, objects = {}, {}
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(
                topics=["/command", "/object_poses"]):
            # A re-sent step carries its first stamp: keep one per stamp.
            stamp = msg.header.stamp.to_nsec()
            if topic == "/command":
                commands.setdefault(stamp, list(msg.velocity))
            elif msg.poses:
                p = msg.poses[0].position
                objects.setdefault(stamp, [p.x, p.y, p.z])
    return [(commands[t], objects.get(t)) for t in sorted(commands)]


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

    def evaluate(self, agent, trace=None):
        report = os.path.join(self.run_dir, "inproc", agent)
        result = subprocess.run(
            ["rosrun", "oril_study", "evaluate_in_sim"] +
            (["--trace", trace] if trace else []) + [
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

    def evaluate_through_ros_recorded(self, agent):
        """evaluate.launch with oril_recorder beside it (the runner waits for
        it); returns the episode bags in order."""
        bags = os.path.join(self.run_dir, "ros_bags", agent)
        log = open(os.path.join(self.run_dir, "record_%s.log" % agent), "w")
        recorder = subprocess.Popen(
            ["roslaunch", "oril_bringup", "record.launch", "dir:=" + bags,
             "topics:=[command, object_poses]", "use_sim_time:=true",
             "output:=log"],
            stdout=log, stderr=subprocess.STDOUT)
        try:
            result = subprocess.run(
                ["roslaunch", "oril_bringup", "evaluate.launch",
                 "policy:=" + os.path.join(self.run_dir, "train", agent,
                                           "policy"),
                 "task:=reach", "episodes:=%d" % EVAL_EPISODES,
                 "base_seed:=100000",
                 "episode_length:=%d" % EPISODE_LENGTH,
                 "wait_for_recorder:=/recorder", "output:=log"],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                timeout=120)
            self.assertEqual(result.returncode, 0, result.stdout[-3000:])
            # Every episode closed (post-roll) before the recorder stops.
            deadline = time.time() + 30
            while time.time() < deadline and (
                    len(glob.glob(os.path.join(bags, "*.bag"))) <
                    EVAL_EPISODES or glob.glob(os.path.join(bags, "*.active"))):
                time.sleep(0.2)
        finally:
            recorder.send_signal(signal.SIGINT)
            recorder.wait(timeout=30)
            log.close()
        return sorted(glob.glob(os.path.join(bags, "*.bag")))

    def test_same_episodes_as_evaluate_launch(self):
        self.assertEqual(self.demo.returncode, 0, self.demo.stdout[-3000:])
        for agent in AGENTS:
            ros = episodes(os.path.join(self.run_dir, "eval", agent,
                                        "episodes.csv"))
            self.assertEqual(len(ros), EVAL_EPISODES)
            self.assertEqual(self.evaluate(agent), ros, agent)

    def test_same_commands_and_poses_step_by_step(self):
        self.assertEqual(self.demo.returncode, 0, self.demo.stdout[-3000:])
        trace = os.path.join(self.run_dir, "inproc_trace.csv")
        self.evaluate(TRACED, trace=trace)
        expected = in_process_steps(trace)
        bags = self.evaluate_through_ros_recorded(TRACED)
        self.assertEqual(len(bags), EVAL_EPISODES, bags)
        largest = 0.0
        for episode, bag in enumerate(bags):
            recorded = recorded_steps(bag)
            self.assertEqual(len(recorded), len(expected[episode]), bag)
            for step, ((cmd, obj), (cmd_ref, obj_ref)) in enumerate(
                    zip(recorded, expected[episode])):
                where = "%s step %d" % (os.path.basename(bag), step)
                self.assertEqual(len(cmd), len(cmd_ref), where)
                for a, b in zip(cmd, cmd_ref):
                    self.assertAlmostEqual(a, b, delta=TOLERANCE,
                                           msg="command, " + where)
                self.assertIsNotNone(obj, where + ": no object_poses")
                for a, b in zip(obj, obj_ref):
                    self.assertAlmostEqual(a, b, delta=TOLERANCE,
                                           msg="object position, " + where)
                largest = max([largest] + [abs(v) for v in cmd])
        # A policy that does not move would make any two evaluators agree.
        self.assertGreater(largest, 0.05, "the traced policy never moved")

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
