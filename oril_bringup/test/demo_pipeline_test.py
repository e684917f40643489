#!/usr/bin/env python3
"""Runs the demo pipeline at a tiny size and checks each stage's output:
complete bags, the demonstration split, a policy artifact per agent, and an
evaluation report of N episodes per agent; then that a second run skips
every stage, and that a recorded episode replays through the policy node
with the README's commands: one clock, one command per observation."""

import collections
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rosgraph
import rospkg
import rospy
import rostest
from oril_msgs.msg import ActionCommand
from rosgraph_msgs.msg import Clock

EPISODES = 8
EPISODE_LENGTH = 100
STEPS = 200
EVAL_EPISODES = 2
AGENTS = ["ORIL_P", "BC_all", "BC_pos"]


def run_demo(run_dir):
    script = os.path.join(rospkg.RosPack().get_path("oril_bringup"),
                          "scripts", "run_demo")
    command = ["/usr/bin/python3", script, "--run-dir", run_dir,
               "--task", "reach",
               "--episodes", str(EPISODES),
               "--episode-length", str(EPISODE_LENGTH),
               "--min-demos", "1", "--steps", str(STEPS),
               "--checkpoint-every", "100",
               "--eval-episodes", str(EVAL_EPISODES),
               "--agents", ",".join(AGENTS)]
    return subprocess.run(command, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=200)


class DemoPipeline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.run_dir = tempfile.mkdtemp(prefix="oril_demo_test_")
        cls.first = run_demo(cls.run_dir)
        print(cls.first.stdout)

    @classmethod
    def tearDownClass(cls):
        if cls.first.returncode == 0:
            shutil.rmtree(cls.run_dir, ignore_errors=True)

    def path(self, *parts):
        return os.path.join(self.run_dir, *parts)

    def test_1_pipeline_succeeds(self):
        self.assertEqual(self.first.returncode, 0, self.first.stdout[-3000:])

    def test_2_bags(self):
        bags = self.path("data", "bags")
        names = sorted(os.listdir(bags))
        self.assertEqual(len([n for n in names if n.endswith(".bag")]),
                         EPISODES, names)
        for name in names:
            if name.endswith(".yaml"):
                with open(os.path.join(bags, name)) as f:
                    self.assertIn("status: complete", f.read(), name)

    def test_3_split(self):
        with open(self.path("split", "split.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), EPISODES)
        demos = [r for r in rows if r["label"] == "demonstration"]
        self.assertGreaterEqual(len(demos), 1)
        self.assertTrue(all(r["outcome"] == "success" for r in demos))
        self.assertEqual(len(os.listdir(self.path("split", "demos"))) -
                         (1 if os.path.isdir(self.path(
                             "split", "demos", ".oril_cache")) else 0),
                         len(demos))

    def test_4_policies(self):
        for agent in AGENTS:
            policy = self.path("train", agent, "policy")
            for name in ("policy.json", "policy.pt", "dataset.yaml"):
                self.assertTrue(os.path.isfile(os.path.join(policy, name)),
                                os.path.join(policy, name))
            with open(self.path("train", agent, "checkpoint",
                                "checkpoint.json")) as f:
                self.assertEqual(json.load(f)["step"], STEPS)
            with open(self.path("train", agent, "metrics.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(max(int(r["step"]) for r in rows), STEPS, agent)

    def test_4_learned_reward_annotations(self):
        # From simulator bags, the reward agent annotates every episode with
        # its learned rewards (the demo skips the annotated bag copies).
        summary = self.path("train", "ORIL_P", "annotations", "summary.csv")
        with open(summary) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), EPISODES)
        for row in rows:
            self.assertTrue(0.0 <= float(row["mean_reward"]) <= 1.0, row)
            self.assertTrue(os.path.isfile(self.path(
                "train", "ORIL_P", "annotations", row["episode"] + ".csv")))

    def test_5_reports(self):
        for name in AGENTS + ["reference_expert"]:
            with open(self.path("eval", name, "summary.json")) as f:
                summary = json.load(f)
            self.assertEqual(summary["episodes"], EVAL_EPISODES, name)
            self.assertEqual(summary["length_mean"], EPISODE_LENGTH, name)
            with open(self.path("eval", name, "episodes.csv")) as f:
                self.assertEqual(len(list(csv.DictReader(f))), EVAL_EPISODES)
        # The scripted expert lifts the cube on these seeds.
        with open(self.path("eval", "reference_expert", "summary.json")) as f:
            self.assertEqual(json.load(f)["success_rate"], 1.0)
        with open(self.path("results.md")) as f:
            table = f.read()
        for agent in AGENTS:
            self.assertIn("| " + agent, table)

    def test_6_rerun_skips_every_stage(self):
        second = run_demo(self.run_dir)
        self.assertEqual(second.returncode, 0, second.stdout[-3000:])
        self.assertIn("generate: ", second.stdout)
        for stage in ["generate"] + ["train " + a for a in AGENTS] + [
                "evaluate " + a for a in AGENTS]:
            self.assertRegex(second.stdout, r"\[run_demo\] %s: [0-9.]+ s "
                             r"\(skipped" % stage)

    def test_7_replay_has_one_clock_and_answers_every_observation(self):
        # README "Replay": deploy.launch on simulated time, then
        # `rosbag play --clock <episode>.bag`; the recorded command stays on
        # `command`, the policy's goes to `policy_command`.
        bags = self.path("data", "bags")
        bag_path = os.path.join(bags, sorted(
            n for n in os.listdir(bags) if n.endswith(".bag"))[0])
        with rosbag.Bag(bag_path) as bag:
            topics = bag.get_type_and_topic_info().topics
            observations = [m.header.stamp for _, m, _ in
                            bag.read_messages(topics=["/joint_states"])]
        self.assertNotIn("/clock", topics, "record.launch records no /clock "
                         "by default: the player makes it")
        self.assertGreater(len(observations), 0)

        rospy.set_param("/use_sim_time", True)
        rospy.init_node("replay_check", anonymous=True)
        clock, commands = [], []
        rospy.Subscriber("/clock", Clock, lambda m: clock.append(m.clock))
        answers = rospy.Subscriber(
            "/policy_command", ActionCommand,
            lambda m: commands.append((m.header.stamp, m.velocity)))
        node = subprocess.Popen(
            ["roslaunch", "oril_bringup", "deploy.launch",
             "policy:=" + self.path("train", "BC_pos", "policy"),
             "trigger:=observation", "command:=policy_command",
             "output:=log"],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        try:
            # Play once the node listens and its answers reach us.
            master = rosgraph.Master("/replay_check")
            deadline = time.time() + 60
            while time.time() < deadline:
                subscribed = dict(master.getSystemState()[1])
                if ("/policy_node" in subscribed.get("/joint_states", []) and
                        answers.get_num_connections() > 0):
                    break
                time.sleep(0.1)
            else:
                self.fail("the policy node did not subscribe within 60 s")
            # --delay: rosbag play publishes a topic's first message 0.2 s
            # after advertising it; on a loaded machine the node has not
            # connected by then and the first observation is lost.
            played = subprocess.run(["rosbag", "play", "--clock", "-q",
                                     "--delay", "2", bag_path],
                                    stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True,
                                    timeout=120)
            self.assertEqual(played.returncode, 0, played.stdout[-2000:])
            deadline = time.time() + 10
            while len(commands) < len(observations) and time.time() < deadline:
                time.sleep(0.05)
            time.sleep(0.5)  # an extra answer would arrive by now
        finally:
            node.terminate()
            node.wait(timeout=30)
        self.assertGreater(len(clock), len(observations))
        backwards = [(a.to_sec(), b.to_sec()) for a, b in
                     zip(clock, clock[1:]) if b < a]
        self.assertEqual(backwards, [], "/clock went back")
        # The first command of a stamp answers it; later ones with the same
        # stamp can only be the watchdog's zeros (the bag has ended: the
        # source stopped, so the arm is told to stop).
        answers = collections.OrderedDict()
        extra = []
        for stamp, velocity in commands:
            if stamp.to_nsec() in answers:
                extra.append((stamp.to_sec(), velocity))
            else:
                answers[stamp.to_nsec()] = velocity
        self.assertEqual([e for e in extra if any(v != 0.0 for v in e[1])],
                         [], "a step answered twice")
        unanswered = sorted(t.to_sec() for t in observations
                            if t.to_nsec() not in answers)
        self.assertEqual(unanswered, [], "observations left unanswered")
        self.assertEqual(sorted(answers), sorted(t.to_nsec()
                                                 for t in observations))
        self.assertTrue(any(any(v != 0.0 for v in a)
                            for a in answers.values()),
                        "the policy moved on no step")


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "demo_pipeline", DemoPipeline, sys.argv)
