#!/usr/bin/env python3
"""study_report: cells are mean +/- std over seeds, each claim line says
holds / does not hold with the numbers, missing runs say so."""

import os
import sys
import tempfile
import unittest

import rospkg
import rostest

# The package's source folder (src/oril_study), also when unsourced.
sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("oril_study"),
                                "src"))
from oril_study import study_report  # noqa: E402

CONFIG = {
    "tasks": ["box", "slide"], "agents": ["BC_all", "BC_pos", "ORIL_P",
                                          "CRR_GT"],
    "steps": 100, "eval_episodes": 2, "eval_base_seed": 100000,
    "episode_length": 50, "table3_tasks": ["box"],
    "table3_agents": ["ORIL_P", "BC_all"], "figure1_task": "box",
    "figure1_agents": ["ORIL_P", "BC_all"], "ablation_task": "box",
    "ablation_agents": ["ORIL_P", "BC_pos"], "ablation_demos": [4, 12, "all"],
    "pixel_task": "box", "pixel_agents": ["ORIL_P"], "pixel_steps": 10,
}


def run(experiment, task, agent, seed, score, demos=12, unlabeled=100,
        variant="original", kind="state"):
    return {"experiment": experiment, "task": task, "agent": agent,
            "seed": seed, "score": score, "demos": demos,
            "unlabeled": unlabeled, "variant": variant, "kind": kind,
            "steps": 100, "train_seconds": 1.0,
            "evaluations": [{"step": 100, "return_mean": score}]}


class StudyReport(unittest.TestCase):
    def test_cell_is_mean_and_sample_std_over_seeds(self):
        self.assertEqual(study_report.cell([10.0, 20.0, 30.0]),
                         "20.0 +/- 10.0 (3)")
        self.assertEqual(study_report.cell([]), "-")

    def test_claims_on_a_table_worked_out_by_hand(self):
        # box: ORIL 10/20/30, BC_all 0/5/10, BC_pos 1/2/3, CRR_GT 30/40/50;
        # slide: ORIL 40/50/60, BC_all 20/30/40, BC_pos 10/10/10, CRR_GT
        # 50/60/70 (three seeds each).
        table = {("box", "ORIL_P"): (10, 20, 30),
                 ("box", "BC_all"): (0, 5, 10),
                 ("box", "BC_pos"): (1, 2, 3),
                 ("box", "CRR_GT"): (30, 40, 50),
                 ("slide", "ORIL_P"): (40, 50, 60),
                 ("slide", "BC_all"): (20, 30, 40),
                 ("slide", "BC_pos"): (10, 10, 10),
                 ("slide", "CRR_GT"): (50, 60, 70)}
        results = [run("table2", task, agent, seed, float(score))
                   for (task, agent), values in table.items()
                   for seed, score in enumerate(values)]
        lines = study_report.claims(CONFIG, results).splitlines()
        # Margins over the better BC (BC_all on both): 15 and 20, mean 17.5
        # with SE sqrt(325/12) = 5.2 and df 6.9: p = 0.012. No task alone is
        # beyond noise against both BCs (box vs BC_all: t 2.32, df 2.9).
        self.assertIn("holds: ORIL beats the better BC baseline on 2 of 2 "
                      "tasks, above both beyond noise on 0 (none); mean "
                      "margin +17.5 return (standard error 5.2, Welch t = "
                      "3.36, df 6.9, p = 0.012: beyond noise at 5%)",
                      lines[0])
        # ORIL - CRR_GT: -20 and -10, mean -15, SE sqrt(100/3), df 8:
        # beyond noise; against the 80% line 35 - 40 = -5: within noise.
        self.assertIn("does not hold: ORIL 35.0 vs CRR_GT 50.0 mean return "
                      "over 2 tasks (70% of CRR_GT", lines[1])
        self.assertIn("ORIL - CRR_GT -15.0 (standard error 5.8, Welch t = "
                      "-2.60, df 8.0, p = 0.032: beyond noise at 5%)",
                      lines[1])
        self.assertIn("against the 80% line -5.0 (standard error 5.2",
                      lines[1])
        self.assertTrue(lines[1].endswith("within noise)"), lines[1])
        for line in lines[2:]:
            self.assertIn("not measured yet", line)

    def test_a_difference_inside_the_seed_noise_says_so(self):
        results = [run("table2", "box", "ORIL_P", 0, 10.0),
                   run("table2", "box", "ORIL_P", 1, 30.0),
                   run("table2", "box", "BC_all", 0, 5.0),
                   run("table2", "box", "BC_all", 1, 25.0),
                   run("table2", "box", "BC_pos", 0, 1.0),
                   run("table2", "box", "BC_pos", 1, 3.0)]
        config = dict(CONFIG, tasks=["box"])
        line = study_report.claims(config, results).splitlines()[0]
        self.assertIn("holds (in direction only, not significant): ORIL "
                      "beats the better BC baseline on 1 of 1", line)
        self.assertIn("within noise", line)

    def test_robustness_and_data_claims(self):
        results = [run("table2", "box", "ORIL_P", 0, 30.0),
                   run("table2", "box", "BC_all", 0, 20.0),
                   run("table3", "box", "ORIL_P", 0, 28.0, unlabeled=200,
                       variant="amended"),
                   run("table3", "box", "BC_all", 0, 5.0, unlabeled=200,
                       variant="amended"),
                   run("figure1", "box", "ORIL_P", 0, 12.0, unlabeled=25),
                   run("ablation", "box", "ORIL_P", 0, 9.0, demos=4,
                       unlabeled=108),
                   run("ablation", "box", "BC_pos", 0, 11.0, demos=4,
                       unlabeled=108)]
        lines = study_report.claims(CONFIG, results).splitlines()
        # One seed a cell: a direction, and the test says it cannot tell.
        self.assertIn("holds (in direction only, not significant): adding "
                      "low-quality episodes changes ORIL by -2.0 and BC_all "
                      "by -15.0", lines[2])
        self.assertIn("holds (in direction only, not significant): ORIL "
                      "12.0 with 25 unlabeled episodes, 30.0 with 100",
                      lines[3])
        self.assertIn("not testable", lines[3])
        self.assertIn("does not hold: with 4 demonstrations ORIL 9.0 vs "
                      "BC_pos 11.0", lines[4])

    def test_targets_are_computed_from_the_runs(self):
        config = dict(CONFIG, tasks=["box", "insertion", "slide", "stack",
                                     "lift"], agents=["BC_all", "BC_pos",
                                                      "ORIL_P", "CRR_GT"])
        refs = {t: 100.0 for t in config["tasks"]}
        results = []
        for t in ("box", "insertion", "slide", "stack"):
            for agent, score in (("BC_all", 5.0), ("BC_pos", 20.0),
                                 ("ORIL_P", 30.0), ("CRR_GT", 40.0)):
                results.append(run("table2", t, agent, 0, score))
        for agent, success in (("ORIL_P", 0.7), ("BC_pos", 0.5)):
            r = run("table2", "lift", agent, 0, 50.0)
            r["success"] = success
            r["reward_auc"] = 0.9 if agent == "ORIL_P" else None
            results.append(r)
        text = study_report.targets(config, results, refs)
        # BC_all is at 5% of the expert on every block task.
        self.assertIn("- not met: every agent at >= 10%", text)
        self.assertIn("BC_all 0/4", text)
        self.assertIn("- met: CRR_GT above BC_all on >= 3 block tasks", text)
        self.assertIn("not met: lift, ORIL_P and BC_pos at >= 60% success "
                      "(ORIL_P 70%, BC_pos 50%)", text)
        self.assertIn("- met: ORIL_P's learned-reward AUC >= 0.85 on lift", text)
        # No runs yet: said so, not judged.
        self.assertIn("not measured yet",
                      study_report.targets(config, [], refs))

    def test_write_makes_every_file(self):
        folder = tempfile.mkdtemp(prefix="oril_study_report_")
        results = [run("table2", "box", "ORIL_P", 0, 30.0),
                   run("figure1", "box", "ORIL_P", 0, 12.0, unlabeled=25)]
        study_report.write(folder, CONFIG, results, {"box": 90.0},
                           {"box": {"episodes": 112, "successes": 30,
                                    "demos": 12}}, 5.0, 2, True)
        for name in ("README.md", "runs.csv", "figure1.png"):
            self.assertTrue(os.path.isfile(os.path.join(folder, name)), name)
        with open(os.path.join(folder, "README.md")) as f:
            text = f.read()
        self.assertIn("| ORIL_P | 30.0 +/- 0.0 (1) | - |", text)
        self.assertIn("| box | 112 | 30 (27%) | 12 |", text)

    def test_the_report_names_the_defaults_and_the_code_of_its_runs(self):
        results = [dict(run("table2", "box", "ORIL_P", seed, 30.0),
                        learner_defaults="abc", code=code)
                   for seed, code in ((0, "1234"), (1, "1234"), (2, None))]
        self.assertEqual(study_report.provenance(results),
                         "Runs by learner-defaults fingerprint: `abc` (3). "
                         "By commit: `1234` (2), `unknown` (1).\n")


if __name__ == "__main__":
    rostest.rosrun("oril_study", "study_report", StudyReport, sys.argv)
