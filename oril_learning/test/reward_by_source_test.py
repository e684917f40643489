#!/usr/bin/env python3
"""reward_by_source groups a run's annotations by part of the data (or, in
older runs, label), source and outcome (the layout
TrainingRun::WriteAnnotations writes), and names a folder that has none."""

import os
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rostest

SCRIPT = os.path.join(rospkg.RosPack().get_path("oril_learning"), "scripts",
                      "reward_by_source")


def write_episode(folder, name, rewards):
    with open(os.path.join(folder, name + ".csv"), "w") as f:
        f.write("step,stamp_ns,reward\n")
        for t, r in enumerate(rewards):
            f.write("%d,%d,%g\n" % (t, t * 50000000, r))
        f.write("%d,%d,\n" % (len(rewards), len(rewards) * 50000000))


class RewardBySource(unittest.TestCase):
    def run_tool(self, run, *extra):
        return subprocess.run([sys.executable, SCRIPT, run] + list(extra),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True)

    def annotated_run(self, summary, rewards):
        """A run folder whose annotations/ hold `summary` (summary.csv's
        text) and each episode's rewards (name -> list)."""
        run = tempfile.mkdtemp(prefix="oril_reward_by_source_")
        folder = os.path.join(run, "annotations")
        os.makedirs(folder)
        with open(os.path.join(folder, "summary.csv"), "w") as f:
            f.write(summary)
        for name, episode in rewards.items():
            write_episode(folder, name, episode)
        return run

    def test_groups_by_label_source_and_outcome(self):
        run = self.annotated_run(
            "episode,label,source,outcome,length,mean_reward\n"
            "a,unlabeled,scripted/expert,1,5,0\n"
            "b,unlabeled,scripted/expert,1,5,0\n"
            "c,unlabeled,scripted/random,0,5,0\n",
            {"a": [0.0, 0.0, 1.0, 1.0], "b": [0.2, 0.2, 0.6, 0.6],
             "c": [0.5, 0.5, 0.5, 0.5]})
        out = self.run_tool(run, "--window", "2")
        self.assertEqual(out.returncode, 0, out.stderr)
        lines = out.stdout.splitlines()
        # Two expert successes: means 0.5 and 0.4; first 2 steps 0.0 and 0.2;
        # last 2 1.0 and 0.6.
        self.assertEqual(lines[1].split(), ["unlabeled", "scripted/expert",
                                            "success", "2", "0.45", "0.10",
                                            "0.80"])
        self.assertEqual(lines[2].split(), ["unlabeled", "scripted/random",
                                            "failure", "1", "0.50", "0.50",
                                            "0.50"])

    def test_groups_by_part_of_the_data_when_summary_names_it(self):
        run = self.annotated_run(
            "episode,label,source,outcome,length,mean_reward,part\n"
            "a,unlabeled,scripted/random,0,5,0,D_U^1\n"
            "b,unlabeled,scripted/random,0,5,0,D_U^2\n"
            "c,demonstration,scripted/expert,1,5,0,D_E\n",
            {"a": [0.1] * 4, "b": [0.7] * 4, "c": [0.9] * 4})
        out = self.run_tool(run, "--window", "2")
        self.assertEqual(out.returncode, 0, out.stderr)
        rows = [line.split()[:4] for line in out.stdout.splitlines()]
        self.assertEqual(rows[0][0], "part")
        self.assertEqual(rows[1:], [
            ["D_E", "scripted/expert", "success", "1"],
            ["D_U^1", "scripted/random", "failure", "1"],
            ["D_U^2", "scripted/random", "failure", "1"]])

    def test_a_run_without_annotations_is_named(self):
        run = tempfile.mkdtemp(prefix="oril_reward_by_source_")
        out = self.run_tool(run)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn(os.path.join(run, "annotations", "summary.csv"),
                      out.stderr)


if __name__ == "__main__":
    rostest.rosrun("oril_learning", "reward_by_source", RewardBySource,
                   sys.argv)
