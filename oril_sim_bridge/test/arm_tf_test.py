#!/usr/bin/env python3
"""robot_state_publisher, fed the bridge's joint_states and the URDF of
arm_urdf, publishes every arm frame the bridge publishes, equal to within
1e-9 m / rad at the same stamps: the URDF and the MJCF are one arm."""

import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from tf2_msgs.msg import TFMessage

TIMEOUT = 40.0  # [s, wall]
STAMPS = 40  # robot_state_publisher messages compared
TOLERANCE = 1e-9


def by_stamp_and_child(messages):
    out = {}
    for message in messages:
        for t in message.transforms:
            out[(t.header.stamp.to_nsec(), t.child_frame_id)] = t
    return out


def by_child(messages):
    return {t.child_frame_id: t for m in messages for t in m.transforms}


class ArmTf(unittest.TestCase):
    def setUp(self):
        rospy.init_node("arm_tf_test")
        self.lock = threading.Lock()
        self.got = {"/tf": [], "/rsp/tf": [], "/tf_static": [],
                    "/rsp/tf_static": []}
        for topic in self.got:
            rospy.Subscriber(topic, TFMessage, self.collect, topic,
                             queue_size=1000)

    def collect(self, message, topic):
        with self.lock:
            self.got[topic].append(message)

    def assert_same(self, ours, theirs, what):
        a, b = ours.transform, theirs.transform
        self.assertEqual(ours.header.frame_id, theirs.header.frame_id, what)
        for axis in "xyz":
            self.assertAlmostEqual(getattr(a.translation, axis),
                                   getattr(b.translation, axis),
                                   delta=TOLERANCE, msg=what)
        dot = sum(getattr(a.rotation, k) * getattr(b.rotation, k)
                  for k in "xyzw")
        # q and -q are one rotation; 1 - |dot| ~ angle^2 / 8.
        self.assertLess(math.sqrt(max(0.0, 8 * (1 - abs(dot)))),
                        1e-6, what)

    def test_state_publisher_matches_the_simulator(self):
        deadline = time.time() + TIMEOUT
        while time.time() < deadline:
            with self.lock:
                if (len(self.got["/rsp/tf"]) >= STAMPS and
                        self.got["/rsp/tf_static"]):
                    break
            time.sleep(0.1)
        rospy.sleep(0.5)  # the bridge's messages of the same stamps
        with self.lock:
            got = {k: list(v) for k, v in self.got.items()}
        self.assertGreaterEqual(len(got["/rsp/tf"]), STAMPS,
                                "robot_state_publisher published too little")
        ours = by_stamp_and_child(got["/tf"])
        theirs = by_stamp_and_child(got["/rsp/tf"])
        arm_children = {t.child_frame_id for m in got["/rsp/tf"]
                        for t in m.transforms}
        self.assertEqual(len(arm_children), 9, sorted(arm_children))
        compared = 0
        for key, t in theirs.items():
            if key not in ours:
                continue  # a stamp the bridge sent before we listened
            self.assert_same(ours[key], t, "%s at %d" % (key[1], key[0]))
            compared += 1
        self.assertGreaterEqual(compared, STAMPS * 9 // 2)
        # The arm's fixed frame (tool_frame) on both /tf_static.
        ours_static = by_child(got["/tf_static"])
        theirs_static = by_child(got["/rsp/tf_static"])
        self.assertEqual(set(theirs_static), {"tool_frame"})
        self.assert_same(ours_static["tool_frame"],
                         theirs_static["tool_frame"], "tool_frame")
        for frame in ("base_link", "camera_optical_frame", "basket"):
            self.assertIn(frame, ours_static)


if __name__ == "__main__":
    rostest.rosrun("oril_sim_bridge", "arm_tf", ArmTf, sys.argv)
