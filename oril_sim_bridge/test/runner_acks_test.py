#!/usr/bin/env python3
"""The episode runner starts no episode before the recorder has acknowledged
the last END (the recorder's ~events), and when an acknowledgement never
comes it warns, naming the episode, and goes on after ~recorder_ack_timeout.

This node plays the recorder: it listens on the episode topic and on
joint_states (its ~topics, so the runner's listener wait passes), and
acknowledges END of the first episode 1.5 s late and of the second never."""

import sys
import threading
import time
import unittest

import rospy
import rostest
from oril_msgs.msg import EpisodeEvent
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState

ACK_DELAY = 1.5    # [s, wall] late acknowledgement of the first END
ACK_TIMEOUT = 2.0  # [s, wall] the runner's ~recorder_ack_timeout (launch)
EPISODES = 3
TIMEOUT = 60.0     # [s, wall]


class SlowRecorder(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.starts, self.ends, self.acks = [], [], []  # (id, wall time)
        self.pub = rospy.Publisher("~events", EpisodeEvent, queue_size=10,
                                   latch=True)
        rospy.Subscriber("/episode", EpisodeEvent, self.on_event,
                         queue_size=10, tcp_nodelay=True)
        rospy.Subscriber("/joint_states", JointState, lambda m: None,
                         queue_size=1)

    def on_event(self, event):
        now = time.time()
        with self.lock:
            if event.event == EpisodeEvent.START:
                self.starts.append((event.episode_id, now))
                return
            self.ends.append((event.episode_id, now))
            index = len(self.ends) - 1
        if index == 0:
            threading.Timer(ACK_DELAY, self.acknowledge, [event]).start()
        elif index >= 2:
            self.acknowledge(event)
        # index 1: never acknowledged

    def acknowledge(self, event):
        with self.lock:
            self.acks.append((event.episode_id, time.time()))
        self.pub.publish(event)


class RunnerAcks(unittest.TestCase):
    def test_next_episode_waits_for_the_acknowledgement(self):
        rospy.init_node("slow_recorder")
        logs = []
        rospy.Subscriber("/rosout", Log, logs.append, queue_size=100)
        recorder = SlowRecorder()
        deadline = time.time() + TIMEOUT
        while time.time() < deadline and len(recorder.ends) < EPISODES:
            time.sleep(0.05)
        runner_log = [m for m in logs if m.name == "/episode_runner"]
        self.assertEqual(len(recorder.ends), EPISODES,
                         "runner log: %s" % [m.msg for m in runner_log])
        starts, ends, acks = recorder.starts, recorder.ends, recorder.acks
        self.assertEqual([s[0] for s in starts], [e[0] for e in ends])
        # Episode 2 started only after END 1 was acknowledged (1.5 s late).
        self.assertEqual(acks[0][0], ends[0][0])
        self.assertGreaterEqual(starts[1][1], acks[0][1])
        self.assertGreaterEqual(starts[1][1] - ends[0][1], ACK_DELAY - 0.1)
        # END 2 never acknowledged: the runner waited its timeout, went on,
        # and said so naming the episode.
        self.assertGreaterEqual(starts[2][1] - ends[1][1], ACK_TIMEOUT - 0.1)
        warnings = [m.msg for m in runner_log if m.level == Log.WARN and
                    "has not acknowledged END of " + ends[1][0] in m.msg]
        self.assertTrue(warnings, "no warning naming %s; runner log: %s" % (
            ends[1][0], [m.msg for m in runner_log]))
        self.assertTrue(any("/slow_recorder/events" in m.msg
                            for m in runner_log))


if __name__ == "__main__":
    rostest.rosrun("oril_sim_bridge", "runner_acks", RunnerAcks, sys.argv)
