#!/usr/bin/env python3
"""The bridge in real-time mode publishes each control step's observation on
camera/image_raw, joint_states and task_status with one stamp, stamps that
only increase, and steps no faster than its control period. The rate it
reaches depends on the machine's load: printed, not asserted."""

import statistics
import sys
import threading
import unittest

import rospy
import rostest
from oril_msgs.msg import TaskStatus
from sensor_msgs.msg import Image, JointState

TIMEOUT = 60.0  # [s, wall]: a bound for a loaded machine
STEPS = 60  # messages per topic
CONTROL_PERIOD = 0.05  # the bridge's default control_period [s]
TOPICS = {"camera/image_raw": Image, "joint_states": JointState,
          "task_status": TaskStatus}


class RealtimeMode(unittest.TestCase):
    def setUp(self):
        rospy.init_node("realtime_mode_test")
        self.lock = threading.Lock()
        self.stamps = {topic: [] for topic in TOPICS}
        self.enough = threading.Event()
        for topic, kind in TOPICS.items():
            rospy.Subscriber(topic, kind, self.collect, topic,
                             queue_size=1000)

    def collect(self, message, topic):
        with self.lock:
            self.stamps[topic].append(message.header.stamp.to_sec())
            if all(len(s) >= STEPS for s in self.stamps.values()):
                self.enough.set()

    def test_one_observation_per_step_on_every_topic(self):
        self.assertTrue(self.enough.wait(TIMEOUT), "fewer than %d messages "
                        "per topic in %.0f s: %s" % (STEPS, TIMEOUT, {
                            t: len(s) for t, s in self.stamps.items()}))
        with self.lock:
            stamps = {t: list(s) for t, s in self.stamps.items()}
        for topic, values in stamps.items():
            self.assertTrue(all(b > a for a, b in zip(values, values[1:])),
                            "%s: stamps do not increase" % topic)
        # Subscriptions start at different moments: compare the steps that
        # every topic saw.
        first = max(s[0] for s in stamps.values())
        last = min(s[-1] for s in stamps.values())
        steps = [set(x for x in s if first <= x <= last)
                 for s in stamps.values()]
        self.assertGreater(len(steps[0]), STEPS // 2)
        for topic, seen in zip(stamps, steps):
            self.assertEqual(seen, steps[0], "%s is not stamped like %s" % (
                topic, list(stamps)[0]))
        periods = [b - a for a, b in zip(stamps["joint_states"],
                                         stamps["joint_states"][1:])]
        median = statistics.median(periods)
        print("[ rate ] %.2f Hz (median period %.1f ms, max %.1f ms)" % (
            1.0 / median, median * 1e3, max(periods) * 1e3))
        # The clock paces the steps: a loaded machine slows them, nothing
        # makes them faster.
        self.assertGreater(median, 0.9 * CONTROL_PERIOD)


if __name__ == "__main__":
    rostest.rosrun("oril_sim_bridge", "realtime_mode", RealtimeMode,
                   sys.argv)
