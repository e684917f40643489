#!/usr/bin/env python3
"""study_stats: Student's t tail against closed forms, Welch's test and the
mean of per-task differences on small tables worked out by hand."""

import math
import os
import sys
import unittest

import rospkg
import rostest

# The package's source folder (src/oril_study), also when unsourced.
sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("oril_study"),
                                "src"))
from oril_study import study_stats  # noqa: E402


class StudyStats(unittest.TestCase):
    def test_tail_matches_the_closed_forms_of_one_two_and_four_df(self):
        for t in (0.0, 0.5, 1.0, 2.3, 3.67, 12.0):
            # df 1 is Cauchy; df 2 and 4 have closed forms too.
            self.assertAlmostEqual(study_stats.two_sided_p(t, 1),
                                   1 - 2 / math.pi * math.atan(t), places=12)
            self.assertAlmostEqual(study_stats.two_sided_p(t, 2),
                                   1 - t / math.sqrt(t * t + 2), places=12)
            u = 1 + t * t / 4
            cdf = 0.5 + 3 / 8 * t / math.sqrt(u) * (1 - t * t / (12 * u))
            self.assertAlmostEqual(study_stats.two_sided_p(t, 4),
                                   2 * (1 - cdf), places=12)

    def test_the_textbook_critical_values_give_five_percent(self):
        for t, df in ((12.7062, 1), (2.7764, 4), (2.2281, 10),
                      (1.9600, 1e7)):
            self.assertAlmostEqual(study_stats.two_sided_p(t, df), 0.05,
                                   places=4)

    def test_two_samples(self):
        # Means 2 and 5, variances 1 and 1, n = 3: SE = sqrt(2/3),
        # df = (2/3)^2 / (2 * (1/3)^2 / 2) = 4.
        test = study_stats.difference([1, 2, 3], [4, 5, 6])
        self.assertAlmostEqual(test.estimate, -3.0)
        self.assertAlmostEqual(test.standard_error, math.sqrt(2 / 3))
        self.assertAlmostEqual(test.df, 4.0)
        self.assertAlmostEqual(test.t, -3 / math.sqrt(2 / 3))
        self.assertAlmostEqual(test.p, 0.021312, places=5)
        self.assertTrue(study_stats.beyond_noise(test))

    def test_unequal_variances_take_fewer_degrees_of_freedom(self):
        # Variances 100 and 0: all the error is one group's, df = n - 1.
        test = study_stats.difference([40, 50, 60], [10, 10, 10])
        self.assertAlmostEqual(test.df, 2.0)
        self.assertAlmostEqual(test.p, 1 - test.t / math.sqrt(
            test.t ** 2 + 2))

    def test_mean_of_differences_has_the_standard_error_of_a_mean(self):
        # Two tasks, differences 15 and 20: mean 17.5. Variances 100, 25,
        # 100, 100 over n = 3 each: var = (1/4)(325/3), df = 6.898.
        test = study_stats.mean_of_differences(
            [([10, 20, 30], [0, 5, 10]), ([40, 50, 60], [20, 30, 40])])
        self.assertAlmostEqual(test.estimate, 17.5)
        self.assertAlmostEqual(test.standard_error, math.sqrt(325 / 12))
        self.assertAlmostEqual(test.df, 2 * 105625 / 30625)
        self.assertTrue(0.01 < test.p < 0.02)
        # The sum's error (what a test of the sum would use) is twice this:
        # a test of the mean against it would be two times too wide.
        self.assertAlmostEqual(
            study_stats.contrast([(1, [10, 20, 30]), (-1, [0, 5, 10]),
                                  (1, [40, 50, 60]), (-1, [20, 30, 40])])
            .standard_error, 2 * test.standard_error)

    def test_untestable_data_say_so(self):
        self.assertIsNone(study_stats.difference([1.0], [2.0, 3.0]))
        self.assertIsNone(study_stats.difference([0, 0, 0], [0, 0, 0]))
        self.assertFalse(study_stats.beyond_noise(None))
        self.assertIn("not testable", study_stats.describe(None))


if __name__ == "__main__":
    rostest.rosrun("oril_study", "study_stats", StudyStats, sys.argv)
