#!/usr/bin/env python3
"""A two-round flywheel on a tiny reach dataset, through ROS and LibTorch
(scripts/flywheel: run_demo's generate, rollout_sim.launch with the
recorder, train, evaluate.launch). Checks the rounds' data, not the gain:

- one folder of bags: the initial episodes, then each round's rollouts with
  source policy/round_<k>, on their own seeds, none twice;
- each round's split: round 0's demonstrations, every other episode of
  rounds 0..k unlabeled;
- every episode converts to its length in steps;
- warm start: round k trains on from round k-1's checkpoint;
- resumption: a second run for more rounds skips the finished ones, a run
  interrupted inside its rollouts resumes them without recording a seed
  twice, and a rerun with another setting is refused;
- the table: a row per round and agent with its evaluation, round 0 scored
  over its second half's snapshots."""

import csv
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg
import rostest
import yaml
from oril_bringup import flywheel, splits

EPISODES = 6
LENGTH = 60
ROLLOUTS = 3
STEPS = 100
WARM_STEPS = 50
AGENTS = ["ORIL_P", "BC_all"]
SCRIPT = os.path.join(rospkg.RosPack().get_path("oril_bringup"), "scripts",
                      "flywheel")


def command(run_dir, rounds, *more):
    return ["/usr/bin/python3", SCRIPT, "--run-dir", run_dir,
            "--task", "reach", "--episodes", str(EPISODES),
            "--episode-length", str(LENGTH), "--min-demos", "2",
            "--steps", str(STEPS), "--checkpoint-every", "50",
            "--snapshot-every", "50",
            "--warm-start", "true", "--warm-steps", str(WARM_STEPS),
            "--eval-episodes", "1", "--reference", "",
            "--agents", ",".join(AGENTS), "--rollouts", str(ROLLOUTS),
            "--rounds", str(rounds)] + list(more)


def run(run_dir, rounds, *more):
    return subprocess.run(command(run_dir, rounds, *more),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=240)


def interrupted_in_round_2(run_dir):
    """Starts the two-round run and stops it (Ctrl-C, its whole process
    group) once the recorder writes round 2's first rollout (seeds
    320000..); returns its output. Where in the round the stop lands
    depends on the machine's speed; what the test checks does not."""
    process = subprocess.Popen(command(run_dir, 2), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True,
                               start_new_session=True)
    deadline = time.time() + 200
    pattern = os.path.join(run_dir, "data", "bags", "*_s32000*")
    while time.time() < deadline and process.poll() is None:
        if glob.glob(pattern):
            os.killpg(process.pid, signal.SIGINT)
            break
        time.sleep(0.05)
    output, _ = process.communicate(timeout=60)
    return output


def progress(output):
    """The flywheel's own lines of a run's output (not the learner's)."""
    return "\n".join(line for line in output.splitlines()
                     if line.startswith("[flywheel]") or
                     line.startswith("flywheel:") or line.startswith("|"))


class Flywheel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.run_dir = tempfile.mkdtemp(prefix="oril_flywheel_test_")
        cls.first = run(cls.run_dir, 1)
        print(progress(cls.first.stdout))
        cls.round_1_checkpoint = cls.mtime("round_1", "train", "ORIL_P",
                                           "checkpoint", "checkpoint.json")
        cls.interrupted = interrupted_in_round_2(cls.run_dir)
        print(progress(cls.interrupted))
        cls.resumed = run(cls.run_dir, 2)
        print(progress(cls.resumed.stdout))
        cls.refused = run(cls.run_dir, 2, "--rollouts", str(ROLLOUTS + 1))

    @classmethod
    def tearDownClass(cls):
        if cls.first.returncode == 0 and cls.resumed.returncode == 0:
            shutil.rmtree(cls.run_dir, ignore_errors=True)

    @classmethod
    def mtime(cls, *parts):
        path = os.path.join(cls.run_dir, *parts)
        return os.path.getmtime(path) if os.path.exists(path) else None

    def path(self, *parts):
        return os.path.join(self.run_dir, *parts)

    def episodes(self):
        return flywheel.read_episodes(self.path("data", "bags"))

    def test_1_runs_succeed(self):
        self.assertEqual(self.first.returncode, 0, self.first.stdout[-3000:])
        self.assertEqual(self.resumed.returncode, 0,
                         self.resumed.stdout[-3000:])

    def test_2_one_folder_of_bags_grown_by_each_round(self):
        episodes = self.episodes()
        by_round = {}
        for e in episodes:
            by_round.setdefault(e["round"], []).append(e)
        self.assertEqual(sorted(by_round), [0, 1, 2])
        self.assertEqual(len(by_round[0]), EPISODES)
        for k in (1, 2):
            mine = by_round[k]
            self.assertEqual(len(mine), ROLLOUTS, [e["episode_id"]
                                                   for e in mine])
            self.assertTrue(all(e["source"] == "policy/round_%d" % k
                                for e in mine))
            self.assertTrue(all(e["outcome"] in ("success", "failure")
                                for e in mine))
            seeds = [flywheel.seed_of(e["episode_id"]) for e in mine]
            # Round k's own seeds; the interrupted round none twice.
            base = 300000 + flywheel.SEED_STRIDE * k
            self.assertEqual(len(set(seeds)), ROLLOUTS, seeds)
            self.assertTrue(all(base <= s < base + 2 * ROLLOUTS
                                for s in seeds), seeds)

    def test_3_splits_keep_round_zeros_demonstrations(self):
        episodes = self.episodes()
        tables = [splits.read_table(self.path("round_%d" % k, "split"))
                  for k in range(3)]
        demos = {r["episode_id"] for r in tables[0]
                 if r["label"] == splits.DEMONSTRATION}
        self.assertEqual(len(demos), 2)
        for k, table in enumerate(tables):
            labels = {r["episode_id"]: r["label"] for r in table}
            self.assertEqual(set(labels), {e["episode_id"] for e in episodes
                                           if e["round"] <= k}, k)
            self.assertEqual({i for i, label in labels.items()
                              if label == splits.DEMONSTRATION}, demos, k)
            links = os.listdir(self.path("round_%d" % k, "split",
                                         "unlabeled"))
            self.assertEqual(len([n for n in links if n.endswith(".bag")]),
                             len(labels) - len(demos), k)

    def test_4_warm_start_continues_each_agents_training(self):
        for k in range(3):
            for agent in AGENTS:
                folder = self.path("round_%d" % k, "train", agent)
                with open(os.path.join(folder, "checkpoint",
                                       "checkpoint.json")) as f:
                    self.assertEqual(json.load(f)["step"],
                                     STEPS + k * WARM_STEPS, (k, agent))
                self.assertTrue(os.path.isfile(os.path.join(
                    folder, "policy", "dataset.yaml")))
                with open(os.path.join(folder, "metrics.csv")) as f:
                    steps = [int(r["step"]) for r in csv.DictReader(f)]
                # Round k's metrics go on from round 0's first updates.
                self.assertLess(min(steps), STEPS, (k, agent))
                self.assertEqual(max(steps), STEPS + k * WARM_STEPS)

    def test_4b_every_episode_converts_to_its_length(self):
        # A launch's last rollout is followed by the policy node's
        # watchdog zeros, stamped like its last step; they are no steps.
        with open(self.path("round_2", "train", "ORIL_P",
                            "dataset_report.yaml")) as f:
            report = yaml.safe_load(f)
        lengths = {e["id"]: e["length"] for e in report["episodes"]}
        self.assertEqual(len(lengths), EPISODES + 2 * ROLLOUTS)
        self.assertEqual({i: n for i, n in lengths.items() if n != LENGTH},
                         {})

    def test_5_a_rerun_resumes(self):
        out = self.resumed.stdout
        self.assertIn("round 0: initial data", out)
        self.assertIn("skipped: %d episodes of the initial dataset"
                      % EPISODES, out)
        self.assertIn("skipped: %d rollouts of policy/round_1" % ROLLOUTS,
                      out)
        # Round 1's training was not done again.
        self.assertEqual(self.mtime("round_1", "train", "ORIL_P",
                                    "checkpoint", "checkpoint.json"),
                         self.round_1_checkpoint)
        # The interrupted round went on after the seeds it had recorded
        # (or had recorded them all before the stop).
        self.assertIn("rollouts of round 2", self.interrupted)
        self.assertIn("interrupted; run again to resume", self.interrupted)
        resumed_from = re.search(r"rollouts of round 2: (\d+) episodes .* "
                                 r"seeds (\d+)\.\.", out)
        if resumed_from:
            first = int(resumed_from.group(2))
            seeds = sorted(flywheel.seed_of(e["episode_id"]) for e in
                           self.episodes() if e["round"] == 2)
            before = [s for s in seeds if s < first]
            self.assertEqual(len(before) + int(resumed_from.group(1)),
                             ROLLOUTS, seeds)
        else:
            self.assertIn("skipped: %d rollouts of policy/round_2"
                          % ROLLOUTS, out)

    def test_6_another_setting_is_refused(self):
        self.assertEqual(self.refused.returncode, 1, self.refused.stdout)
        self.assertIn("rollouts: 3 -> 4", self.refused.stdout)
        self.assertIn("flywheel_settings.yaml", self.refused.stdout)

    def test_7_the_table(self):
        with open(self.path("flywheel.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["round"], r["agent"]) for r in rows],
                         [(str(k), a) for k in range(3) for a in AGENTS])
        for row in rows:
            self.assertEqual(row["eval_episodes"], "1")
            self.assertLessEqual(float(row["ci95_low"]),
                                 float(row["success_rate"]))
            self.assertLessEqual(float(row["success_rate"]),
                                 float(row["ci95_high"]))
        # Round 0 is scored over its snapshots at 50 and 100 updates; the
        # warm rounds' second halves hold their final policies alone.
        self.assertEqual([r["score_snapshots"] for r in rows],
                         ["2", "2", "", "", "", ""])
        for agent in AGENTS:
            self.assertTrue(os.path.isfile(self.path(
                "round_0", "eval", "%s_step_00000050" % agent,
                "summary.json")))
        self.assertEqual([r["added_episodes"] for r in rows[::2]],
                         [str(EPISODES), str(ROLLOUTS), str(ROLLOUTS)])
        with open(self.path("flywheel.md")) as f:
            text = f.read()
        self.assertIn("policy/round_2", text)
        self.assertIn("ORIL_P: success [95% interval]", text)


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "flywheel", Flywheel, sys.argv)
