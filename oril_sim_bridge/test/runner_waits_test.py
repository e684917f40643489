#!/usr/bin/env python3
"""The episode runner waits for the actors it was given and, when one never
connects, fails with an error naming it, having started no episode."""

import sys
import time
import unittest

import rospy
import rostest
from oril_msgs.msg import EpisodeEvent
from rosgraph_msgs.msg import Log

TIMEOUT = 30.0  # [s, wall] well beyond the runner's ~wait_timeout of 8 s


class RunnerWaits(unittest.TestCase):
    def test_missing_actor_is_named_and_no_episode_starts(self):
        rospy.init_node("runner_waits_test")
        logs, events = [], []
        rospy.Subscriber("/rosout", Log, logs.append, queue_size=100)
        rospy.Subscriber("/episode", EpisodeEvent, events.append)
        fatal = []
        deadline = time.time() + TIMEOUT
        while time.time() < deadline and not fatal:
            fatal = [m for m in logs if m.name == "/episode_runner" and
                     m.level >= Log.ERROR]
            time.sleep(0.1)
        self.assertTrue(fatal, "no error from the runner within %.0f s; its "
                        "log: %s" % (TIMEOUT, [m.msg for m in logs if
                                               m.name == "/episode_runner"]))
        self.assertIn("/scripted_agent", fatal[0].msg)
        self.assertIn("no episode started", fatal[0].msg)
        self.assertEqual([e.episode_id for e in events], [])


if __name__ == "__main__":
    rostest.rosrun("oril_sim_bridge", "runner_waits", RunnerWaits, sys.argv)
