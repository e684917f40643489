"""The study's datasets: each task's episodes recorded through ROS by
run_demo (generate), recorded again when short, and the split variants of
their bags (other D_E sizes, a fraction of D_U, D_U with low-quality
episodes)."""

import json
import os
import random
import shutil
import time

import yaml

from oril_bringup import process, splits
from oril_study.console import StudyError, log


class Datasets:
    """Part of Study (study.py): reads its config `c`, `work` (the work
    folder) and `study_pkg` (oril_study's folder)."""

    def task_seed(self, task):
        """Seed of a task's first dataset episode (study.yaml: base_seed +
        10000 k for the k-th task; a task not listed gets slot 9)."""
        index = self.c["tasks"].index(task) if task in self.c["tasks"] else 9
        return self.c["base_seed"] + 10000 * index

    def dataset_dir(self, task, kind="state"):
        return os.path.join(self.work, "datasets", "%s_%s" % (task, kind))

    def generate(self, task, kind="state", episodes=None, base_seed=None,
                 runner_config="", demos=True):
        """run_demo's generate (+ split) stages into the dataset folder."""
        folder = self.dataset_dir(task, kind)
        episodes = episodes or self.c["episodes"]
        if base_seed is None:
            base_seed = self.task_seed(task)
        command = [
            # rosrun: the source script in devel space, the installed one
            # in an install space.
            "rosrun", "oril_bringup", "run_demo",
            "--run-dir", folder,
            "--stages", "generate,split" if demos else "generate",
            "--task", task,
            "--episodes", str(episodes),
            "--episode-length", str(self.c["episode_length"]),
            "--base-seed", str(base_seed),
            "--demo-fraction", str(self.c["demo_fraction"]),
            "--min-demos", str(self.c["min_demos"]),
            "--split-seed", str(self.c["split_seed"]),
            "--reference", ""]
        if runner_config:
            command += ["--runner-config", runner_config]
        if kind == "pixels":
            command += ["--topics", "[joint_states, object_poses, command, "
                        "task_status, camera/image_raw, /tf, /tf_static]"]
        marker = os.path.join(folder, "generated.json")
        # What the episodes depend on (not where the folder or the runner
        # config lives: a dataset may be symlinked from another checkout).
        settings = {"task": task, "kind": kind, "episodes": episodes,
                    "episode_length": self.c["episode_length"],
                    "base_seed": base_seed,
                    "runner_config": os.path.basename(runner_config),
                    "demos": demos, "demo_fraction": self.c["demo_fraction"],
                    "min_demos": self.c["min_demos"],
                    "split_seed": self.c["split_seed"]}
        if os.path.isfile(marker):
            made = read_marker(marker)
            # A marker of an older run_study has no settings to compare.
            if made is not None and made != settings:
                raise StudyError(
                    "dataset %s was recorded with other settings (%s); the "
                    "config asks for %s: use another --work-dir" % (
                        folder, json.dumps(made, sort_keys=True),
                        json.dumps(settings, sort_keys=True)))
            return folder
        for attempt in (1, 2):
            log("dataset %s/%s: recording %s episodes through ROS" % (
                task, kind, episodes))
            start = time.time()
            # Appended: the log of every recording of this dataset.
            rc = process.run_logged(
                command, os.path.join(folder, "run_study.log"), append=True)
            if rc != 0:
                if attempt == 2:
                    raise StudyError("dataset %s/%s: run_demo failed twice "
                                     "(exit %d); see %s" % (task, kind, rc,
                                                            folder))
                # E.g. a recorder that fell behind on a loaded machine
                # (END arrived late, episodes incomplete): hours of runs
                # wait on this dataset, so record it once more first.
                log("dataset %s/%s: run_demo failed (exit %d; see %s); "
                    "recording again" % (task, kind, rc, os.path.join(
                        folder, "run_study.log")))
                shutil.rmtree(os.path.join(folder, "data"), ignore_errors=True)
                continue
            short = self.short_episodes(folder)
            if not short:
                break
            if attempt == 2:
                raise StudyError("dataset %s/%s: episodes lack messages "
                                 "twice: %s" % (task, kind,
                                                ", ".join(short[:3])))
            # A starved recorder can lose messages of an episode (README,
            # known issues): record the dataset again.
            log("dataset %s/%s: %d episode(s) lack messages (%s); "
                "recording again" % (task, kind, len(short), short[0]))
            shutil.rmtree(os.path.join(folder, "data"))
        with open(marker + ".tmp", "w") as out:
            json.dump({"seconds": time.time() - start, "settings": settings},
                      out)
        os.rename(marker + ".tmp", marker)  # never a half-written marker
        return folder

    def short_episodes(self, folder):
        """Episodes whose bag has fewer joint_states or /tf messages than
        control steps."""
        bags = os.path.join(folder, "data", "bags")
        short = []
        for name in sorted(os.listdir(bags)):
            if not name.endswith(".yaml"):
                continue
            with open(os.path.join(bags, name)) as f:
                topics = (yaml.safe_load(f) or {}).get("topics") or {}
            for topic in ("/joint_states", "/tf"):
                count = (topics.get(topic) or {}).get("count", 0)
                if count < self.c["episode_length"]:
                    short.append("%s %s %d/%d" % (name[:-5], topic, count,
                                                  self.c["episode_length"]))
                    break
        return short

    @staticmethod
    def split_rows(folder):
        """run_demo's split.csv of a dataset folder."""
        return splits.read_table(os.path.join(folder, "split"))

    def variant(self, name, folder, demos, unlabeled):
        """A split folder of symlinks: demos/ and unlabeled/ bag lists."""
        out = os.path.join(self.work, "splits", name)
        listing = os.path.join(out, "split.json")
        wanted = {"demos": sorted(demos), "unlabeled": sorted(unlabeled)}
        if os.path.isfile(listing):
            with open(listing) as f:
                if json.load(f) == wanted:
                    return out
            shutil.rmtree(out)
        splits.link_split(out, wanted["demos"], wanted["unlabeled"])
        with open(listing, "w") as f:
            json.dump(wanted, f, indent=1)
        return out

    def base_split(self, task, kind="state", demo_count=None,
                   unlabeled_fraction=1.0, extra_unlabeled=()):
        folder = self.dataset_dir(task, kind)
        rows = self.split_rows(folder)
        bag = lambda r: os.path.join(folder, "data", "bags",
                                     r["episode_id"] + ".bag")
        demos = [r for r in rows if r["label"] == splits.DEMONSTRATION]
        unlabeled = [r for r in rows if r["label"] != splits.DEMONSTRATION]
        if demo_count is not None and demo_count != len(demos):
            # Other D_E sizes: successes drawn with the same seed; the
            # successes left out stay unlabeled, as in the paper.
            successes = sorted(r["episode_id"] for r in rows
                               if r["outcome"] == "success")
            if demo_count > len(successes):
                raise StudyError("%s: %d demonstrations asked, %d successful "
                                 "episodes" % (task, demo_count,
                                               len(successes)))
            picked = splits.pick_demos(successes, demo_count,
                                       self.c["split_seed"])
            demos = [r for r in rows if r["episode_id"] in picked]
            unlabeled = [r for r in rows if r["episode_id"] not in picked]
        if unlabeled_fraction < 1.0:
            keep = int(round(unlabeled_fraction * len(unlabeled)))
            unlabeled = sorted(random.Random(self.c["split_seed"] + 1).sample(
                unlabeled, keep), key=lambda r: r["episode_id"])
        name = "%s_%s_d%d_u%d_x%d" % (task, kind, len(demos), len(unlabeled),
                                      len(extra_unlabeled))
        return self.variant(name, folder, [bag(r) for r in demos],
                            [bag(r) for r in unlabeled] +
                            list(extra_unlabeled))

    def low_quality_bags(self, task):
        """D_U-sized set of random / heavily noisy episodes of `task`."""
        folder = self.dataset_dir(task, "state")
        unlabeled = [r for r in self.split_rows(folder)
                     if r["label"] != splits.DEMONSTRATION]
        extra = self.generate(
            task, "lowq", episodes=len(unlabeled),
            base_seed=self.task_seed(task) + 5000,
            runner_config=os.path.join(self.study_pkg, "config",
                                       self.c["table3_runner_config"]),
            demos=False)
        bags = os.path.join(extra, "data", "bags")
        return sorted(os.path.join(bags, n) for n in os.listdir(bags)
                      if n.endswith(".bag"))


def read_marker(path):
    """The settings a dataset's generated.json records (None for a marker
    of an older run_study); StudyError naming a missing or broken one."""
    try:
        with open(path) as f:
            return json.load(f).get("settings")
    except (OSError, ValueError, AttributeError) as error:
        raise StudyError("dataset marker %s cannot be read (%s): remove its "
                         "dataset folder to record it again" % (path, error))
