#!/usr/bin/env python3
"""The episode runner starts no episode before the recorder has acknowledged
the last END (the recorder's ~acks), and when an acknowledgement never
comes it warns, naming the episode, and goes on after ~recorder_ack_timeout.

This node plays the recorder: it listens on the episode topic and on
joint_states (its ~topics, so the runner's listener wait passes), and
acknowledges END of the first episode 1 s late, of the second never, of the
third at once, and then goes away (it stops publishing acknowledgements
when the fourth episode starts).
Only what the runner promises is asserted, never a duration that depends on
the machine's speed beyond the generous margins."""

import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from oril_msgs.msg import EpisodeEvent
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState

ACK_DELAY = 1.0    # [s, wall] late acknowledgement of the first END
ACK_TIMEOUT = 5.0  # [s, wall] the runner's ~recorder_ack_timeout (launch)
EPISODES = 5
TIMEOUT = 60.0     # [s, wall]


class SlowRecorder(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.starts, self.ends, self.acks = [], [], []  # (id, wall time)
        self.pub = rospy.Publisher("~acks", EpisodeEvent, queue_size=10,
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
                index = len(self.starts) - 1
                if index == 3:
                    # Gone from here on. Not right after acknowledging END
                    # 3: an unregistered publisher may drop what it has not
                    # sent yet, and START 4 shows that it arrived.
                    self.pub.unregister()
                return
            self.ends.append((event.episode_id, now))
            index = len(self.ends) - 1
        if index == 0:
            threading.Timer(ACK_DELAY, self.acknowledge, [event]).start()
        elif index == 2:
            self.acknowledge(event)
        # index 1: never acknowledged; 3, 4: nobody acknowledges

    def acknowledge(self, event):
        with self.lock:
            self.acks.append((event.episode_id, time.time()))
        self.pub.publish(event)


def not_acknowledged(logs, episode_id):
    return [m for m in logs if m.name == "/episode_runner" and
            m.level == Log.WARN and
            "has not acknowledged END of " + episode_id in m.msg]


class RunnerAcks(unittest.TestCase):
    def test_next_episode_waits_for_the_acknowledgement(self):
        rospy.init_node("slow_recorder")
        logs = []
        rospy.Subscriber("/rosout", Log, logs.append, queue_size=100)
        recorder = SlowRecorder()
        deadline = time.time() + TIMEOUT
        while time.time() < deadline and not recorder.ends:
            time.sleep(0.01)
        # While the runner waits for the (late) acknowledgement of END 1 it
        # is subscribed to them (it keeps the subscription only when they
        # connected, and drops it once the recorder is gone, at END 4).
        state = rosgraph.Master("/slow_recorder").getSystemState()
        subscribers = dict((topic, nodes) for topic, nodes in state[1])
        self.assertIn("/episode_runner",
                      subscribers.get("/slow_recorder/acks", []))
        while time.time() < deadline and len(recorder.ends) < EPISODES:
            time.sleep(0.05)
        runner_log = lambda: [m.msg for m in logs
                              if m.name == "/episode_runner"]
        self.assertEqual(len(recorder.ends), EPISODES,
                         "runner log: %s" % runner_log())
        starts, ends, acks = recorder.starts, recorder.ends, recorder.acks
        self.assertEqual([s[0] for s in starts], [e[0] for e in ends])
        # Episode 2 started only after END 1 was acknowledged, and without a
        # warning: the acknowledgement, not the timeout, released it.
        self.assertEqual(acks[0][0], ends[0][0])
        self.assertGreaterEqual(starts[1][1], acks[0][1])
        # END 2 never acknowledged: the runner waits its timeout, warns
        # naming the episode, and goes on (the warning may come after END 3:
        # /rosout is another connection).
        while time.time() < deadline and not not_acknowledged(logs,
                                                              ends[1][0]):
            time.sleep(0.05)
        self.assertTrue(not_acknowledged(logs, ends[1][0]),
                        "no warning naming %s; runner log: %s" % (
                            ends[1][0], runner_log()))
        self.assertGreaterEqual(starts[2][1] - ends[1][1], ACK_TIMEOUT / 2)
        # One connection, in order: had END 1 timed out, its warning would
        # have come before END 2's.
        self.assertEqual(not_acknowledged(logs, ends[0][0]), [])
        # Gone after END 3: at END 4 the runner says so once, as an error,
        # and waits no more (no timeout warning for END 4 or END 5).
        gone = lambda: [m for m in logs if m.name == "/episode_runner" and
                        m.level == Log.ERROR and "is gone" in m.msg]
        while time.time() < deadline and not gone():
            time.sleep(0.05)
        self.assertEqual(len(gone()), 1, runner_log())
        self.assertIn(ends[3][0], gone()[0].msg)
        self.assertEqual(not_acknowledged(logs, ends[3][0]), [])
        self.assertEqual(not_acknowledged(logs, ends[4][0]), [])


if __name__ == "__main__":
    rostest.rosrun("oril_sim_bridge", "runner_acks", RunnerAcks, sys.argv)
