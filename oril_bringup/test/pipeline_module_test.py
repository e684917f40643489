#!/usr/bin/env python3
"""oril_bringup's Python package, which run_demo and run_study share: the
D_E count rule, the seeded draw of demonstrations, split.csv, the folders
of bag symlinks, and a command run into a log. Pure Python (temporary
folders only)."""

import contextlib
import io
import os
import shutil
import sys
import tempfile
import unittest
from unittest import mock

import rostest
import yaml
from oril_bringup import (PipelineError, demo_stages, learner_defaults, paths,
                          process, splits)


class PipelineModule(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="oril_pipeline_module_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_demo_count_rule(self):
        # README "Measured": 36 successes at 1/16 would be 2; at least 6.
        self.assertEqual(splits.demo_count(36, 0.0625, 6), 6)
        # The paper's size: 1/16 of about 2000 successes.
        self.assertEqual(splits.demo_count(2000, 0.0625, 6), 125)
        # round() halves to even: 12.5 -> 12.
        self.assertEqual(splits.demo_count(200, 0.0625, 6), 12)
        # Never more than the successes.
        self.assertEqual(splits.demo_count(3, 0.0625, 6), 3)
        # --demo-fraction 0 --min-demos N (the closed-loop test): N.
        self.assertEqual(splits.demo_count(20, 0.0, 4), 4)

    def test_rule_as_run_demo_prints_it(self):
        self.assertEqual(splits.rule(0.0625, 6),
                         "min(successes, max(6, round(0.0625 x successes)))")

    def test_demonstrations_drawn_with_the_seed(self):
        ids = ["ep_%03d" % i for i in range(40)]
        picked = splits.pick_demos(ids, 6, 0)
        # The draw of every dataset split so far: a change here re-splits
        # recorded datasets.
        self.assertEqual(sorted(picked), ["ep_002", "ep_016", "ep_024",
                                          "ep_026", "ep_031", "ep_032"])
        self.assertEqual(splits.pick_demos(ids[::-1], 6, 0), picked)
        self.assertNotEqual(splits.pick_demos(ids, 6, 1), picked)
        self.assertEqual(splits.pick_demos(ids, 40, 0), set(ids))

    def test_split_table_round_trip(self):
        rows = [["ep_000", "expert", "success", splits.DEMONSTRATION],
                ["ep_001", "random", "failure", splits.UNLABELED]]
        text = splits.table_text(rows)
        self.assertEqual(text, "episode_id,source,outcome,label\n"
                               "ep_000,expert,success,demonstration\n"
                               "ep_001,random,failure,unlabeled\n")
        with open(os.path.join(self.dir, splits.TABLE), "w") as f:
            f.write(text)
        self.assertEqual(splits.read_table(self.dir), [
            {"episode_id": "ep_000", "source": "expert",
             "outcome": "success", "label": "demonstration"},
            {"episode_id": "ep_001", "source": "random",
             "outcome": "failure", "label": "unlabeled"}])

    def bags(self, *names):
        folder = os.path.join(self.dir, "data", "bags")
        os.makedirs(folder, exist_ok=True)
        paths = []
        for name in names:
            paths.append(os.path.join(folder, name))
            open(paths[-1], "w").close()
        return paths

    def test_relative_links_made_again_in_place(self):
        a, b, c = self.bags("a.bag", "b.bag", "c.bag")
        split = os.path.join(self.dir, "split")
        splits.link_split(split, [a], [b, c], relative=True)
        self.assertEqual(os.readlink(os.path.join(split, "demos", "a.bag")),
                         os.path.join("..", "..", "data", "bags", "a.bag"))
        self.assertEqual(sorted(os.listdir(os.path.join(split, "unlabeled"))),
                         ["b.bag", "c.bag"])
        # Again with another split: the old links go, the learner's cache
        # stays.
        os.makedirs(os.path.join(split, "demos", ".oril_cache"))
        splits.remove_links(split)
        splits.link_split(split, [b], [a, c], relative=True)
        self.assertEqual(sorted(os.listdir(os.path.join(split, "demos"))),
                         [".oril_cache", "b.bag"])
        self.assertTrue(os.path.samefile(
            os.path.join(split, "unlabeled", "a.bag"), a))
        self.assertEqual(splits.learner_args(split), [
            "-d", os.path.join(split, "demos", "*.bag"),
            "-u", os.path.join(split, "unlabeled", "*.bag")])

    def test_absolute_links(self):
        a, b = self.bags("a.bag", "b.bag")
        split = os.path.join(self.dir, "splits", "variant")
        splits.link_split(split, [a], [b])
        self.assertEqual(os.readlink(os.path.join(split, "unlabeled",
                                                  "b.bag")), b)

    def test_run_logged_writes_or_appends_and_echoes(self):
        log = os.path.join(self.dir, "logs", "x.log")
        command = ["/bin/sh", "-c", "echo one; echo two"]
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            rc = process.run_logged(command, log,
                                    echo=lambda line: "two" in line)
        self.assertEqual(rc, 0)
        self.assertEqual(printed.getvalue(), "    two\n")
        self.assertEqual(process.run_logged(["/bin/sh", "-c", "exit 3"], log,
                                            append=True), 3)
        with open(log) as f:
            self.assertEqual(f.read(), "$ %s\none\ntwo\n$ /bin/sh -c exit 3\n"
                             % " ".join(command))

    def test_work_folder(self):
        with mock.patch.dict(os.environ, {"ORIL_X_DIR": "/x",
                                          "ROS_HOME": "/ros"}):
            self.assertEqual(paths.work_folder("ORIL_X_DIR", "x"), "/x")
            del os.environ["ORIL_X_DIR"]
            self.assertEqual(paths.work_folder("ORIL_X_DIR", "x"), "/ros/x")

    def test_learner_defaults_fingerprint_follows_values_not_comments(self):
        config = os.path.join(self.dir, "config")
        os.makedirs(config)
        defaults = os.path.join(config, "agent_defaults.yaml")

        def fingerprint(text):
            with open(defaults, "w") as f:
                f.write(text)
            with mock.patch.object(paths, "package_path",
                                   return_value=self.dir):
                return learner_defaults.fingerprint()

        five = fingerprint("crr:\n  n_step: 5  # five\n")
        self.assertEqual(fingerprint("# header\ncrr: {n_step: 5}\n"), five)
        self.assertNotEqual(fingerprint("crr: {n_step: 1}\n"), five)
        # A key added later at the value that changes nothing: folders
        # made before it still match; any other value does not.
        self.assertEqual(
            fingerprint("policy_average: 0.0\ncrr: {n_step: 5}\n"), five)
        self.assertNotEqual(
            fingerprint("policy_average: 0.999\ncrr: {n_step: 5}\n"), five)
        # Likewise a key of a section (reward.average, reward.pu_loss).
        self.assertEqual(fingerprint(
            "crr: {n_step: 5}\nreward: {average: 0.0, pu_loss: log}\n"),
            fingerprint("crr: {n_step: 5}\nreward: {}\n"))
        self.assertNotEqual(
            fingerprint("crr: {n_step: 5}\nreward: {pu_loss: sigmoid}\n"),
            fingerprint("crr: {n_step: 5}\nreward: {}\n"))
        # The seeds of the D_U halves and of the initial weights: -1 = seed.
        self.assertEqual(fingerprint("unlabeled_split_seed: -1\n"
                                     "init_seed: -1\ncrr: {n_step: 5}\n"),
                         five)
        self.assertNotEqual(
            fingerprint("init_seed: 0\ncrr: {n_step: 5}\n"), five)
        run = os.path.join(self.dir, "run")
        self.assertIsNone(learner_defaults.recorded(run))
        learner_defaults.record(run, five)
        self.assertEqual(learner_defaults.recorded(run), five)

    def demo(self, **changed):
        """A Demo of demo.yaml's settings with `changed` (no stage run)."""
        config = os.path.join(paths.package_path("oril_bringup"), "config",
                              "demo.yaml")
        options = mock.Mock(**{name: None for name in demo_stages.SETTINGS})
        settings = demo_stages.resolve_settings(demo_stages.SETTINGS,
                                                options, [config])
        settings.update(changed)
        return demo_stages.Demo(settings, self.dir, mock.Mock())

    def test_train_config_of_the_state_demo(self):
        demo = self.demo()
        config = yaml.safe_load(demo.train_config("ORIL_P"))
        self.assertEqual(config["agent"]["intra_op_threads"], 1)
        self.assertNotIn("crr", config["agent"])
        self.assertEqual(config["agent"]["reward"]["observation_keys"],
                         ["tool_in_object", "object_in_goal"])
        self.assertEqual(config["training"]["steps"], demo.s["steps"])
        self.assertEqual(demo.steps_note("ORIL_P"), str(demo.s["steps"]))
        self.assertNotIn("policy_average", config["agent"])
        self.assertNotIn("input_augmentation", config["agent"])
        self.assertNotIn("pu_loss", config["agent"]["reward"])

    def test_policy_average_and_input_shift_reach_every_agent(self):
        demo = self.demo(policy_average=0.999, input_shift=4)
        for agent in ("ORIL_P", "BC_pos"):
            config = yaml.safe_load(demo.train_config(agent))
            self.assertEqual(config["agent"]["policy_average"], 0.999, agent)
            self.assertEqual(config["agent"]["input_augmentation"],
                             {"enabled": True, "image_shift": 4}, agent)

    def test_pu_loss_reaches_the_reward_mapping(self):
        demo = self.demo(pu_loss="bounded_negative", reward_keys="image")
        config = yaml.safe_load(demo.train_config("ORIL_P"))
        self.assertEqual(config["agent"]["reward"],
                         {"observation_keys": ["image"],
                          "pu_loss": "bounded_negative"})

    def test_two_phase_agents_get_their_reward_steps_on_top(self):
        demo = self.demo(schedule="two_phase", reward_steps=30, steps=20,
                         threads=0, reward_keys="image")
        oril = yaml.safe_load(demo.train_config("ORIL_P"))
        self.assertEqual(oril["agent"]["crr"],
                         {"schedule": "two_phase", "reward_steps": 30})
        self.assertEqual(oril["training"]["steps"], 50)
        self.assertEqual(oril["agent"]["intra_op_threads"], 0)
        self.assertEqual(oril["agent"]["reward"]["observation_keys"],
                         ["image"])
        self.assertEqual(demo.steps_note("ORIL_P"), "30 + 20")
        # Every policy gets `steps` updates; agents without a reward model
        # have no reward phase.
        for agent in ("BC_pos", "BC_all", "CRR_GT", "FR"):
            config = yaml.safe_load(demo.train_config(agent))
            self.assertEqual(config["training"]["steps"], 20, agent)
            self.assertNotIn("crr", config["agent"], agent)
        self.assertFalse(demo.trained("ORIL_P"))

    def trained_folder(self, demo, agent, step, exported=False):
        """A train folder of `agent` whose checkpoint is at `step`, made
        under this code's learner defaults (policy exported if asked)."""
        checkpoint = os.path.join(demo.train_dir(agent), "checkpoint")
        os.makedirs(checkpoint)
        with open(os.path.join(checkpoint, "checkpoint.json"), "w") as f:
            f.write('{"step": %d}' % step)
        if exported:
            policy = os.path.join(demo.train_dir(agent), "policy")
            os.makedirs(policy)
            open(os.path.join(policy, "dataset.yaml"), "w").close()
        learner_defaults.record(demo.train_dir(agent),
                                demo.defaults_fingerprint())

    def test_a_longer_run_in_the_folder_is_refused(self):
        # E.g. a camera demo folder of 5000 updates, now configured for
        # 3000: the learner would export the longer run again.
        demo = self.demo(steps=20)
        self.trained_folder(demo, "BC_pos", 50)
        self.assertEqual(demo.checkpoint_step("BC_pos"), 50)
        with self.assertRaisesRegex(PipelineError,
                                    "50 steps, more than the 20.*--fresh"):
            demo.train("BC_pos")

    def test_a_finished_run_of_other_agent_settings_is_refused(self):
        # E.g. --policy-average 0.999 on a folder trained without it: its
        # old policy would be evaluated under the new setting.
        demo = self.demo(steps=20)
        self.trained_folder(demo, "BC_pos", 20, exported=True)
        os.makedirs(demo.path("config"))
        with open(demo.path("config", "train_BC_pos.yaml"), "w") as f:
            # Written from another checkout: other paths, same settings.
            f.write(demo.train_config("BC_pos").replace(self.dir, "/moved"))
        self.assertTrue(demo.train("BC_pos").startswith("skipped"))
        faster = demo_stages.Demo(dict(demo.s, threads=2), self.dir,
                                  mock.Mock())
        self.assertTrue(faster.train("BC_pos").startswith("skipped"))
        averaged = demo_stages.Demo(dict(demo.s, policy_average=0.999),
                                    self.dir, mock.Mock())
        with self.assertRaisesRegex(PipelineError,
                                    "other agent settings.*--fresh"):
            averaged.train("BC_pos")

    def test_bad_schedule_or_threads_named(self):
        with self.assertRaisesRegex(PipelineError, "'schedule'.*'twophase'"):
            self.demo(schedule="twophase")
        with self.assertRaisesRegex(PipelineError, "'threads'"):
            self.demo(threads=-1)
        with self.assertRaisesRegex(PipelineError, "'policy_average'"):
            self.demo(policy_average=1.0)
        with self.assertRaisesRegex(PipelineError, "'input_shift'"):
            self.demo(input_shift=-2)
        with self.assertRaisesRegex(PipelineError, "'pu_loss'"):
            self.demo(pu_loss="hinge")

    def test_strip_colour(self):
        self.assertEqual(process.strip_colour("\x1b[31mERROR\x1b[0m x"),
                         "ERROR x")


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "pipeline_module", PipelineModule,
                   sys.argv)
