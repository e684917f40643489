#!/usr/bin/env python3
"""The stop switch and the health of the arm from a terminal, with the stock
ROS tools and nothing of ours in Python: `rosservice call .../enable`,
`rostopic echo /diagnostics`, `rostopic pub` of our command message (as the
bridge's one commander, `__name:=stock_teleop`), and `rosbag record` of the
driver's kinova_msgs topic (a type that is not installed: the bag keeps its
definition). The kinova-ros driver is the tests' stand-in."""

import math
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rostest

BRIDGE = "/jaco_driver_bridge"
VELOCITY = "/j2n6s300_driver/in/joint_velocity"
RECORDED = 100  # driver messages rosbag records (1 s at 100 Hz)
JOINTS = ["j2n6s300_joint_%d" % i for i in range(1, 7)] + [
    "j2n6s300_joint_finger_%d" % i for i in range(1, 4)]


def run(*command, timeout=30):
    return subprocess.run(list(command), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True,
                          timeout=timeout)


class StockTools(unittest.TestCase):
    def wait_for_service(self):
        for _ in range(100):
            if run("rosservice", "list").stdout.find(BRIDGE + "/enable") >= 0:
                return
            time.sleep(0.2)
        self.fail("no %s/enable service" % BRIDGE)

    def diagnostics(self):
        result = run("rostopic", "echo", "-n", "1", "/diagnostics")
        self.assertEqual(result.returncode, 0, result.stdout)
        return result.stdout

    def test_enable_service_and_diagnostics_from_a_terminal(self):
        self.wait_for_service()
        off = run("rosservice", "call", BRIDGE + "/enable", "data: false")
        self.assertEqual(off.returncode, 0, off.stdout)
        self.assertIn("success: True", off.stdout)
        self.assertIn("disabled", off.stdout)
        # The next diagnostics say so.
        deadline = time.time() + 10
        while time.time() < deadline:
            text = self.diagnostics()
            if "disabled: sending zero velocity" in text:
                break
        self.assertIn("jaco_driver_bridge", text)
        self.assertIn("disabled: sending zero velocity", text)
        on = run("rosservice", "call", BRIDGE + "/enable", "data: true")
        self.assertIn("success: True", on.stdout)
        self.assertIn("commands from /stock_teleop pass", on.stdout)
        off = run("rosservice", "call", BRIDGE + "/enable", "data: false")
        self.assertIn("success: True", off.stdout)

    def test_command_by_rostopic_pub_recorded_by_rosbag(self):
        # Condition-based, for a loaded machine: publish until the bridge
        # reports the commands pass, then let rosbag record a fixed number
        # of the driver's messages (-l) and end by itself.
        self.wait_for_service()
        on = run("rosservice", "call", BRIDGE + "/enable", "data: true")
        self.assertIn("success: True", on.stdout)
        bag = os.path.join(tempfile.mkdtemp(prefix="oril_stock_"), "d.bag")
        velocity = [0.1] * 6 + [0.0] * 3
        command = ("{header: {stamp: now}, name: %s, velocity: %s}"
                   % (JOINTS, velocity))
        publisher = subprocess.Popen(
            ["rostopic", "pub", "-r", "20", "/command",
             "oril_msgs/ActionCommand", command, "__name:=stock_teleop"],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        try:
            deadline = time.time() + 60
            passing = False
            while time.time() < deadline and not passing:
                passing = "commands pass to the driver" in self.diagnostics()
            self.assertTrue(passing, "the bridge never reported rostopic "
                            "pub's commands as passing")
            recorder = subprocess.Popen(
                ["rosbag", "record", "-l", str(RECORDED), "-O", bag,
                 VELOCITY, "__name:=stock_bag"],
                stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
            try:
                recorder.wait(timeout=60)
            except subprocess.TimeoutExpired:
                recorder.send_signal(signal.SIGINT)
                recorder.wait(timeout=10)
                self.fail("rosbag record -l %d did not end in 60 s" % RECORDED)
        finally:
            publisher.send_signal(signal.SIGINT)
            publisher.wait(timeout=10)
        # deg/s of 0.1 rad/s, as float32.
        moving_value = struct.pack("<f", math.degrees(0.1))
        with rosbag.Bag(bag) as b:
            info = b.get_type_and_topic_info().topics[VELOCITY]
            self.assertEqual(info.msg_type, "kinova_msgs/JointVelocity")
            self.assertEqual(info.message_count, RECORDED)
            moving = 0
            for _, msg, _ in b.read_messages(topics=[VELOCITY], raw=True):
                data = msg[1]
                self.assertEqual(len(data), 28)  # joint1..joint7, float32
                if data != bytes(28):
                    moving += 1
                    self.assertEqual(data[:24], moving_value * 6)
                    self.assertEqual(data[24:], bytes(4))  # joint7
        self.assertGreater(moving, 0, "rostopic pub commands never moved")


if __name__ == "__main__":
    rostest.rosrun("oril_learning", "stock_tools", StockTools, sys.argv)
