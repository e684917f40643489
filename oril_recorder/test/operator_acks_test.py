#!/usr/bin/env python3
"""The episode operator starts no episode before the recorder has
acknowledged the last END (the recorder's ~acks). When the acknowledgement
does not come within ~recorder_ack_timeout, or the recorder is gone, it
refuses the START, naming the episode, and a repeated START goes ahead.
A START after the recorder restarted does not wait for what the old one
received. With `rosbag record`, which publishes no acknowledgements, STARTs
do not wait.

This node plays the recorder: it listens on the episode topic and
acknowledges END of the first episode 1 s late, of the second never, of
the third at once, and stops publishing acknowledgements 3 s after the
fourth.
Only what the operator promises is asserted, never a duration that depends
on the machine's speed beyond generous margins."""

import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
from oril_msgs.msg import EpisodeEvent
from oril_recorder.srv import EndEpisode, StartEpisode
from rosgraph_msgs.msg import Log

# A recorder that never acknowledges, run as a process of its own so that
# the test can restart it.
SILENT_RECORDER = """
import rospy
from oril_msgs.msg import EpisodeEvent
rospy.init_node("silent_recorder")
acks = rospy.Publisher("~acks", EpisodeEvent, queue_size=10, latch=True)
rospy.Subscriber("/episode_restart", EpisodeEvent, lambda e: None)
rospy.spin()
"""

ACK_DELAY = 1.0    # [s, wall] late acknowledgement of the first END
ACK_TIMEOUT = 5.0  # [s, wall] the operator's ~recorder_ack_timeout (launch)
GONE_DELAY = 3.0   # [s, wall] after END 4, within the operator's wait
TIMEOUT = 30.0     # [s, wall]


class SlowRecorder(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.starts, self.ends, self.acks = [], [], []  # (id, wall time)
        self.gone = threading.Event()
        self.pub = rospy.Publisher("~acks", EpisodeEvent, queue_size=10,
                                   latch=True)
        rospy.Subscriber("/episode", EpisodeEvent, self.on_event,
                         queue_size=10, tcp_nodelay=True)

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
        elif index == 2:
            self.acknowledge(event)
        elif index == 3:
            # Gone while the operator waits for the acknowledgement.
            threading.Timer(GONE_DELAY, self.go_away).start()
        # index 1: never acknowledged

    def go_away(self):
        self.pub.unregister()
        self.gone.set()

    def acknowledge(self, event):
        with self.lock:
            self.acks.append((event.episode_id, time.time()))
        self.pub.publish(event)


class Operator(object):
    def __init__(self, name):
        rospy.wait_for_service(name + "/start", TIMEOUT)
        rospy.wait_for_service(name + "/end", TIMEOUT)
        self.start = rospy.ServiceProxy(name + "/start", StartEpisode)
        self.end_service = rospy.ServiceProxy(name + "/end", EndEpisode)

    def end(self):
        return self.end_service(outcome=1, source="")


def wait_for(condition):
    deadline = time.time() + TIMEOUT
    while time.time() < deadline and not condition():
        time.sleep(0.02)
    return condition()


def registered(topic, role):
    """Nodes the master lists for `topic`; role 0: publishers, 1:
    subscribers."""
    state = rospy.get_master().getSystemState()[2]
    return dict((t, nodes) for t, nodes in state[role]).get(topic, [])


def node_uri(node):
    code, _, uri = rospy.get_master().lookupNode(node)
    return uri if code == 1 else ""


def start_silent_recorder(replacing=""):
    """Up once the master knows the new process (a killed one stays
    registered until its successor registers)."""
    process = subprocess.Popen(["/usr/bin/python3", "-c", SILENT_RECORDER])
    if not wait_for(lambda: node_uri("/silent_recorder") not in ("", replacing)
                    and "/silent_recorder" in registered("/episode_restart", 1)):
        raise AssertionError("the silent recorder did not come up")
    return process


class OperatorAcks(unittest.TestCase):
    logs = []

    @classmethod
    def setUpClass(cls):
        # /rosout is not latched: connected to every node that logs before
        # any test asks the operators for something.
        rosout = rospy.Subscriber("/rosout", Log, cls.logs.append,
                                  queue_size=100)
        loggers = registered("/rosout", 0)
        if not wait_for(lambda: rosout.get_num_connections() >= len(loggers)):
            raise AssertionError("/rosout did not connect to %s" % loggers)

    def log(self, node, level, text):
        return [m for m in self.logs if m.name == node and m.level == level
                and text in m.msg]

    def test_start_waits_for_the_last_end(self):
        recorder = SlowRecorder()
        self.assertTrue(wait_for(lambda: "/slow_recorder/acks" in [
            topic for topic, _ in rospy.get_published_topics()]))
        operator = Operator("/episode_operator")
        first = operator.start(episode_id="", task="reach", source="")
        self.assertTrue(first.ok, first.message)
        self.assertTrue(operator.end().ok)
        # Released by the (late) acknowledgement, not by the timeout.
        second = operator.start(episode_id="", task="reach", source="")
        self.assertTrue(second.ok, second.message)
        self.assertTrue(wait_for(lambda: len(recorder.starts) == 2))
        self.assertEqual(recorder.acks[0][0], first.episode_id)
        self.assertGreaterEqual(recorder.starts[1][1], recorder.acks[0][1])
        # END 2 is never acknowledged: refused after the timeout, naming it.
        self.assertTrue(operator.end().ok)
        began = time.time()
        refused = operator.start(episode_id="", task="reach", source="")
        self.assertFalse(refused.ok)
        self.assertIn("has not acknowledged END of " + second.episode_id,
                      refused.message)
        self.assertGreaterEqual(time.time() - began, ACK_TIMEOUT / 2)
        self.assertTrue(wait_for(lambda: self.log(
            "/episode_operator", Log.WARN, second.episode_id)))
        # Started at once when repeated; nothing was published meanwhile.
        third = operator.start(episode_id="", task="reach", source="")
        self.assertTrue(third.ok, third.message)
        self.assertTrue(wait_for(lambda: len(recorder.starts) == 3))
        self.assertEqual(recorder.starts[2][0], third.episode_id)
        # END 3 acknowledged at once.
        self.assertTrue(operator.end().ok)
        fourth = operator.start(episode_id="", task="reach", source="")
        self.assertTrue(fourth.ok, fourth.message)
        # The recorder goes away while the START after END 4 waits: it is
        # refused, naming the episode; the next START does not wait for a
        # recorder without acknowledgements.
        self.assertTrue(operator.end().ok)
        gone = operator.start(episode_id="", task="reach", source="")
        self.assertTrue(recorder.gone.is_set())
        self.assertFalse(gone.ok)
        self.assertIn("is gone", gone.message)
        self.assertIn(fourth.episode_id, gone.message)
        fifth = operator.start(episode_id="", task="reach", source="")
        self.assertTrue(fifth.ok, fifth.message)
        self.assertTrue(wait_for(lambda: self.log(
            "/episode_operator", Log.INFO, "publishes no acknowledgements")))
        self.assertTrue(self.log("/episode_operator", Log.INFO,
                                 "each START waits"))

    def test_a_restarted_recorder_is_not_waited_for(self):
        recorder = start_silent_recorder()
        operator = Operator("/operator_restart")
        try:
            self.assertTrue(operator.start(episode_id="", task="reach",
                                           source="").ok)
            ended = operator.end()
            self.assertTrue(ended.ok)
            old_uri = node_uri("/silent_recorder")
            recorder.kill()
            recorder.wait()
            recorder = start_silent_recorder(replacing=old_uri)
            # The new process never heard of the END: no wait, no refusal.
            started = operator.start(episode_id="", task="reach", source="")
            self.assertTrue(started.ok, started.message)
            self.assertTrue(wait_for(lambda: self.log(
                "/operator_restart", Log.WARN,
                "restarted after END of " + ended.episode_id)))
        finally:
            recorder.kill()
            recorder.wait()

    def test_rosbag_record_is_not_waited_for(self):
        operator = Operator("/operator_plain")
        for _ in range(2):
            started = operator.start(episode_id="", task="reach", source="")
            self.assertTrue(started.ok, started.message)
            self.assertTrue(operator.end().ok)
        self.assertTrue(wait_for(lambda: self.log(
            "/operator_plain", Log.INFO, "publishes no acknowledgements")))


if __name__ == "__main__":
    rospy.init_node("slow_recorder")
    rostest.rosrun("oril_recorder", "operator_acks", OperatorAcks, sys.argv)
