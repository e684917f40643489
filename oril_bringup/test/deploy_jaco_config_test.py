#!/usr/bin/env python3
"""deploy_jaco.launch as roslaunch resolves it (`roslaunch --dump-params`):
the real arm's limits, not the simulator's. Both nodes start disabled, the
bridge takes commands from the policy node only, its speed limits are at or
below the kinova-ros driver's defaults (and the policy node's no faster),
joint 2 and 3 keep the URDF's limits, and the tool has a workspace box and a
table plane. A launch argument still reaches its node. rollout_jaco.launch
(the rollout runner on the arm) keeps all of it, switches the policy on
before the bridge, sends the arm home and writes a report; its joystick
buttons do not clash with the deadman's."""

import math
import subprocess
import sys
import unittest

import rostest
import yaml

# kinova-ros's driver defaults [deg/s] and the j2n6s300 URDF's limits [deg].
DRIVER_MAX_DEG = [10, 10, 10, 20, 20, 20]
URDF_LIMITS_DEG = {1: (47, 313), 2: (19, 341)}  # 0-based joint 2, joint 3


def dump(*args, launch="deploy_jaco.launch"):
    out = subprocess.run(
        ["roslaunch", "--dump-params", "oril_bringup", launch,
         "policy:=/nonexistent/policy"] + list(args),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        timeout=60)
    if out.returncode != 0:
        raise AssertionError("roslaunch --dump-params failed:\n" + out.stdout)
    return yaml.safe_load(out.stdout)


class DeployJacoConfig(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.params = dump()

    def param(self, name):
        self.assertIn(name, self.params, "deploy_jaco.launch sets no " + name)
        return self.params[name]

    def test_nothing_moves_at_start(self):
        self.assertIs(self.param("/policy_node/enabled"), False)
        # The bridge has no switch to start enabled; its commander is the
        # policy node.
        self.assertNotIn("/jaco_driver_bridge/enabled", self.params)
        self.assertEqual(self.param("/jaco_driver_bridge/commander"),
                         "/policy_node")
        self.assertIs(self.param("/jaco_driver_bridge/driver_services"), True)

    def test_speed_limits_at_or_below_the_drivers(self):
        bridge = self.param("/jaco_driver_bridge/max_velocity")
        self.assertEqual(len(bridge), 6)
        policy = self.param("/policy_node/max_velocity")
        self.assertEqual(len(policy), 9)  # 6 joints, 3 fingers
        for j in range(6):
            self.assertLessEqual(bridge[j], DRIVER_MAX_DEG[j], "joint %d" % (j + 1))
            self.assertLessEqual(math.degrees(policy[j]),
                                 DRIVER_MAX_DEG[j] + 1e-3, "joint %d" % (j + 1))

    def test_joint_and_cartesian_limits(self):
        low = self.param("/jaco_driver_bridge/position_min")
        high = self.param("/jaco_driver_bridge/position_max")
        for j, (lo, hi) in URDF_LIMITS_DEG.items():
            self.assertAlmostEqual(low[j], math.radians(lo), places=3)
            self.assertAlmostEqual(high[j], math.radians(hi), places=3)
        box_min = self.param("/jaco_driver_bridge/workspace_min")
        box_max = self.param("/jaco_driver_bridge/workspace_max")
        self.assertEqual(len(box_min), 3)
        self.assertTrue(all(a < b for a, b in zip(box_min, box_max)))
        table = self.param("/jaco_driver_bridge/table_z")
        self.assertGreaterEqual(table, box_min[2])

    def test_launch_arguments_reach_the_bridge(self):
        params = dump("deadman:=joy", "deadman_button:=2",
                      "driver:=my_driver")
        self.assertEqual(params["/jaco_driver_bridge/deadman/type"], "joy")
        self.assertEqual(params["/jaco_driver_bridge/deadman/button"], 2)
        self.assertEqual(params["/jaco_driver_bridge/driver"], "my_driver")

    def test_rollouts_keep_the_limits_and_gate_motion_per_episode(self):
        params = dump("dir:=/tmp/rollouts", "report_dir:=/tmp/eval",
                      "deadman:=joy", launch="rollout_jaco.launch")
        for name, value in self.params.items():
            if name.startswith(("/policy_node/", "/jaco_driver_bridge/")) \
                    and name != "/jaco_driver_bridge/deadman/type":
                self.assertEqual(params.get(name), value, name)
        self.assertEqual(params["/jaco_driver_bridge/deadman/type"], "joy")
        self.assertEqual(params["/rollout_runner/motion_services"],
                         ["/policy_node/enable", "/jaco_driver_bridge/enable"])
        self.assertEqual(params["/rollout_runner/driver"], "j2n6s300_driver")
        self.assertEqual(params["/rollout_runner/report_dir"], "/tmp/eval")
        self.assertEqual(params["/recorder/dir"], "/tmp/rollouts")
        self.assertNotIn("/episode_operator/dir", params)  # one operator
        buttons = [params["/rollout_runner/joystick/" + b]
                   for b in ("start", "success", "failure", "discard")]
        buttons.append(params["/jaco_driver_bridge/deadman/button"])
        self.assertEqual(len(set(buttons)), len(buttons), buttons)


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "deploy_jaco_config", DeployJacoConfig,
                   sys.argv)
