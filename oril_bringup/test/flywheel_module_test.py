#!/usr/bin/env python3
"""The flywheel's pure parts (oril_bringup.flywheel): which round an
episode belongs to, which episodes a round's split reads (labels, discards,
incomplete bags, added successes), the binomial interval of its table, the
settings a resumed run may change, and the warm start's copy. Temporary
folders only."""

import argparse
import os
import shutil
import sys
import tempfile
import unittest
from unittest import mock

import rostest
from oril_bringup import PipelineError, demo_stages, flywheel, paths, splits


def summary(episode_id, source, outcome, status="complete"):
    return ("episode_id: %s\ntask: reach\nsource: %s\noutcome: %s\n"
            "status: %s\nbag: %s.bag\n" % (episode_id, source, outcome,
                                           status, episode_id))


def shipped_settings(**changes):
    """The flywheel's settings as its command resolves them from the
    shipped flywheel.yaml and demo.yaml, with `changes`."""
    kinds = dict(demo_stages.SETTINGS, **flywheel.SETTINGS)
    config = os.path.join(paths.package_path("oril_bringup"), "config")
    settings = demo_stages.resolve_settings(
        kinds, argparse.Namespace(**dict.fromkeys(kinds)),
        [os.path.join(config, "flywheel.yaml"),
         os.path.join(config, "demo.yaml")])
    settings.update(changes)
    return settings


class FlywheelModule(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="oril_flywheel_module_")
        self.bags = os.path.join(self.dir, "bags")
        os.makedirs(self.bags)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def episode(self, episode_id, source, outcome, status="complete",
                bag=True):
        with open(os.path.join(self.bags, episode_id + ".yaml"), "w") as f:
            f.write(summary(episode_id, source, outcome, status))
        if bag:
            open(os.path.join(self.bags, episode_id + ".bag"), "w").close()

    def test_rounds_and_seeds_of_sources_and_ids(self):
        self.assertEqual(flywheel.round_source(3), "policy/round_3")
        self.assertEqual(flywheel.round_of("policy/round_3"), 3)
        self.assertEqual(flywheel.round_of("policy/round_12"), 12)
        # Anything else is the initial dataset's, a deployed policy too.
        for source in ("scripted/expert", "policy/oril_p", "", None,
                       "policy/round_", "policy/round_2x"):
            self.assertEqual(flywheel.round_of(source), 0, source)
        self.assertEqual(flywheel.seed_of("lift_20261224T1_00003_s310002"),
                         310002)
        self.assertIsNone(flywheel.seed_of("jaco_7"))

    def test_a_resumed_round_goes_on_after_its_seeds(self):
        def recorded(*seeds):
            return [{"episode_id": "lift_x_%05d_s%d" % (i, s)}
                    for i, s in enumerate(seeds)]

        self.assertEqual(flywheel.next_rollout_seed(310000, []), 310000)
        self.assertEqual(flywheel.next_rollout_seed(
            310000, recorded(310000, 310001)), 310002)
        # Seed 310001 was interrupted (no complete bag): not again.
        self.assertEqual(flywheel.next_rollout_seed(
            310000, recorded(310000, 310002)), 310003)
        # A real arm's ids carry no seed: the count of rollouts moves on.
        self.assertEqual(flywheel.next_rollout_seed(
            310000, [{"episode_id": "rollout_1"}]), 310001)

    def test_only_complete_kept_episodes_with_their_labels(self):
        self.episode("e0", "scripted/expert", "success")
        self.episode("e1", "scripted/random", "failure")
        self.episode("e2", "policy/round_1", "failure")
        self.episode("e3", "policy/round_1", "success", status="incomplete")
        self.episode("e4", "policy/round_2", "success", bag=False)
        self.episode("e5", "policy/round_2", "success")
        with open(os.path.join(self.bags, "labels.yaml"), "w") as f:
            f.write("e1: {role: demonstration}\ne2: {outcome: success}\n"
                    "e5: {role: discard}\n")
        episodes = flywheel.read_episodes(self.bags)
        self.assertEqual([(e["episode_id"], e["round"], e["outcome"],
                           e["role"]) for e in episodes],
                         [("e0", 0, "success", ""),
                          ("e1", 0, "failure", "demonstration"),
                          ("e2", 1, "success", "")])
        self.assertEqual(episodes[0]["bag_path"],
                         os.path.join(self.bags, "e0.bag"))

    def split(self, episodes, k, add_successes=False):
        return flywheel.round_split(episodes, k, 0.0, 2, 0, add_successes)

    def test_split_keeps_round_zeros_demonstrations(self):
        def ep(i, k, outcome):
            return {"episode_id": "e%02d" % i, "round": k,
                    "outcome": outcome, "role": ""}

        episodes = ([ep(i, 0, "success") for i in range(5)] +
                    [ep(i, 0, "failure") for i in range(5, 10)] +
                    [ep(10, 1, "success"), ep(11, 1, "failure"),
                     ep(12, 2, "success")])
        demos, unlabeled = self.split(episodes, 0)
        # Round 0 is run_demo's draw: the same rule and seed.
        self.assertEqual(demos, splits.pick_demos(
            ["e%02d" % i for i in range(5)], 2, 0))
        self.assertEqual(len(unlabeled), 8)
        for k in (1, 2):
            demos_k, unlabeled_k = self.split(episodes, k)
            self.assertEqual(demos_k, demos)
            self.assertEqual(unlabeled_k, {e["episode_id"] for e in episodes
                                           if e["round"] <= k} - demos)
        # The added successes of rounds 1..k join D_E, later ones do not.
        demos_1, unlabeled_1 = self.split(episodes, 1, add_successes=True)
        self.assertEqual(demos_1, demos | {"e10"})
        self.assertNotIn("e12", demos_1 | unlabeled_1)
        # A lab's labelled demonstrations are D_E, not a draw.
        episodes[7]["role"] = splits.DEMONSTRATION
        self.assertEqual(self.split(episodes, 2)[0], {"e07"})
        with self.assertRaises(PipelineError):
            self.split([ep(0, 0, "failure"), ep(1, 1, "success")], 1)

    def test_a_round_is_scored_over_its_own_second_half(self):
        snapshots = [2500, 5000, 7500, 10000]
        self.assertEqual(flywheel.scored_steps(snapshots, 0, 10000),
                         [5000, 7500, 10000])
        # A warm round k trains from round k-1's last step: its own half.
        self.assertEqual(flywheel.scored_steps([12500, 15000], 10000, 15000),
                         [12500, 15000])
        # Without snapshots: the final policy alone.
        self.assertEqual(flywheel.scored_steps([], 0, 10000), [10000])
        self.assertEqual(flywheel.snapshot_name("ORIL_P", 5000),
                         "ORIL_P_step_00005000")

    def test_two_phase_agents_are_scored_over_their_policy_updates(self):
        """schedule: two_phase (fresh rounds only): a reward agent's policy
        updates follow its reward_steps, and its second half is theirs."""
        settings = shipped_settings(
            agents="ORIL_P,BC_all", deploy_agent="ORIL_P", bags_dir=self.bags,
            warm_start=False, steps=200, schedule="two_phase",
            reward_steps=300)
        run = os.path.join(self.dir, "run")
        wheel = flywheel.Flywheel(settings, run, mock.Mock())
        for agent, steps in (("ORIL_P", range(100, 501, 100)),
                             ("BC_all", range(100, 201, 100))):
            for step in steps:
                snapshot = os.path.join(run, "round_1", "train", agent,
                                        "snapshots", "step_%08d" % step)
                os.makedirs(snapshot)
                open(os.path.join(snapshot, "dataset.yaml"), "w").close()
        self.assertEqual(wheel.policy_updates(1, "ORIL_P"), (300, 500))
        self.assertEqual(wheel.scored(1, "ORIL_P"), [400, 500])
        self.assertEqual(wheel.policy_updates(1, "BC_all"), (0, 200))
        self.assertEqual(wheel.scored(1, "BC_all"), [100, 200])
        # Scored once the final policy's and the snapshot's reports exist;
        # evaluated: the final policy and the one snapshot.
        self.assertIsNone(wheel.score(1, "ORIL_P"))
        for name, successes in (("ORIL_P", 3), ("ORIL_P_step_00000400", 1)):
            report = os.path.join(run, "round_1", "eval", name)
            os.makedirs(report)
            with open(os.path.join(report, "summary.json"), "w") as f:
                f.write('{"success_rate": %g, "successes": %d, '
                        '"episodes": 4}' % (successes / 4.0, successes))
        self.assertEqual(wheel.score(1, "ORIL_P"),
                         {"snapshots": 2, "success_rate": 0.5,
                          "successes": 4, "episodes": 8})
        with mock.patch.object(flywheel.demo_stages.Demo, "evaluate",
                               return_value="done") as evaluate:
            wheel.evaluate(1, "ORIL_P")
        self.assertEqual([c.args[0] for c in evaluate.call_args_list],
                         ["ORIL_P", "ORIL_P_step_00000400"])

    def test_wilson_interval(self):
        low, high = flywheel.wilson_interval(8, 20)
        self.assertAlmostEqual(low, 0.2188, places=3)
        self.assertAlmostEqual(high, 0.6134, places=3)
        self.assertEqual(flywheel.wilson_interval(0, 10)[0], 0.0)
        self.assertAlmostEqual(flywheel.wilson_interval(0, 10)[1], 0.2775,
                               places=3)
        self.assertEqual(flywheel.wilson_interval(10, 10)[1], 1.0)
        self.assertEqual(flywheel.wilson_interval(0, 0), (0.0, 1.0))

    def test_a_resumed_run_may_add_rounds_only(self):
        before = {"rounds": 1, "rollouts": 100, "jaco_args": "", "steps": 5}
        defaults = {"snapshot_every": 0}
        self.assertEqual(flywheel.changed_settings(
            before, dict(before, rounds=3, jaco_args="deadman:=joy"),
            defaults), [])
        self.assertEqual(flywheel.changed_settings(
            before, dict(before, rollouts=50, steps=6), defaults),
            ["rollouts: 100 -> 50", "steps: 5 -> 6"])
        # A setting the run's file does not know had its default then.
        self.assertEqual(flywheel.changed_settings(
            before, dict(before, snapshot_every=0), defaults), [])
        self.assertEqual(flywheel.changed_settings(
            before, dict(before, snapshot_every=500), defaults),
            ["snapshot_every: 0 -> 500"])

    def test_warm_copy_leaves_the_old_policy_behind(self):
        previous = os.path.join(self.dir, "round_0", "ORIL_P")
        for sub in ("checkpoint", "policy", "annotations", "snapshots"):
            os.makedirs(os.path.join(previous, sub))
            open(os.path.join(previous, sub, "x"), "w").close()
        for name in ("metrics.csv", "resolved_config.yaml",
                     "learner_defaults"):
            with open(os.path.join(previous, name), "w") as f:
                f.write(name)
        folder = os.path.join(self.dir, "round_1", "ORIL_P")
        flywheel.warm_copy(previous, folder)
        self.assertEqual(sorted(os.listdir(folder)), [
            "checkpoint", "learner_defaults", "metrics.csv",
            "resolved_config.yaml"])
        self.assertTrue(os.path.isfile(os.path.join(folder, "checkpoint",
                                                    "x")))

    def test_on_the_arm_rollout_jaco_records_with_the_operator(self):
        """robot: jaco: the rollouts run rollout_jaco.launch on the arm's
        own master (no private one, no timeout: the operator starts and
        judges each), with jaco_args; no simulated evaluation."""
        for i in range(3):
            self.episode("jaco_%d" % i, "teleop/joystick",
                         "success" if i == 0 else "failure")
        run = os.path.join(self.dir, "run")
        policy = os.path.join(run, "round_0", "train", "ORIL_P", "policy")
        os.makedirs(policy)
        open(os.path.join(policy, "dataset.yaml"), "w").close()
        settings = shipped_settings(
            agents="ORIL_P,BC_all", deploy_agent="ORIL_P", robot="jaco",
            rollouts=2, bags_dir=self.bags, rollout_base_seed=300000,
            task="reach", jaco_args="deadman:=joy driver:=j2n6s300_driver",
            episode_length=200, deterministic=True, topics="",
            side_camera=False, warm_start=True, steps=100, warm_steps=0,
            schedule="two_phase", threads=1)
        console = mock.Mock()
        # A warm round would keep the last round's two-phase annotation.
        with self.assertRaisesRegex(PipelineError, "'schedule'"):
            flywheel.Flywheel(settings, run, console)
        settings["schedule"] = "joint"
        wheel = flywheel.Flywheel(settings, run, console)
        launched = []

        def operator(command, log_path, **options):
            launched.append((command, options))
            for i in range(2):  # the operator's two rollouts
                self.episode("rollout_%d" % i, "policy/round_1", "success")
            return 0

        with mock.patch.object(flywheel.process, "run_logged", operator), \
                mock.patch.object(flywheel.demo_stages, "roslaunch") as sim:
            self.assertEqual(wheel.rollouts(1), "2 rollouts, 2 successful")
            self.assertTrue(wheel.rollouts(1).startswith("skipped"))
        sim.assert_not_called()
        self.assertEqual(len(launched), 1)
        command, options = launched[0]
        self.assertEqual(command[:3], ["roslaunch", "oril_bringup",
                                       "rollout_jaco.launch"])
        self.assertIn("policy:=" + policy, command)
        self.assertIn("dir:=" + self.bags, command)
        self.assertIn("source:=policy/round_1", command)
        self.assertIn("episodes:=2", command)
        self.assertEqual(command[-2:], ["deadman:=joy",
                                        "driver:=j2n6s300_driver"])
        self.assertNotIn("timeout", options)
        self.assertFalse(any(a.startswith("base_seed") for a in command))
        # A lab's folder is round 0 as it is; jaco never generates one.
        self.assertEqual(wheel.initial_data(), "3 episodes in " + self.bags)
        with self.assertRaises(PipelineError):
            flywheel.Flywheel(dict(settings, robot="ur5"), run, console)
        with self.assertRaises(PipelineError):
            flywheel.Flywheel(dict(settings, deploy_agent="FR"), run, console)


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "flywheel_module", FlywheelModule,
                   sys.argv)
