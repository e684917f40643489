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

PACKAGE = rospkg.RosPack().get_path("oril_study")
SCRIPTS = os.path.join(PACKAGE, "scripts")
# The package's source folder (src/oril_study), also when unsourced.
sys.path.insert(0, os.path.join(PACKAGE, "src"))
from oril_study import study_report  # noqa: E402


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
          "episode_length": 50, "network": "cpu", "eval_sampled": True}
KEY = "box_state_d2_u3_ORIL_P_s0"


class RunRecords(unittest.TestCase):
    def setUp(self):
        root = tempfile.mkdtemp(prefix="oril_run_study_test_")
        self.work = os.path.join(root, "work")
        self.results = os.path.join(root, "results")
        # A dataset folder as run_study's generate leaves it, and a split of
        # its bags.
        self.dataset = os.path.join(self.work, "datasets", "box_state")
        os.makedirs(os.path.join(self.dataset, "data", "bags"))
        self.mark_dataset(base_seed=0)
        self.split = os.path.join(self.work, "splits", "box")
        os.makedirs(self.split)
        self.write_split("20261222T065432")

    def write_split(self, run):
        """split.json of episodes recorded by run `run` (their ids hold it:
        <task>_<run>_<index>_s<seed>)."""
        bag = lambda i: os.path.join(self.dataset, "data", "bags",
                                     "box_%s_%05d_s%d.bag" % (run, i, i))
        with open(os.path.join(self.split, "split.json"), "w") as f:
            json.dump({"demos": [bag(0), bag(1)],
                       "unlabeled": [bag(2), bag(3), bag(4)]}, f)

    def mark_dataset(self, **settings):
        with open(os.path.join(self.dataset, "generated.json"), "w") as f:
            json.dump({"settings": dict({"task": "box", "episodes": 5},
                                        **settings)}, f)

    def job(self, key=KEY, steps=100, agent="ORIL_P"):
        return {"key": key, "experiment": "table2", "task": "box",
                "kind": "state", "agent": agent, "seed": 0,
                "variant": "original", "split": self.split, "demos": 2,
                "unlabeled": 3, "steps": steps, "snapshot_every": 50,
                "agent_overrides": {}, "reward_keys": ["tool_in_object"]}

    def study(self, config=CONFIG):
        return run_study.Study(config, self.work, self.results, "test.yaml")

    def record(self, study, job, **changes):
        r = dict(job, score=7.5, train_seconds=1.0,
                 evaluations=[{"step": 100, "return_mean": 7.5}],
                 learner_defaults=study.learner_defaults,
                 settings=study.run_settings(job))
        del r["split"], r["snapshot_every"]
        r.update(changes)
        return r

    def write_records(self, records):
        os.makedirs(self.results, exist_ok=True)
        study_report.write_records(
            os.path.join(self.results, study_report.RECORDS), records)

    def test_a_recorded_run_is_finished_in_a_fresh_work_folder(self):
        probe = self.study()
        self.write_records([self.record(probe, self.job())])
        study = self.study()
        self.assertEqual(study.finished(self.job())["score"], 7.5)
        self.assertIsNone(study.finished(self.job("box_BC_all_s0",
                                                  agent="BC_all")))
        self.assertFalse(os.path.exists(os.path.join(self.work, "runs")))

    def test_a_record_holds_on_a_dataset_recorded_again(self):
        # Another machine records the same episodes at another time: the
        # record still counts. Other episodes in the split do not.
        probe = self.study()
        self.write_records([self.record(probe, self.job())])
        self.write_split("20270101T000000")
        self.assertEqual(self.study().finished(self.job())["score"], 7.5)
        with open(os.path.join(self.split, "split.json")) as f:
            listing = json.load(f)
        listing["demos"][0] = listing["demos"][0].replace("00000_s0",
                                                          "00009_s9")
        with open(os.path.join(self.split, "split.json"), "w") as f:
            json.dump(listing, f)
        with self.assertRaisesRegex(run_study.StudyError, "other split"):
            self.study().finished(self.job())

    def test_a_split_of_two_datasets_lists_them_by_content(self):
        # Table 3's splits add a low-quality dataset's bags; the record must
        # not depend on where either folder sits.
        for name, kind in (("a_lowq", "zzz"), ("z_state", "aaa")):
            folder = os.path.join(self.work, "datasets", name)
            os.makedirs(os.path.join(folder, "data", "bags"))
            with open(os.path.join(folder, "generated.json"), "w") as f:
                json.dump({"settings": {"task": "box", "kind": kind}}, f)
        bag = lambda name, i: os.path.join(self.work, "datasets", name, "data",
                                           "bags", "box_r_%05d_s%d.bag" % (i, i))
        with open(os.path.join(self.split, "split.json"), "w") as f:
            json.dump({"demos": [bag("z_state", 0)],
                       "unlabeled": [bag("z_state", 1), bag("a_lowq", 2)]}, f)
        kinds = [d["kind"] for d in self.study().run_settings(self.job())[
            "datasets"]]
        self.assertEqual(kinds, ["aaa", "zzz"])

    def test_a_dataset_without_recorded_settings_is_named(self):
        with open(os.path.join(self.dataset, "generated.json"), "w") as f:
            json.dump({"seconds": 1.0}, f)  # an older run_study's marker
        with self.assertRaisesRegex(run_study.StudyError,
                                    "box_state has no recorded settings"):
            self.study().run_settings(self.job())
        with open(os.path.join(self.dataset, "generated.json"), "w") as f:
            f.write('{"settings": ')  # cut short
        with self.assertRaisesRegex(run_study.StudyError,
                                    "generated.json cannot be read"):
            self.study().run_settings(self.job())

    def test_a_work_folder_result_comes_before_a_record(self):
        probe = self.study()
        self.write_records([self.record(probe, self.job())])
        run = os.path.join(self.work, "runs", KEY)
        os.makedirs(run)
        with open(os.path.join(run, "result.json"), "w") as f:
            json.dump(self.record(probe, self.job(), score=9.0), f)
        self.assertEqual(self.study().finished(self.job())["score"], 9.0)

    def test_a_record_of_other_defaults_or_settings_is_refused(self):
        probe = self.study()
        refused = [
            (self.record(probe, self.job(), learner_defaults="0" * 16),
             "other learner defaults.*--results"),
            (self.record(probe, self.job(steps=300)),
             "steps 300, the config asks for 100"),
            (self.record(probe, self.job(), reward_keys=[]),
             "reward_keys \\[\\], the config asks for"),
            (self.record(probe, self.job(), settings=None),
             "other every setting \\(none recorded\\)"),
            # The simulator's settings file changed since.
            (self.record(probe, self.job(), settings=dict(
                probe.run_settings(self.job()), files=dict(
                    probe.run_settings(self.job())["files"],
                    **{"sim.yaml": "0" * 16}))),
             "other files than"),
        ]
        for record, message in refused:
            self.write_records([record])
            with self.assertRaisesRegex(run_study.StudyError, message):
                self.study().finished(self.job())
        # The same record, but the study now evaluates on other seeds, or
        # its dataset was recorded with other settings.
        self.write_records([self.record(probe, self.job())])
        with self.assertRaisesRegex(run_study.StudyError,
                                    "other evaluation than"):
            self.study(dict(CONFIG, eval_base_seed=5)).finished(self.job())
        self.mark_dataset(base_seed=7)
        with self.assertRaisesRegex(run_study.StudyError, "other datasets"):
            self.study().finished(self.job())

    def test_an_older_report_without_records_is_never_written_over(self):
        os.makedirs(self.results)
        with open(os.path.join(self.results, "runs.csv"), "w") as f:
            f.write("experiment,task\ntable2,box\n")
        with self.assertRaisesRegex(run_study.StudyError,
                                    "holds 1 runs, its records"):
            self.study()

    def test_a_broken_records_line_names_the_file(self):
        os.makedirs(self.results)
        with open(os.path.join(self.results, study_report.RECORDS), "w") as f:
            f.write("{not json\n")
        with self.assertRaisesRegex(run_study.StudyError,
                                    "runs.jsonl line 1: not a run record"):
            self.study()

    def test_records_of_runs_outside_the_plan_are_kept(self):
        probe = self.study()
        planned = self.record(probe, self.job())
        other = self.record(probe, self.job(), key="lift_ORIL_P_s0",
                            task="lift")
        self.write_records([planned, other])
        study = self.study()
        study.planned = {KEY}
        study.report([planned], {})
        with open(os.path.join(self.results, study_report.RECORDS)) as f:
            keys = [json.loads(line)["key"] for line in f]
        self.assertEqual(sorted(keys), sorted([KEY, "lift_ORIL_P_s0"]))
        with open(os.path.join(self.results, "runs.csv")) as f:
            self.assertNotIn("lift", f.read())
        # The next study finds the kept record beside the planned one.
        self.assertEqual(len(self.study().records), 2)


if __name__ == "__main__":
    rostest.rosrun("oril_study", "run_study", RunRecords, sys.argv)
