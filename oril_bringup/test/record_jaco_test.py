#!/usr/bin/env python3
"""record_jaco.launch against the stand-in for the kinova-ros driver, the
Jaco driver bridge and a camera (this test publishes jpeg frames): an
episode started and ended with episode_ctl, as an operator does, is one bag
holding the driver's joint state, tool pose and velocity commands and the
camera's frames, with the operator's outcome and source in its summary."""

import glob
import os
import subprocess
import sys
import threading
import time
import unittest

import rosbag
import rospy
import rostest
import yaml
from sensor_msgs.msg import CompressedImage

DRIVER = "/j2n6s300_driver"
CAMERA = "/camera/color/image_raw/compressed"
# Start and end of a jpeg: the recorder records, it does not decode.
JPEG = b"\xff\xd8\xff\xd9"


def ctl(*args):
    return subprocess.run(["rosrun", "oril_recorder", "episode_ctl"] +
                          list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=60)


class RecordJaco(unittest.TestCase):
    def test_an_operator_episode_is_one_bag_of_the_drivers_topics(self):
        rospy.init_node("record_jaco_test")
        folder = rospy.get_param("~dir")
        for old in glob.glob(os.path.join(folder, "*")):
            os.remove(old)  # an earlier run's (the recorder has none open)
        camera = rospy.Publisher(CAMERA, CompressedImage, queue_size=10)
        running = [True]

        def frames():
            rate = rospy.Rate(15)
            while running[0] and not rospy.is_shutdown():
                m = CompressedImage()
                m.header.stamp = rospy.Time.now()
                m.format = "jpeg"
                m.data = JPEG
                camera.publish(m)
                rate.sleep()

        thread = threading.Thread(target=frames)
        thread.start()
        try:
            # START waits until the recorder listens to every topic.
            started = None
            deadline = time.time() + 60
            while time.time() < deadline:
                started = ctl("start", "--task", "reach")
                if started.returncode == 0:
                    break
                time.sleep(1.0)
            self.assertEqual(started.returncode, 0, started.stdout)
            episode = started.stdout.strip().splitlines()[-1]
            time.sleep(2.0)
            ended = ctl("end", "--outcome", "success")
            self.assertEqual(ended.returncode, 0, ended.stdout)
        finally:
            running[0] = False
            thread.join()
        # The bag closes after the recorder's postroll.
        summary_path = os.path.join(folder, episode + ".yaml")
        deadline = time.time() + 30
        summary = {}
        while time.time() < deadline:
            if os.path.exists(summary_path):
                with open(summary_path) as f:
                    summary = yaml.safe_load(f) or {}
                if summary.get("status") not in (None, "recording"):
                    break
            time.sleep(0.5)
        self.assertNotIn(summary.get("status"), (None, "recording"),
                         "episode %s never closed: %s" % (episode, summary))
        bags = glob.glob(os.path.join(folder, "*.bag"))
        self.assertEqual([os.path.basename(b) for b in bags],
                         [episode + ".bag"])
        with rosbag.Bag(bags[0]) as bag:
            topics = bag.get_type_and_topic_info().topics
        for topic, kind in [(DRIVER + "/out/joint_state", "sensor_msgs/JointState"),
                            (DRIVER + "/out/tool_pose", "geometry_msgs/PoseStamped"),
                            (DRIVER + "/in/joint_velocity", "kinova_msgs/JointVelocity"),
                            (CAMERA, "sensor_msgs/CompressedImage")]:
            self.assertIn(topic, topics, "not recorded")
            self.assertEqual(topics[topic].msg_type, kind)
            self.assertGreater(topics[topic].message_count, 5, topic)
        self.assertEqual(summary.get("source"), "teleop")
        self.assertEqual(summary.get("task"), "reach")
        self.assertEqual(summary.get("outcome"), "success")
        # (complete or not is the recorder's word on gaps in the stand-in's
        # streams, which a loaded test machine can make)


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "record_jaco", RecordJaco, sys.argv)
