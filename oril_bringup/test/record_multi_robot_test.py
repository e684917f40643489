#!/usr/bin/env python3
"""Checks a multi-robot recording (record_multi_robot.test): ROBOTS simulated
robots in /robot_<k>, one recorder, one dataset directory. Asserts the bag
count per robot, that every summary names its robot, that no bag holds
another robot's topics or tf frames, exact message counts, and that the
learner's bag converter loads every episode of every robot into one dataset
(`train` on the whole folder, a handful of updates) with the expected
number of steps."""

import glob
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospkg
import rospy
import rostest
import yaml

# Per-step topics of the simulator (relative to the robot's namespace).
STEP_TOPICS = ["camera/image_raw", "camera/camera_info", "joint_states",
               "object_poses", "command", "task_status"]


class RecordMultiRobot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("record_multi_robot_test")
        cls.dir = rospy.get_param("~dir")
        cls.robots = ["robot_%d" % k
                      for k in range(1, rospy.get_param("~robots") + 1)]
        cls.episodes = rospy.get_param("~episodes")
        cls.length = rospy.get_param("~episode_length")
        # Each bridge's ~max_step_rate [steps/s, wall].
        cls.step_rate = rospy.get_param("~step_rate")
        timeout = rospy.get_param("~timeout", 60.0)
        # Every episode closed: its summary no longer says "recording".
        deadline = time.time() + timeout
        expected = len(cls.robots) * cls.episodes
        cls.closed_in_time = False
        while time.time() < deadline:
            closed = [s for s in cls.summaries().values()
                      if s.get("status") != "recording"]
            if len(closed) >= expected:
                cls.closed_in_time = True
                break
            time.sleep(0.5)
        cls.summary = cls.summaries()
        cls.timeout = timeout

    def test_0_every_episode_closed_in_time(self):
        self.assertTrue(self.closed_in_time,
                        "%d episodes were not all closed within %.0f s: %s"
                        % (len(self.robots) * self.episodes, self.timeout,
                           sorted(self.summary)))

    @classmethod
    def summaries(cls):
        out = {}
        for path in glob.glob(os.path.join(cls.dir, "*.yaml")):
            with open(path) as f:
                out[os.path.basename(path)[:-len(".yaml")]] = yaml.safe_load(f)
        return out

    def bags_of(self, robot):
        return sorted(glob.glob(os.path.join(self.dir, robot + "_*.bag")))

    def test_1_bag_count_per_robot(self):
        all_bags = glob.glob(os.path.join(self.dir, "*.bag"))
        self.assertEqual(len(all_bags), len(self.robots) * self.episodes,
                         sorted(all_bags))
        for robot in self.robots:
            self.assertEqual(len(self.bags_of(robot)), self.episodes, robot)
        self.assertEqual(glob.glob(os.path.join(self.dir, "*.active")), [])

    def test_2_every_summary_names_its_robot_and_is_complete(self):
        self.assertEqual(len(self.summary), len(self.robots) * self.episodes)
        for episode_id, s in self.summary.items():
            robot = episode_id.split("_reach_")[0]
            self.assertIn(robot, self.robots, episode_id)
            self.assertEqual(s["robot"], robot, episode_id)
            self.assertEqual(s["status"], "complete",
                             "%s: %s" % (episode_id, s["problems"]))
            self.assertEqual(s["dropped"], 0, episode_id)
            self.assertEqual(s["seq_missing"], 0, episode_id)
            self.assertEqual(s["warnings"], [], episode_id)
            # Wall-clock stamps, steps throttled to ~max_step_rate.
            self.assertGreaterEqual(s["duration"],
                                    0.9 * (self.length - 1) / self.step_rate,
                                    episode_id)
        # Each robot ran its own seed range.
        seeds = {r: sorted(int(i.rsplit("_s", 1)[1]) for i in self.summary
                           if i.startswith(r + "_"))
                 for r in self.robots}
        for a in self.robots:
            for b in self.robots:
                if a != b:
                    self.assertFalse(set(seeds[a]) & set(seeds[b]), seeds)

    def test_3_no_cross_talk_and_exact_counts(self):
        for robot in self.robots:
            ns = "/" + robot + "/"
            for path in self.bags_of(robot):
                counts = {}
                with rosbag.Bag(path) as bag:
                    for topic, msg, _ in bag.read_messages():
                        counts[topic] = counts.get(topic, 0) + 1
                        if topic in ("/tf", "/tf_static"):
                            for t in msg.transforms:
                                self.assertTrue(
                                    t.child_frame_id.startswith(robot + "/"),
                                    "%s: %s" % (path, t.child_frame_id))
                                self.assertTrue(
                                    t.header.frame_id.startswith(robot + "/"),
                                    "%s: %s" % (path, t.header.frame_id))
                        else:
                            self.assertTrue(topic.startswith(ns),
                                            "%s: %s" % (path, topic))
                            header = getattr(msg, "header", None)
                            if header is not None and header.frame_id:
                                self.assertTrue(
                                    header.frame_id.startswith(robot + "/"),
                                    "%s %s: %s" % (path, topic,
                                                   header.frame_id))
                expected = {ns + t: self.length for t in STEP_TOPICS}
                expected[ns + "episode"] = 2
                expected["/tf"] = self.length
                # The robot's latched fixed frames, once in every bag.
                expected["/tf_static"] = 1
                self.assertEqual(counts, expected, path)
                summary = self.summary[os.path.basename(path)[:-4]]
                self.assertEqual(summary["messages"], sum(counts.values()))

    def test_4_learner_loads_every_robot_into_one_dataset(self):
        bringup = rospkg.RosPack().get_path("oril_bringup")
        out = tempfile.mkdtemp(prefix="oril_multi_train_")
        demo = self.bags_of(self.robots[0])[0]
        command = ["rosrun", "oril_learning", "train",
                   "--config", os.path.join(bringup, "config",
                                            "train_sim.yaml"),
                   "-d", demo, "-u", os.path.join(self.dir, "*.bag"),
                   "-o", out, "-s", "2"]
        result = subprocess.run(command, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True,
                                timeout=120)
        print(result.stdout[-4000:])
        self.assertEqual(result.returncode, 0, result.stdout[-3000:])
        total = len(self.robots) * self.episodes
        self.assertIn("dataset: 1 demonstration and %d unlabeled episodes, "
                      "%d steps, 0 bags skipped" % (total - 1,
                                                    total * self.length),
                      result.stdout)
        with open(os.path.join(out, "dataset_report.yaml")) as f:
            report = yaml.safe_load(f)
        shutil.rmtree(out, ignore_errors=True)
        self.assertEqual(report["steps"], total * self.length)
        self.assertEqual(report["skipped"], [])
        ids = sorted(e["id"] for e in report["episodes"])
        self.assertEqual(ids, sorted(self.summary))
        for e in report["episodes"]:
            self.assertEqual(e["length"], self.length, e)
            self.assertNotIn("dropped_steps", e)


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "record_multi_robot", RecordMultiRobot,
                   sys.argv)
