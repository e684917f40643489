"""The study's plan: the jobs of each experiment (Table 2, Figure 1, the
demonstration-count ablation, the head ablation, Table 3, pixels) in the
order they run, and the scripted expert's reference returns."""

import json
import os

from oril_bringup import process
from oril_study import study_report


class Plan:
    """Part of Study (study.py): reads its config `c` and `work`; uses
    Datasets (generate, dataset_dir, split_rows, base_split,
    low_quality_bags) and Runs (job, evaluate_command)."""

    def plan(self, only):
        """Jobs in the order they run: Table 2 seed by seed (every cell
        gets a first value early), then the ablations."""
        c = self.c
        jobs = []
        want = lambda name: not only or name in only
        if want("table2") or want("figure1") or want("ablation") or \
                want("table3"):
            for task in c["tasks"]:
                self.generate(task)
        if want("table2"):
            for seed in c["seeds"]:
                for task in study_report.table2_tasks(c):
                    split = self.base_split(task)
                    for agent in c["agents"]:
                        jobs.append(self.job("table2", task, agent, seed,
                                             split, "original"))
        if want("figure1"):
            task = c["figure1_task"]
            for seed in c["seeds"]:
                for fraction in c["figure1_unlabeled_fractions"]:
                    split = self.base_split(task,
                                            unlabeled_fraction=fraction)
                    for agent in c["figure1_agents"]:
                        jobs.append(self.job("figure1", task, agent, seed,
                                             split, "D_U x%g" % fraction))
        if want("ablation"):
            task = c["ablation_task"]
            successes = sum(r["outcome"] == "success" for r in
                            self.split_rows(self.dataset_dir(task)))
            for seed in c["seeds"]:
                for count in c["ablation_demos"]:
                    # "all": every successful episode is a demonstration
                    # (the ceiling of imitating the successes).
                    count = successes if count == "all" else count
                    split = self.base_split(task, demo_count=count)
                    for agent in c["ablation_agents"]:
                        jobs.append(self.job("ablation", task, agent, seed,
                                             split, "D_E %d" % count))
        if want("head") and c.get("head_variants"):
            # The policy head ablation: one agent imitating every
            # successful episode (the ceiling of imitation) per variant.
            for task in c["head_tasks"]:
                self.generate(task)
                successes = sum(r["outcome"] == "success" for r in
                                self.split_rows(self.dataset_dir(task)))
                count = (successes if c["head_demos"] == "all"
                         else c["head_demos"])
                split = self.base_split(task, demo_count=count)
                for seed in c["seeds"]:
                    for name, overrides in c["head_variants"].items():
                        jobs.append(self.job("head", task, c["head_agent"],
                                             seed, split, name,
                                             head=(name, overrides)))
        if want("table3"):
            for seed in c["seeds"]:
                for task in c["table3_tasks"]:
                    for variant, extra in (("original", ()),
                                           ("amended", self.low_quality_bags(
                                               task))):
                        split = self.base_split(task, extra_unlabeled=extra)
                        for agent in c["table3_agents"]:
                            jobs.append(self.job("table3", task, agent, seed,
                                                 split, variant))
        if want("pixels") and c["pixel_seeds"]:
            task = c["pixel_task"]
            self.generate(task, "pixels", episodes=c["pixel_episodes"])
            split = self.base_split(task, "pixels")
            for seed in c["pixel_seeds"]:
                for agent in c["pixel_agents"]:
                    jobs.append(self.job("pixels", task, agent, seed, split,
                                         "pixels", kind="pixels",
                                         steps=c["pixel_steps"],
                                         snapshot_every=c[
                                             "pixel_snapshot_every"]))
        return jobs

    def references(self):
        """The scripted expert on the evaluation seeds, per task."""
        rows = {}
        tasks = set(self.c["tasks"])
        if self.c.get("pixel_task"):
            tasks.add(self.c["pixel_task"])
        for task in sorted(tasks):
            report = os.path.join(self.work, "reference", task)
            if not os.path.isfile(os.path.join(report, "summary.json")):
                process.run_logged(self.evaluate_command(
                    task, report, ["--source", "scripted/expert"]),
                    os.path.join(self.work, "reference.log"), append=True)
            with open(os.path.join(report, "summary.json")) as f:
                rows[task] = json.load(f)["return_mean"]
        return rows
