"""Which runs are finished: the settings a run's record must match (none
of them a path, so that a record made on another machine counts), checked
against the run's result.json in the work folder or its record in the
results folder's runs.jsonl."""

import hashlib
import json
import os

from oril_study import study_report
from oril_study.console import StudyError
from oril_study.datasets import read_marker


class FinishedRuns:
    """Part of Study (study.py): reads its config `c`, `work`, `results`,
    `records`, `bringup`, `study_pkg` and `learner_defaults`; uses Runs'
    dataset_config and run."""

    def run_settings(self, job):
        """Everything a finished run's record must match to count as the
        job's, none of it a path: the learner's config and budget, the
        evaluation, the split's episodes (by index and seed) and the
        settings their datasets were recorded with."""
        with open(os.path.join(job["split"], "split.json")) as f:
            listing = json.load(f)
        names = {label: sorted(episode_name(b) for b in listing[label])
                 for label in ("demos", "unlabeled")}
        datasets = []
        for folder in set(
                # <dataset>/data/bags/<episode>.bag
                os.path.dirname(os.path.dirname(os.path.dirname(
                    os.path.realpath(b))))
                for b in listing["demos"] + listing["unlabeled"]):
            made = read_marker(os.path.join(folder, "generated.json"))
            if made is None:
                raise StudyError(
                    "split %s: the dataset %s has no recorded settings (an "
                    "older run_study's marker generated.json): record it "
                    "again (remove the folder) or use another --work-dir" % (
                        job["split"], folder))
            datasets.append(made)
        # By content, not by folder: another machine may place or symlink
        # the datasets elsewhere.
        datasets.sort(key=lambda d: json.dumps(d, sort_keys=True))
        config = os.path.join(self.bringup, "config")
        files = {name: os.path.join(config, name) for name in (
            self.dataset_config(job), "sim.yaml", "deploy.yaml")}
        for made in datasets:
            # The runner config the episodes were recorded with ("" =
            # demo.launch's default).
            name = made.get("runner_config") or "sim_runner.yaml"
            files[name] = os.path.join(
                config if name == "sim_runner.yaml" else
                os.path.join(self.study_pkg, "config"), name)
        return {
            "agent": self.agent_config(job),
            "training": {"steps": job["steps"],
                         "snapshot_every": job["snapshot_every"],
                         "dataset_config": self.dataset_config(job)},
            "evaluation": {"task": job["task"],
                           "episodes": self.c["eval_episodes"],
                           "base_seed": self.c["eval_base_seed"],
                           "episode_length": self.c["episode_length"],
                           "sampled": bool(self.c.get("eval_sampled"))},
            "split": hashlib.sha256(json.dumps(
                names, sort_keys=True).encode()).hexdigest()[:16],
            "datasets": datasets,
            # The settings files' contents: the dataset's observation
            # layout, the simulator, the deployed safety filter, the mix of
            # sources.
            "files": {name: file_digest(path)
                      for name, path in sorted(files.items())}}

    def check_finished(self, job, result, where, option):
        """Raises unless `result` (a finished run's record, found in
        `where`) was made with the job's settings and today's learner
        defaults; `option` names what to change."""
        # Run keys carry neither the budget nor the overrides: never pass
        # off a run of other settings as this one. (Records of an older
        # run_study have no overrides.)
        for key, default in (("steps", None), ("agent_overrides", {}),
                             ("reward_keys", [])):
            if result.get(key, default) != job[key]:
                raise StudyError(
                    "run %s in %s was trained with %s %s, the config asks "
                    "for %s; use another %s" % (
                        job["key"], where, key,
                        json.dumps(result.get(key, default)),
                        json.dumps(job[key]), option))
        # Nor a run of other learner defaults (records of an older
        # run_study have none: their defaults are unknown).
        if result.get("learner_defaults") != self.learner_defaults:
            raise StudyError(
                "run %s in %s was trained with other learner defaults than "
                "oril_learning's config/agent_defaults.yaml holds now "
                "(fingerprint %s, now %s); use another %s" % (
                    job["key"], where, result.get("learner_defaults"),
                    self.learner_defaults, option))
        # Nor one of another evaluation, split or dataset (records of a
        # run_study before 2026-12-22 have no settings).
        recorded, settings = result.get("settings"), self.run_settings(job)
        if recorded != settings:
            differing = (sorted(k for k in settings
                                if recorded.get(k) != settings[k])
                         if isinstance(recorded, dict) else
                         ["every setting (none recorded)"])
            raise StudyError(
                "run %s in %s was made with other %s than the config asks "
                "for now; use another %s" % (
                    job["key"], where, ", ".join(differing), option))

    def finished(self, job):
        """The record of a finished run: its result.json in the work
        folder, else its line in the results folder's records (a run
        finished on another machine or in a work folder since removed);
        None when the run is still to do."""
        path = os.path.join(self.work, "runs", job["key"], "result.json")
        if os.path.isfile(path):
            return self.run(job)
        record = self.records.get(job["key"])
        if record is not None:
            self.check_finished(job, record, os.path.join(
                self.results, study_report.RECORDS), "--results")
        return record


def file_digest(path):
    """16 hex digits of a file's sha256."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def episode_name(bag):
    """A bag's episode without the recording's run id: episode ids are
    <task>_<run>_<index>_s<seed> (oril_sim_bridge's MakeEpisodeId), and the
    run id is the time of the recording, which differs on another machine
    while index and seed give the same episode."""
    parts = os.path.splitext(os.path.basename(bag))[0].split("_")
    return "_".join(parts[:-3] + parts[-2:]) if len(parts) >= 4 else \
        "_".join(parts)
