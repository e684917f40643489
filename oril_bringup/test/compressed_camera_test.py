#!/usr/bin/env python3
"""A jpeg camera from recording to deployment: the bags hold the camera as
sensor_msgs/CompressedImage only, the trained policy reads that topic, and
deployed on the simulator's live jpeg stream it answers every step with its
own command (the policy node answers zeros for a step it cannot read)."""

import glob
import json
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
import yaml

CAMERA = "camera/image_raw/compressed"
EPISODES = 6
EPISODE_LENGTH = 60
EVAL_LENGTH = 40
AGENT = "BC_pos"


class CompressedCamera(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.run_dir = tempfile.mkdtemp(prefix="oril_compressed_test_")
        bringup = rospkg.RosPack().get_path("oril_bringup")
        with open(os.path.join(bringup, "config",
                               "dataset_sim_pixels.yaml")) as f:
            dataset = yaml.safe_load(f)
        dataset["observation"]["image"]["topic"] = CAMERA
        cls.dataset = os.path.join(cls.run_dir, "dataset_compressed.yaml")
        with open(cls.dataset, "w") as f:
            yaml.safe_dump(dataset, f)
        cls.demo = subprocess.run(
            ["/usr/bin/python3", os.path.join(bringup, "scripts", "run_demo"),
             "--run-dir", cls.run_dir, "--stages", "generate,split,train",
             "--task", "reach", "--episodes", str(EPISODES),
             "--episode-length", str(EPISODE_LENGTH), "--min-demos", "1",
             "--topics", "[%s, joint_states, command, task_status, /tf, "
                         "/tf_static]" % CAMERA,
             "--dataset", cls.dataset, "--agents", AGENT, "--steps", "20",
             "--checkpoint-every", "20", "--reference", ""],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            timeout=200)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.run_dir, ignore_errors=True)

    def policy(self):
        return os.path.join(self.run_dir, "train", AGENT, "policy")

    def test_1_bags_hold_the_jpeg_camera_only(self):
        self.assertEqual(self.demo.returncode, 0, self.demo.stdout[-3000:])
        bags = sorted(glob.glob(os.path.join(self.run_dir, "data", "bags",
                                             "*.bag")))
        self.assertEqual(len(bags), EPISODES)
        with rosbag.Bag(bags[0]) as bag:
            topics = bag.get_type_and_topic_info().topics
            self.assertEqual(topics["/" + CAMERA].msg_type,
                             "sensor_msgs/CompressedImage")
            self.assertNotIn("/camera/image_raw", topics)
            _, image, _ = next(bag.read_messages(topics=["/" + CAMERA]))
            self.assertIn("jpeg", image.format)
            self.assertEqual(image.data[:2], b"\xff\xd8")  # JPEG SOI

    def test_2_policy_reads_the_compressed_topic(self):
        self.assertEqual(self.demo.returncode, 0, self.demo.stdout[-3000:])
        with open(os.path.join(self.policy(), "dataset.yaml")) as f:
            self.assertEqual(
                yaml.safe_load(f)["observation"]["image"]["topic"], CAMERA)
        with open(os.path.join(self.policy(), "policy.json")) as f:
            spec = json.load(f)
        self.assertEqual(spec["observation"]["image"]["height"], 64, spec)
        self.assertEqual(spec["observation"]["image"]["width"], 64, spec)

    def test_3_deployed_on_the_live_jpeg_stream(self):
        self.assertEqual(self.demo.returncode, 0, self.demo.stdout[-3000:])
        bags = os.path.join(self.run_dir, "deploy_bags")
        log = open(os.path.join(self.run_dir, "record.log"), "w")
        recorder = subprocess.Popen(
            ["roslaunch", "oril_bringup", "record.launch", "dir:=" + bags,
             "topics:=[command, %s]" % CAMERA, "use_sim_time:=true",
             "output:=log"], stdout=log, stderr=subprocess.STDOUT)
        try:
            result = subprocess.run(
                ["roslaunch", "oril_bringup", "evaluate.launch",
                 "policy:=" + self.policy(), "task:=reach", "episodes:=1",
                 "base_seed:=100000", "episode_length:=%d" % EVAL_LENGTH,
                 "wait_for_recorder:=/recorder", "output:=log",
                 "report_dir:=" + os.path.join(self.run_dir, "eval")],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                timeout=150)
            self.assertEqual(result.returncode, 0, result.stdout[-3000:])
            deadline = time.time() + 30
            while time.time() < deadline and (
                    not glob.glob(os.path.join(bags, "*.bag")) or
                    glob.glob(os.path.join(bags, "*.active"))):
                time.sleep(0.2)
        finally:
            recorder.send_signal(signal.SIGINT)
            recorder.wait(timeout=30)
            log.close()
        recorded = glob.glob(os.path.join(bags, "*.bag"))
        self.assertEqual(len(recorded), 1, recorded)
        commands, images = {}, set()
        with rosbag.Bag(recorded[0]) as bag:
            for topic, msg, _ in bag.read_messages():
                stamp = msg.header.stamp.to_nsec()
                if topic == "/command":
                    commands.setdefault(stamp, list(msg.velocity))
                elif topic == "/" + CAMERA:
                    images.add(stamp)
        self.assertEqual(len(commands), EVAL_LENGTH)
        for stamp, velocity in sorted(commands.items()):
            self.assertIn(stamp, images, "a command without its jpeg frame")
            self.assertTrue(any(v != 0.0 for v in velocity),
                            "zero command at %d: the policy node could not "
                            "read the step" % stamp)


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "compressed_camera", CompressedCamera,
                   sys.argv)
