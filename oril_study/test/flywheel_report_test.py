#!/usr/bin/env python3
"""flywheel_report on synthetic flywheel.csv files: the table per round,
the paired change over seeds (worked out by hand) and the claims' verdicts,
and a clear error for a folder that is no flywheel run."""

import os
import shutil
import sys
import tempfile
import unittest

import rospkg
import rostest

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("oril_study"),
                                "src"))
from oril_study import flywheel_report  # noqa: E402

HEADER = ("round,agent,demos,unlabeled,added_source,added_episodes,"
          "added_successes,eval_episodes,successes,success_rate,ci95_low,"
          "ci95_high,return_mean,return_std\n")


class FlywheelReport(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="oril_flywheel_report_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_folder(self, name, rates):
        """A run folder whose flywheel.csv has `rates`: {(round, agent):
        success rate}, None = not evaluated."""
        folder = os.path.join(self.dir, name)
        os.makedirs(folder)
        with open(os.path.join(folder, "flywheel.csv"), "w") as f:
            f.write(HEADER)
            for (k, agent), rate in sorted(rates.items()):
                if rate is None:
                    f.write("%d,%s,12,228,initial,240,85,,,,,,,\n"
                            % (k, agent))
                else:
                    f.write("%d,%s,12,228,x,100,30,50,%d,%.3f,0,1,1,1\n"
                            % (k, agent, round(rate * 50), rate))
        return folder

    def test_a_gain_beyond_noise_and_a_control_that_does_not_gain(self):
        # ORIL_P: round 0 -> 2 gains 0.30, 0.20, 0.25 (mean 0.25, sd 0.05,
        # SE 0.05/sqrt(3), t = 8.66, df 2: p = 0.013). BC_all: -0.1, 0.1,
        # 0.0 (mean 0).
        folders = [self.run_folder("s%d" % i, {
            (0, "ORIL_P"): 0.2, (2, "ORIL_P"): 0.2 + gain,
            (0, "BC_all"): 0.3, (1, "BC_all"): None,
            (2, "BC_all"): 0.3 + other})
            for i, (gain, other) in enumerate(
                [(0.3, -0.1), (0.2, 0.1), (0.25, 0.0)])]
        text = flywheel_report.report(folders, title="lift")
        self.assertIn("# lift", text)
        self.assertIn("| round | ORIL_P | BC_all |", text)
        self.assertIn("| 0 | 20% +/- 0 (20, 20, 20) | 30% +/- 0 (30, 30, 30) "
                      "|", text)
        # Round 1 was not evaluated: no row.
        self.assertNotIn("| 1 |", text)
        self.assertIn("| 2 | 45% +/- 5 (50, 40, 45) | 30% +/- 10 "
                      "(20, 40, 30) |", text)
        test, diffs = flywheel_report.change(
            [flywheel_report.read_run(f) for f in folders], "ORIL_P", 2)
        self.assertAlmostEqual(test.estimate, 25.0)
        self.assertAlmostEqual(test.standard_error, 5 / 3 ** 0.5)
        self.assertAlmostEqual(test.t, 8.660, places=2)
        self.assertAlmostEqual(test.df, 2.0)
        self.assertAlmostEqual(test.p, 0.0131, places=3)
        self.assertIn("ORIL_P: +25 points (+30, +20, +25)", text)
        self.assertIn("beyond noise: **holds** (+25 points", text)
        self.assertIn("not better at round 2 than at round 0: **holds** "
                      "(+0 points", text)

    def test_a_gain_below_the_target_or_a_control_that_gains(self):
        folders = [self.run_folder("s%d" % i, {
            (0, "ORIL_P"): 0.2, (1, "ORIL_P"): 0.2 + gain,
            (0, "BC_all"): 0.1, (1, "BC_all"): 0.1 + gain})
            for i, gain in enumerate([0.10, 0.12, 0.08])]
        text = flywheel_report.report(folders)
        # Beyond noise, but 10 points are short of the 15 asked for.
        self.assertIn("beyond noise: **does not hold** (+10 points", text)
        self.assertIn("than at round 0: **does not hold** (+10 points", text)

    def test_the_snapshot_score_comes_before_the_final_policy(self):
        folder = os.path.join(self.dir, "scored")
        os.makedirs(folder)
        with open(os.path.join(folder, "flywheel.csv"), "w") as f:
            f.write(HEADER.rstrip() + ",score_snapshots,score_success_rate,"
                    "score_ci95_low,score_ci95_high\n"
                    "0,ORIL_P,12,228,initial,240,85,50,10,0.200,0,1,1,1,"
                    "3,0.300,0.2,0.4\n"
                    "1,ORIL_P,12,328,x,100,30,50,20,0.400,0,1,1,1,,,,\n")
        self.assertEqual(flywheel_report.read_run(folder),
                         {(0, "ORIL_P"): 0.3, (1, "ORIL_P"): 0.4})

    def test_one_seed_is_not_tested(self):
        folder = self.run_folder("s0", {(0, "ORIL_P"): 0.2,
                                        (3, "ORIL_P"): 0.6})
        self.assertIn("**not tested** (1 seed(s) with both rounds)",
                      flywheel_report.report([folder]))

    def test_a_folder_without_a_table_is_named(self):
        with self.assertRaisesRegex(ValueError, "nothing_here: no "
                                    "flywheel.csv"):
            flywheel_report.report([os.path.join(self.dir, "nothing_here")])


if __name__ == "__main__":
    rostest.rosrun("oril_study", "flywheel_report", FlywheelReport,
                   sys.argv)
