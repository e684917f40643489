"""The flywheel: a deployed policy's own episodes become data, and the next
policy is trained on them (scripts/flywheel).

Round 0 is the initial dataset: run_demo's generate stage in simulation, or
a lab's folder of episode bags (`bags_dir`). Round k = 1, 2, ...:

  rollouts  the round k-1 policy of `deploy_agent` acts `rollouts` episodes,
            recorded into the one folder of bags with EpisodeEvent.source
            policy/round_<k> (rollout_sim.launch; on the arm rollout_jaco.launch,
            with the operator's outcomes)
  split     D_E = round 0's demonstrations (with `add_successes`, also the
            rollouts of rounds 1..k whose outcome is success); D_U = every
            other complete episode of rounds 0..k
  train     every agent on that split, fresh, or (`warm_start`) from its
            round k-1 checkpoint for `warm_steps` more updates
  evaluate  every agent on the same seeded episodes each round (simulation)

Every stage is skipped when its output exists, so a rerun resumes; the
table (flywheel.md, flywheel.csv, flywheel.png) is rewritten after each
round. A round's folder is <run>/round_<k> with run_demo's layout (split/,
train/<agent>/, eval/<agent>/, logs/).
"""

import csv
import io
import json
import math
import os
import re
import shlex
import shutil

import yaml

from oril_bringup import PipelineError, demo_stages, process, splits

# The flywheel's own settings; run_demo's (demo_stages.SETTINGS) come
# beside them, from the flywheel config or else demo.yaml.
SETTINGS = {
    "rounds": int,
    "deploy_agent": str,
    "rollouts": int,
    "rollout_base_seed": int,
    "add_successes": bool,
    "warm_start": bool,
    "warm_steps": int,
    "robot": str,
    "jaco_args": str,
    "bags_dir": str,
}
# Round k's rollouts use seeds rollout_base_seed + SEED_STRIDE * k + i.
SEED_STRIDE = 10000
SOURCE_PREFIX = "policy/round_"
STATE_FILE = "flywheel_settings.yaml"
# Settings a resumed run may change: more rounds, or another place for the
# arm's launch arguments.
RESUMABLE = ("rounds", "jaco_args")


def round_source(k):
    """EpisodeEvent.source of round k's rollouts."""
    return SOURCE_PREFIX + str(k)


def round_of(source):
    """The round an episode of `source` was added in: k for
    policy/round_<k>, 0 (the initial dataset) for any other source."""
    match = re.fullmatch(re.escape(SOURCE_PREFIX) + r"(\d+)", source or "")
    return int(match.group(1)) if match else 0


def seed_of(episode_id):
    """The seed of a simulated episode's id (<task>_<run>_<index>_s<seed>),
    None for other ids (a real arm's)."""
    match = re.search(r"_s(\d+)$", episode_id)
    return int(match.group(1)) if match else None


def next_rollout_seed(base, recorded):
    """The first seed of a round's rollouts when `recorded` (read_episodes)
    are done already: base, or past every seed they used, so that an
    interrupted round resumed never repeats an episode (nor the one it was
    interrupted in)."""
    seeds = [seed_of(e["episode_id"]) for e in recorded]
    return max([s + 1 for s in seeds if s is not None] +
               [base + len(recorded)])


def read_episodes(bags):
    """The complete, not discarded episodes of a folder of bags: dicts of
    episode_id, source, round, outcome (labels.yaml's, else the END's),
    role (labels.yaml's, "" without one) and bag_path."""
    labels = {}
    labels_path = os.path.join(bags, "labels.yaml")
    if os.path.isfile(labels_path):
        labels = demo_stages.load_yaml(labels_path)
    episodes = []
    for summary in demo_stages.episode_summaries(bags):
        label = labels.get(summary["episode_id"]) or {}
        if (summary.get("status") != "complete" or
                label.get("role") == "discard"):
            continue
        episodes.append({
            "episode_id": summary["episode_id"],
            "source": summary.get("source", ""),
            "round": round_of(summary.get("source", "")),
            "outcome": label.get("outcome") or summary.get("outcome", ""),
            "role": label.get("role", ""),
            "task": summary.get("task", ""),
            "bag_path": summary["bag_path"]})
    return episodes


def round_split(episodes, k, demo_fraction, min_demos, split_seed,
                add_successes):
    """Round k's (demonstration ids, unlabeled ids) of `episodes`
    (read_episodes). D_E: round 0's episodes labelled demonstration, else
    run_demo's draw from round 0's successes (the same rule and seed, so
    round 0 is run_demo's split); with `add_successes` also the successes
    of rounds 1..k. D_U: every other episode of rounds 0..k."""
    initial = [e for e in episodes if e["round"] == 0]
    demos = {e["episode_id"] for e in initial
             if e["role"] == splits.DEMONSTRATION}
    if not demos:
        successes = [e["episode_id"] for e in initial
                     if e["outcome"] == "success"]
        if not successes:
            raise PipelineError("the initial dataset has no successful and "
                                "no labelled episode: nothing to use as "
                                "demonstrations")
        demos = splits.pick_demos(
            successes, splits.demo_count(len(successes), demo_fraction,
                                         min_demos), split_seed)
    if add_successes:
        demos |= {e["episode_id"] for e in episodes
                  if 1 <= e["round"] <= k and e["outcome"] == "success"}
    unlabeled = {e["episode_id"] for e in episodes
                 if e["round"] <= k and e["episode_id"] not in demos}
    return demos, unlabeled


def scored_steps(snapshot_steps, start, end):
    """The updates a round's agent is scored at: the snapshots of the second
    half of its own training (start + (end - start) / 2 .. end, the study's
    protocol) and the final policy at `end`. One policy's success says
    little: on lift it swings from 10% to 70% from snapshot to snapshot of
    one run (results/lift_budget)."""
    half = start + (end - start) / 2.0
    return sorted({s for s in snapshot_steps if half <= s < end} | {end})


def snapshot_name(agent, step):
    """The evaluation folder of an agent's snapshot."""
    return "%s_step_%08d" % (agent, step)


def wilson_interval(successes, trials, z=1.96):
    """The Wilson score interval of a binomial proportion (95% for the
    default z): (low, high); (0, 1) without trials."""
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = (z / (1 + z * z / trials)) * math.sqrt(
        p * (1 - p) / trials + z * z / (4 * trials * trials))
    return max(0.0, centre - half), min(1.0, centre + half)


def changed_settings(before, now, defaults):
    """'name: before -> now' for each setting but RESUMABLE that differs.
    A setting newer than the run's file had its default value then (the
    code before it behaved as its default does)."""
    changes = []
    for name in sorted(now):
        then = before.get(name, defaults.get(name))
        if name not in RESUMABLE and then != now[name]:
            changes.append("%s: %r -> %r" % (name, then, now[name]))
    return changes


def warm_copy(previous, folder):
    """Round k's training folder made from round k-1's: its checkpoint,
    metrics and settings, not its exported policy and snapshots (the round
    exports its own)."""
    os.makedirs(folder, exist_ok=True)
    for name in os.listdir(previous):
        if name in ("policy", "annotations", "snapshots"):
            continue
        source = os.path.join(previous, name)
        target = os.path.join(folder, name + ".copying")
        if os.path.isdir(source):
            shutil.copytree(source, target)
        else:
            shutil.copy2(source, target)
    # The checkpoint last: a copy interrupted before it is no warm start
    # yet, and is made again.
    names = sorted(n for n in os.listdir(folder) if n.endswith(".copying"))
    names.sort(key=lambda n: n == "checkpoint.copying")
    for name in names:
        os.rename(os.path.join(folder, name),
                  os.path.join(folder, name[:-len(".copying")]))


def write_atomically(path, text):
    with open(path + ".tmp", "w") as out:
        out.write(text)
    os.replace(path + ".tmp", path)


class Flywheel:
    """The rounds of one run folder. `settings`: demo_stages.SETTINGS and
    SETTINGS by name; `defaults`: those of flywheel.yaml and demo.yaml."""

    def __init__(self, settings, run_dir, console, defaults=None):
        self.s = settings
        # The settings files' values (no command-line option): what a
        # setting newer than a resumed run's file was then.
        self.defaults = defaults or {}
        self.run = os.path.abspath(run_dir)
        self.console = console
        self.log = console.log
        self.bags = (os.path.abspath(settings["bags_dir"])
                     if settings["bags_dir"]
                     else os.path.join(self.run, "data", "bags"))
        self.agents = [a.strip() for a in settings["agents"].split(",")
                       if a.strip()]
        if settings["deploy_agent"] not in self.agents:
            raise PipelineError(
                "setting 'deploy_agent': %s is not one of the agents (%s)"
                % (settings["deploy_agent"], settings["agents"]))
        if settings["robot"] not in ("sim", "jaco"):
            raise PipelineError("setting 'robot': '%s' is not sim or jaco"
                                % settings["robot"])
        if not 0 < settings["rollouts"] < SEED_STRIDE:
            raise PipelineError("setting 'rollouts': %d is not in 1..%d" %
                                (settings["rollouts"], SEED_STRIDE - 1))
        if settings["schedule"] != "joint" and settings["warm_start"]:
            # two_phase annotates D_U once, when the reward phase ends: a warm
            # round would train on round k-1's annotation, without its own
            # rollouts' rewards.
            raise PipelineError("setting 'schedule': a warm start trains "
                                "with the joint schedule only, not '%s' "
                                "(or set warm_start: false)"
                                % settings["schedule"])
        self.sim = settings["robot"] == "sim"

    def path(self, *parts):
        return os.path.join(self.run, *parts)

    def round_dir(self, k):
        return self.path("round_%d" % k)

    def round_settings(self, k):
        """run_demo's settings for round k: a warm start trains warm_steps
        updates past round k-1's."""
        settings = dict(self.s)
        if self.s["warm_start"]:
            settings["steps"] = self.s["steps"] + k * self.s["warm_steps"]
        return settings

    def stages(self, k):
        return demo_stages.Demo(self.round_settings(k), self.round_dir(k),
                                self.console, bags=self.bags)

    # --- the run's settings ------------------------------------------------
    def check_settings(self):
        """The first run notes its settings; a rerun with others (but more
        rounds) would mix two experiments in one folder, and is refused."""
        state = self.path(STATE_FILE)
        if os.path.isfile(state):
            changes = changed_settings(demo_stages.load_yaml(state), self.s,
                                       self.defaults)
            if changes:
                raise PipelineError(
                    "%s: this run was started with other settings (then -> "
                    "now: %s); run with those, or use another --run-dir"
                    % (state, "; ".join(changes)))
        os.makedirs(self.run, exist_ok=True)
        write_atomically(state, "# The flywheel's settings (scripts/flywheel"
                         "); a rerun may change rounds and jaco_args only.\n"
                         + yaml.safe_dump(self.s, default_flow_style=False))

    # --- round 0 -----------------------------------------------------------
    def initial_data(self):
        episodes = read_episodes(self.bags)
        initial = [e for e in episodes if e["round"] == 0]
        if self.s["bags_dir"]:
            if not initial:
                raise PipelineError("bags_dir %s: no complete episode bag "
                                    "of the initial dataset" % self.bags)
            return "%d episodes in %s" % (len(initial), self.bags)
        if len(initial) >= self.s["episodes"]:
            return "skipped: %d episodes of the initial dataset" % len(initial)
        if len(initial) < len(episodes):
            raise PipelineError(
                "%s: %d of %d initial episodes beside rollouts of later "
                "rounds; the initial dataset cannot be recorded again under "
                "them (use another --run-dir)" % (self.bags, len(initial),
                                                  self.s["episodes"]))
        if not self.sim:
            raise PipelineError("robot: jaco needs the lab's episodes: set "
                                "bags_dir to their folder")
        return demo_stages.Demo(self.s, self.run, self.console,
                                bags=self.bags).generate()

    # --- round k -----------------------------------------------------------
    def rollouts(self, k):
        wanted = self.s["rollouts"]
        mine = [e for e in read_episodes(self.bags) if e["round"] == k]
        if len(mine) >= wanted:
            return "skipped: %d rollouts of %s" % (len(mine), round_source(k))
        policy = os.path.join(
            self.stages(k - 1).train_dir(self.s["deploy_agent"]), "policy")
        if not os.path.isfile(os.path.join(policy, "dataset.yaml")):
            raise PipelineError("rollouts of round %d: no policy in %s"
                                % (k, policy))
        first = next_rollout_seed(
            self.s["rollout_base_seed"] + SEED_STRIDE * k, mine)
        remaining = wanted - len(mine)
        report = os.path.join(self.round_dir(k), "rollouts",
                              "report_from_%d" % first)
        log_path = os.path.join(self.round_dir(k), "logs",
                                "rollouts_from_%d.log" % first)
        self.log("rollouts of round %d: %d episodes of %s's round %d policy "
                 "as %s%s -> %s" % (
                     k, remaining, self.s["deploy_agent"], k - 1,
                     round_source(k),
                     ", seeds %d.." % first if self.sim else
                     " (the operator starts and judges each)", self.bags))
        args = ["policy:=" + policy, "dir:=" + self.bags,
                "source:=" + round_source(k), "task:=" + self.s["task"],
                "episodes:=%d" % remaining, "report_dir:=" + report]
        if self.sim:
            args += ["base_seed:=%d" % first,
                     "episode_length:=%d" % self.s["episode_length"],
                     "deterministic:=%s" % str(
                         self.s["deterministic"]).lower()]
            if self.s["topics"]:
                args.append("topics:=" + self.s["topics"])
            if self.s["side_camera"]:
                args.append("side_camera:=true")
            rc = demo_stages.roslaunch(
                ["oril_bringup", "rollout_sim.launch"] + args, log_path,
                echo=lambda l: "FATAL" in l or "ERROR" in l,
                timeout=120 + remaining * (
                    10 + self.s["episode_length"] * 0.05))
        else:
            # The arm's own master (its driver runs there); the operator
            # starts and ends every rollout, so no timeout.
            rc = process.run_logged(
                ["roslaunch", "oril_bringup", "rollout_jaco.launch"] + args +
                shlex.split(self.s["jaco_args"]), log_path,
                echo=lambda l: ("FATAL" in l or "ERROR" in l or
                                "outcome" in l))
        mine = [e for e in read_episodes(self.bags) if e["round"] == k]
        if len(mine) < wanted:
            raise PipelineError(
                "rollouts of round %d: %d of %d recorded complete (roslaunch "
                "exit %d); see %s; run again to record the rest" % (
                    k, len(mine), wanted, rc, log_path))
        return "%d rollouts, %d successful" % (
            len(mine), sum(e["outcome"] == "success" for e in mine))

    def split(self, k):
        episodes = read_episodes(self.bags)
        demos, unlabeled = round_split(
            episodes, k, self.s["demo_fraction"], self.s["min_demos"],
            self.s["split_seed"], self.s["add_successes"])
        if not unlabeled:
            raise PipelineError("split of round %d: every episode is a "
                                "demonstration; record more episodes" % k)
        used = [e for e in episodes if e["episode_id"] in demos | unlabeled]
        rows = [[e["episode_id"], e["source"], e["outcome"],
                 splits.DEMONSTRATION if e["episode_id"] in demos
                 else splits.UNLABELED] for e in used]
        folder = os.path.join(self.round_dir(k), "split")
        table = os.path.join(folder, splits.TABLE)
        text = splits.table_text(rows)
        if os.path.isfile(table):
            if open(table).read() == text:
                return "skipped: D_E %d, D_U %d" % (len(demos), len(unlabeled))
            self.log("split of round %d: the split changed; removing its "
                     "training and evaluation outputs" % k)
            for stale in ("train", "eval"):
                shutil.rmtree(os.path.join(self.round_dir(k), stale),
                              ignore_errors=True)
        splits.remove_links(folder)
        splits.link_split(
            folder, [e["bag_path"] for e in used if e["episode_id"] in demos],
            [e["bag_path"] for e in used if e["episode_id"] in unlabeled],
            relative=True)
        write_atomically(table, text)
        return "D_E %d, D_U %d episodes" % (len(demos), len(unlabeled))

    def train(self, k, agent):
        stages = self.stages(k)
        folder = stages.train_dir(agent)
        if (self.s["warm_start"] and k > 0 and not os.path.isdir(
                os.path.join(folder, "checkpoint"))):
            previous = self.stages(k - 1).train_dir(agent)
            if not self.stages(k - 1).trained(agent):
                raise PipelineError("train %s, round %d: warm start, but "
                                    "round %d's training in %s is not done"
                                    % (agent, k, k - 1, previous))
            shutil.rmtree(folder, ignore_errors=True)
            warm_copy(previous, folder)
            self.log("train %s, round %d: warm start from round %d's "
                     "checkpoint (%s)" % (agent, k, k - 1, previous))
        return stages.train(agent)

    def policy_updates(self, k, agent):
        """The learner steps (first, last) of round k's policy updates of
        `agent`: from round k-1's last step with a warm start, after the
        reward phase when it trains in two phases."""
        last = self.stages(k).training_steps(agent)
        if self.s["warm_start"] and k > 0:
            return self.stages(k - 1).training_steps(agent), last
        return last - self.s["steps"], last

    def scored(self, k, agent):
        """The steps round k's `agent` is scored at (scored_steps over its
        policy updates)."""
        folder = os.path.join(self.stages(k).train_dir(agent), "snapshots")
        steps = []
        if os.path.isdir(folder):
            for name in os.listdir(folder):
                match = re.fullmatch(r"step_(\d+)", name)
                if match and os.path.isfile(os.path.join(folder, name,
                                                         "dataset.yaml")):
                    steps.append(int(match.group(1)))
        return scored_steps(steps, *self.policy_updates(k, agent))

    def evaluate(self, k, agent):
        """The final policy (eval/<agent>), then the round's other scored
        snapshots (eval/<agent>_step_<N>), on the same seeds."""
        stages = self.stages(k)
        notes = [stages.evaluate(agent, "policy/" + agent.lower(),
                                 os.path.join(stages.train_dir(agent),
                                              "policy"))]
        final = self.policy_updates(k, agent)[1]
        for step in self.scored(k, agent):
            if step != final:
                notes.append(stages.evaluate(
                    snapshot_name(agent, step), "policy/" + agent.lower(),
                    os.path.join(stages.train_dir(agent), "snapshots",
                                 "step_%08d" % step)))
        return "; ".join(notes)

    def run_round(self, k):
        stages = self.stages(k)
        if k == 0:
            stages.timed("round 0: initial data", self.initial_data)
        else:
            stages.timed("round %d: rollouts" % k, lambda: self.rollouts(k))
        stages.timed("round %d: split" % k, lambda: self.split(k))
        for agent in self.agents:
            stages.timed("round %d: train %s" % (k, agent),
                         lambda agent=agent: self.train(k, agent))
        if not self.sim:
            return  # the next round's rollouts are the arm's evaluation
        if k == 0 and self.s["reference"]:
            name = "reference_" + self.s["reference"].split("/")[-1]
            stages.timed("round 0: evaluate " + name,
                         lambda: stages.evaluate(name, self.s["reference"]))
        for agent in self.agents:
            stages.timed("round %d: evaluate %s" % (k, agent),
                         lambda agent=agent: self.evaluate(k, agent))

    def main(self):
        self.check_settings()
        for k in range(self.s["rounds"] + 1):
            self.run_round(k)
            self.table()
        self.table(echo=True)

    # --- the table ---------------------------------------------------------
    def summary(self, k, name):
        report = os.path.join(self.round_dir(k), "eval", name, "summary.json")
        if not os.path.isfile(report):
            return None
        with open(report) as f:
            return json.load(f)

    def rows(self):
        """One row per round and agent that has a split: its data and its
        evaluation (None where not evaluated)."""
        episodes = read_episodes(self.bags)
        rows = []
        for k in range(self.s["rounds"] + 1):
            table = os.path.join(self.round_dir(k), "split", splits.TABLE)
            if not os.path.isfile(table):
                break
            labels = [r["label"] for r in splits.read_table(
                os.path.join(self.round_dir(k), "split"))]
            added = [e for e in episodes if e["round"] == k]
            for agent in self.agents:
                rows.append({
                    "round": k, "agent": agent,
                    "demos": labels.count(splits.DEMONSTRATION),
                    "unlabeled": labels.count(splits.UNLABELED),
                    "added": len(added),
                    "added_source": round_source(k) if k else "initial",
                    "added_successes": sum(e["outcome"] == "success"
                                           for e in added),
                    "report": self.summary(k, agent),
                    "score": self.score(k, agent)})
        return rows

    def score(self, k, agent):
        """The round's score of an agent: its success over the scored
        steps' evaluations (each the same seeds), None until all exist."""
        final = self.policy_updates(k, agent)[1]
        reports = [self.summary(k, agent if step == final
                                else snapshot_name(agent, step))
                   for step in self.scored(k, agent)]
        if not reports or any(r is None for r in reports):
            return None
        return {"snapshots": len(reports),
                "success_rate": sum(r["success_rate"] for r in reports) /
                len(reports),
                "successes": sum(r["successes"] for r in reports),
                "episodes": sum(r["episodes"] for r in reports)}

    def table(self, echo=False):
        rows = self.rows()
        fields = ["round", "agent", "demos", "unlabeled", "added_source",
                  "added_episodes", "added_successes", "eval_episodes",
                  "successes", "success_rate", "ci95_low", "ci95_high",
                  "return_mean", "return_std", "score_snapshots",
                  "score_success_rate", "score_ci95_low", "score_ci95_high"]
        csv_rows = []
        by_round = {}  # round -> (data cells, {agent: success cell})
        for row in rows:
            r = row["report"]
            values = {"round": row["round"], "agent": row["agent"],
                      "demos": row["demos"], "unlabeled": row["unlabeled"],
                      "added_source": row["added_source"],
                      "added_episodes": row["added"],
                      "added_successes": row["added_successes"]}
            success = "not evaluated"
            if r:
                low, high = wilson_interval(r["successes"], r["episodes"])
                values.update({
                    "eval_episodes": r["episodes"],
                    "successes": r["successes"],
                    "success_rate": "%.3f" % r["success_rate"],
                    "ci95_low": "%.3f" % low, "ci95_high": "%.3f" % high,
                    "return_mean": "%.3f" % r["return_mean"],
                    "return_std": "%.3f" % r["return_std"]})
                success = "%.2f (%d/%d) [%.2f, %.2f]; %.1f" % (
                    r["success_rate"], r["successes"], r["episodes"], low,
                    high, r["return_mean"])
            score = row["score"]
            if score and score["snapshots"] > 1:
                low, high = wilson_interval(score["successes"],
                                            score["episodes"])
                values.update({
                    "score_snapshots": score["snapshots"],
                    "score_success_rate": "%.3f" % score["success_rate"],
                    "score_ci95_low": "%.3f" % low,
                    "score_ci95_high": "%.3f" % high})
                success = ("**%.2f** over %d snapshots (%d/%d) [%.2f, %.2f]; "
                           "final policy %s" % (score["success_rate"],
                                         score["snapshots"],
                                         score["successes"],
                                         score["episodes"], low, high,
                                         success))
            csv_rows.append(values)
            data = ["%d (%s, %d successful)" % (
                row["added"], row["added_source"], row["added_successes"]),
                "%d / %d" % (row["demos"], row["unlabeled"])]
            by_round.setdefault(row["round"], (data, {}))[1][
                row["agent"]] = success
        header = (["round", "episodes added (source, successes)",
                   "D_E / D_U episodes"] +
                  ["%s: success [95%% interval]; return" % a
                   for a in self.agents])

        lines = [[str(k)] + data + [cells.get(a, "-") for a in self.agents]
                 for k, (data, cells) in sorted(by_round.items())]
        markdown = demo_stages.markdown_table(header, lines) + "\n"
        table = io.StringIO()
        writer = csv.DictWriter(table, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        writer.writerows(csv_rows)
        write_atomically(self.path("flywheel.csv"), table.getvalue())
        s = self.s
        title = ("ORIL-ROS flywheel: task %s, %d rounds of %d rollouts of %s "
                 "(%s, %s), %s" % (
                     s["task"], s["rounds"], s["rollouts"], s["deploy_agent"],
                     "successes join D_E" if s["add_successes"]
                     else "unlabeled only",
                     "warm start" if s["warm_start"] else "fresh training",
                     "%d evaluation episodes per agent and round (seeds "
                     "%d..)" % (s["eval_episodes"], s["eval_base_seed"])
                     if self.sim else "success = the operator's outcomes of "
                     "the next round's rollouts"))
        reference = ""
        if any(row["score"] and row["score"]["snapshots"] > 1
               for row in rows):
            reference = ("\nSuccess in **bold**: over the snapshots of the "
                         "second half of the round's policy updates "
                         "(snapshot_every"
                         " %d; each on the same seeds, the interval pooled), "
                         "then the final policy's alone (the deployed one)."
                         "\n" % s["snapshot_every"])
        ref = self.summary(0, "reference_" + s["reference"].split("/")[-1]) \
            if s["reference"] else None
        if ref:
            reference += ("\nReference %s on the same seeds: success %.2f "
                         "(%d/%d), return %.1f +/- %.1f.\n" % (
                             s["reference"], ref["success_rate"],
                             ref["successes"], ref["episodes"],
                             ref["return_mean"], ref["return_std"]))
        plot = self.plot(rows)
        write_atomically(self.path("flywheel.md"),
                         "# " + title + "\n\n" + markdown + "\n" + reference
                         + ("\n![success per round](flywheel.png)\n"
                            if plot else ""))
        if echo:
            print("\n" + title)
            print(markdown + reference)
            print("results: %s, %s%s" % (
                self.path("flywheel.md"), self.path("flywheel.csv"),
                ", " + self.path("flywheel.png") if plot else ""))

    def plot(self, rows):
        """flywheel.png: success per round and agent (the score over the
        scored snapshots, else the final policy's) with its 95% interval;
        False when nothing is evaluated yet or matplotlib is missing."""
        points = {}
        for row in rows:
            shown = row["score"] or row["report"]
            if shown:
                points.setdefault(row["agent"], []).append(
                    (row["round"], shown))
        if not points:
            return False
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            return False
        fig, ax = plt.subplots(figsize=(5, 3.5), dpi=100)
        for offset, (agent, series) in enumerate(sorted(points.items())):
            xs = [k + 0.05 * offset for k, _ in series]
            rates = [r["success_rate"] for _, r in series]
            bounds = [wilson_interval(r["successes"], r["episodes"])
                      for _, r in series]
            ax.errorbar(xs, rates,
                        yerr=[[p - lo for p, (lo, _) in zip(rates, bounds)],
                              [hi - p for p, (_, hi) in zip(rates, bounds)]],
                        marker="o", capsize=3, label=agent)
        ax.set_xlabel("round")
        ax.set_xticks(range(self.s["rounds"] + 1))
        ax.set_ylabel("success rate (95% interval)")
        ax.set_ylim(-0.05, 1.05)
        ax.set_title("%s: success per flywheel round" % self.s["task"])
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(self.path("flywheel.tmp.png"))
        plt.close(fig)
        os.replace(self.path("flywheel.tmp.png"), self.path("flywheel.png"))
        return True
