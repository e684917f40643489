#!/usr/bin/env python3
"""run_study's record of finished runs: a fresh work folder takes a run in
the results folder's records as finished only when it was made with the
job's settings and today's learner defaults, never writes over an older
report, and keeps the records of runs it does not plan."""

import importlib.machinery
import importlib.util
import json
import os
import sys
import tempfile
import unittest

import rospkg
import rostest

SCRIPTS = os.path.join(rospkg.RosPack().get_path("oril_study"), "scripts")
sys.path.insert(0, SCRIPTS)
import study_report  # noqa: E402


def load_run_study():
    # A script without the .py suffix: loaded from its path.
    loader = importlib.machinery.SourceFileLoader(
        "run_study", os.path.join(SCRIPTS, "run_study"))
    spec = importlib.util.spec_from_loader("run_study", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


run_study = load_run_study()
CONFIG = {"tasks": ["box"], "eval_episodes": 2, "eval_base_seed": 100000,
          "episode_length": 50}


def job(key="box_state_d12_u228_ORIL_P_s0", steps=100):
    return {"key": key, "steps": steps, "agent_overrides": {},
            "reward_keys": ["tool_in_object"]}


def record(study, key="box_state_d12_u228_ORIL_P_s0", **changes):
    r = dict(job(key), experiment="table2", task="box", kind="state",
             agent="ORIL_P", seed=0, variant="original", demos=12,
             unlabeled=228, score=7.5, train_seconds=1.0,
             evaluations=[{"step": 100, "return_mean": 7.5}],
             learner_defaults=study.learner_defaults if study else None)
    r.update(changes)
    return r


class RunRecords(unittest.TestCase):
    def folders(self):
        root = tempfile.mkdtemp(prefix="oril_run_study_test_")
        return os.path.join(root, "work"), os.path.join(root, "results")

    def study(self, work, results):
        return run_study.Study(CONFIG, work, results, "test.yaml")

    def write_records(self, results, records):
        os.makedirs(results, exist_ok=True)
        study_report.write_records(
            os.path.join(results, study_report.RECORDS), records)

    def test_a_recorded_run_is_finished_in_a_fresh_work_folder(self):
        work, results = self.folders()
        probe = self.study(work, results)
        self.write_records(results, [record(probe)])
        study = self.study(work, results)
        self.assertEqual(study.finished(job())["score"], 7.5)
        self.assertIsNone(study.finished(job("box_state_d12_u228_BC_all_s0")))
        self.assertFalse(os.path.exists(os.path.join(work, "runs")))

    def test_a_record_of_other_defaults_or_settings_is_refused(self):
        work, results = self.folders()
        probe = self.study(work, results)
        self.write_records(results, [record(probe, learner_defaults="0" * 16)])
        with self.assertRaisesRegex(run_study.StudyError,
                                    "other learner defaults.*--results"):
            self.study(work, results).finished(job())
        self.write_records(results, [record(probe)])
        with self.assertRaisesRegex(run_study.StudyError,
                                    "steps 100, the config asks for 300"):
            self.study(work, results).finished(job(steps=300))

    def test_an_older_report_without_records_is_never_written_over(self):
        work, results = self.folders()
        os.makedirs(results)
        with open(os.path.join(results, "runs.csv"), "w") as f:
            f.write("experiment,task\ntable2,box\n")
        with self.assertRaisesRegex(run_study.StudyError,
                                    "holds 1 runs without their records"):
            self.study(work, results)

    def test_a_broken_records_line_names_the_file(self):
        work, results = self.folders()
        os.makedirs(results)
        with open(os.path.join(results, study_report.RECORDS), "w") as f:
            f.write("{not json\n")
        with self.assertRaisesRegex(run_study.StudyError,
                                    "runs.jsonl line 1: not a run record"):
            self.study(work, results)

    def test_records_of_runs_outside_the_plan_are_kept(self):
        folder = tempfile.mkdtemp(prefix="oril_run_study_records_")
        planned = record(None)
        other = record(None, key="lift_state_d12_u228_ORIL_P_s0", task="lift")
        study_report.write(folder, CONFIG, [planned], {}, {}, 1.0, 1, True,
                           other_records=[other])
        kept = study_report.read_records(folder)
        self.assertEqual(sorted(kept), sorted([other["key"], planned["key"]]))
        with open(os.path.join(folder, "runs.csv")) as f:
            self.assertNotIn("lift", f.read())


if __name__ == "__main__":
    rostest.rosrun("oril_study", "run_study", RunRecords, sys.argv)
