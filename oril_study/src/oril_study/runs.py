"""The study's runs: a job (one agent, seed and split), its training by
oril_learning's train, and the evaluation of its snapshots by
evaluate_in_sim into the run's result.json."""

import json
import os
import time

import yaml

from oril_bringup import learner_defaults, process, splits
from oril_study.console import StudyError, log


class Runs:
    """Part of Study (study.py): reads its config `c`, `work`, `bringup`
    (oril_bringup's folder), `learner_defaults` and `code`; checks a run
    with FinishedRuns' run_settings and check_finished."""

    def run(self, job):
        """Trains one agent, evaluates its second-half snapshots."""
        out = os.path.join(self.work, "runs", job["key"])
        result_path = os.path.join(out, "result.json")
        if os.path.isfile(result_path):
            with open(result_path) as f:
                result = json.load(f)
            self.check_finished(job, result, out, "--work-dir")
            return result
        steps, every = job["steps"], job["snapshot_every"]
        os.makedirs(out, exist_ok=True)
        dataset = os.path.join(self.bringup, "config",
                               self.dataset_config(job))
        config = os.path.join(out, "train.yaml")
        agent = self.agent_config(job)
        text = ("# Written by run_study.\n"
                "dataset: %s\n"
                "agent: %s\n"
                "training: {output_dir: %s, steps: %d, log_every: %d, "
                "checkpoint_every: %d, snapshot_every: %d, "
                "resume: true}\n"
                "annotate_bags: false\n"
                % (dataset, json.dumps(agent, sort_keys=True),
                   os.path.join(out, "train"), steps, max(1, steps // 20),
                   every, every))
        if os.path.isfile(config):
            # An interrupted run resumes from its checkpoint: only with the
            # settings it started with.
            with open(config) as f:
                before = yaml.safe_load(f) or {}
            now = yaml.safe_load(text)
            if (any(before.get(k) != now[k] for k in ("agent", "training"))
                    or learner_defaults.recorded(out) !=
                    self.learner_defaults):
                raise StudyError(
                    "run %s in %s was started with other settings (%s); "
                    "remove that folder or use another --work-dir" % (
                        job["key"], out, config))
        with open(config, "w") as f:
            f.write(text)
        learner_defaults.record(out, self.learner_defaults)
        log("run %s: training %d steps" % (job["key"], steps))
        start = time.time()
        rc = process.run_logged(
            ["rosrun", "oril_learning", "train", "--config", config] +
            splits.learner_args(job["split"]),
            os.path.join(out, "train.log"), append=True)
        if rc != 0:
            raise StudyError("run %s: training failed (exit %d); see %s" % (
                job["key"], rc, os.path.join(out, "train.log")))
        train_seconds = time.time() - start
        # The paper's protocol acts deterministically; sampled actions are
        # reported beside it (eval_sampled).
        modes = [("eval", [])]
        if self.c.get("eval_sampled"):
            modes.append(("eval_sampled", ["--sampled"]))
        evaluations = []
        for step in range(every, steps + 1, every):
            if step < steps / 2:
                continue
            snapshot = os.path.join(out, "train", "snapshots",
                                    "step_%08d" % step)
            entry = {"step": step}
            for folder, flags in modes:
                report = os.path.join(out, folder, "step_%08d" % step)
                if not os.path.isfile(os.path.join(report, "summary.json")):
                    rc = process.run_logged(
                        self.evaluate_command(job["task"], report,
                                              ["--policy", snapshot, "--name",
                                               job["agent"].lower()] + flags),
                        os.path.join(out, "eval.log"), append=True)
                    if rc != 0:
                        raise StudyError(
                            "run %s: evaluation of step %d failed; see %s" % (
                                job["key"], step,
                                os.path.join(out, "eval.log")))
                with open(os.path.join(report, "summary.json")) as f:
                    summary = json.load(f)
                suffix = "" if folder == "eval" else "_sampled"
                entry["return_mean" + suffix] = summary["return_mean"]
                entry["success_rate" + suffix] = summary["success_rate"]
            evaluations.append(entry)
        mean = lambda key: (sum(e[key] for e in evaluations) /
                            len(evaluations))
        score = mean("return_mean")
        reward_auc, reward_correlation = self.reward_diagnostics(
            os.path.join(out, "train"))
        result = dict((k, job[k]) for k in (
            "key", "experiment", "task", "kind", "agent", "seed", "variant",
            "demos", "unlabeled", "steps", "agent_overrides",
            "reward_keys"))
        result["learner_defaults"] = self.learner_defaults
        result["settings"] = self.run_settings(job)
        result["code"] = self.code
        result.update({"score": score, "success": mean("success_rate"),
                       "evaluations": evaluations,
                       "train_seconds": round(train_seconds, 1),
                       "reward_auc": reward_auc,
                       "reward_correlation": reward_correlation})
        if self.c.get("eval_sampled"):
            result.update({"score_sampled": mean("return_mean_sampled"),
                           "success_sampled": mean("success_rate_sampled")})
        with open(result_path + ".tmp", "w") as f:
            json.dump(result, f, indent=1)
        os.rename(result_path + ".tmp", result_path)
        log("run %s: score %.1f (train %.0f s)" % (job["key"], score,
                                                   train_seconds))
        return result

    @staticmethod
    def dataset_config(job):
        return ("dataset_sim_pixels.yaml" if job["kind"] == "pixels"
                else "dataset_sim_state.yaml")

    def agent_config(self, job):
        """The `agent` section of the job's train.yaml."""
        agent = {"agent": job["agent"], "seed": job["seed"], "device": "cpu",
                 "intra_op_threads": 1,
                 "network": {"preset": self.c["network"]}}
        # Settings every agent of this study shares (a probe's change of a
        # default, e.g. crr.target_update_period); never one agent alone.
        for section, values in job["agent_overrides"].items():
            if isinstance(values, dict):
                agent.setdefault(section, {}).update(values)
            else:
                agent[section] = values
        if job["reward_keys"]:
            agent.setdefault("reward", {})["observation_keys"] = list(
                job["reward_keys"])
        return agent

    @staticmethod
    def reward_diagnostics(train_dir):
        """Diagnostic only (never used in training): the learner's
        annotations/reward_diagnostics.json (how well the learned reward
        ranks D_U's successful episodes above its failed ones, AUC, and its
        correlation with the true reward inside episodes). (None, None) for
        agents without a reward model."""
        path = os.path.join(train_dir, "annotations",
                            "reward_diagnostics.json")
        if not os.path.isfile(path):
            return None, None
        with open(path) as f:
            d = json.load(f)
        return (d.get("auc_unlabeled_success_vs_failure"),
                d.get("within_episode_correlation"))

    def job(self, experiment, task, agent, seed, split, variant, kind="state",
            steps=None, snapshot_every=None, head=None):
        """One run. `head`: (name, overrides) of a policy-head variant, on
        top of the study's agent_overrides (the head ablation)."""
        listing = json.load(open(os.path.join(split, "split.json")))
        variant_key = "%s_d%d_u%d" % (kind, len(listing["demos"]),
                                      len(listing["unlabeled"]))
        overrides = json.loads(json.dumps(self.c.get("agent_overrides")
                                          or {}))
        key = "%s_%s_%s_s%d" % (task, variant_key, agent, seed)
        if head:
            key += "_head_" + head[0]
            for section, values in head[1].items():
                if isinstance(values, dict):
                    overrides.setdefault(section, {}).update(values)
                else:
                    overrides[section] = values
        return {"key": key,
                "experiment": experiment, "task": task, "kind": kind,
                "agent": agent, "seed": seed, "variant": variant,
                "split": split, "demos": len(listing["demos"]),
                "unlabeled": len(listing["unlabeled"]),
                "steps": steps or self.c["steps"],
                "snapshot_every": snapshot_every or self.c["snapshot_every"],
                "agent_overrides": overrides,
                # The reward model's observation keys (state datasets only:
                # the pixel dataset has no relative poses, its reward model
                # sees the camera and the joints, as in the paper).
                "reward_keys": (list(self.c.get("reward_keys") or [])
                                if kind == "state" else [])}

    def evaluate_command(self, task, report, acting):
        """evaluate_in_sim on the study's evaluation seeds; `acting`:
        --policy <dir> --name <n>, or --source scripted/<agent>."""
        config = os.path.join(self.bringup, "config")
        return (["rosrun", "oril_study", "evaluate_in_sim"] + acting +
                ["--task", task, "--quiet",
                 "--episodes", str(self.c["eval_episodes"]),
                 "--base-seed", str(self.c["eval_base_seed"]),
                 "--episode-length", str(self.c["episode_length"]),
                 "--sim-config", os.path.join(config, "sim.yaml"),
                 "--deploy-config", os.path.join(config, "deploy.yaml"),
                 "--report-dir", report])
