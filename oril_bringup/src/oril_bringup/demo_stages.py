"""The demo pipeline's stages, which run_demo runs once and the flywheel
runs once per round: generate (demo.launch), split, train (oril_learning's
train), evaluate (evaluate.launch) and the results table.

A Demo works in one run folder (<run>/split, train/<agent>, eval/<agent>,
logs/, results.md); the episode bags are <run>/data/bags unless given.
"""

import csv
import json
import os
import shutil
import socket
import subprocess
import time

import yaml

from oril_bringup import (PipelineError, learner_defaults, paths, process,
                          splits)

SETTINGS = {
    "task": str,
    "episodes": int,
    "episode_length": int,
    "base_seed": int,
    "runner_config": str,
    "topics": str,
    "side_camera": bool,
    "demo_fraction": float,
    "min_demos": int,
    "split_seed": int,
    "agents": str,
    "dataset": str,
    "steps": int,
    "checkpoint_every": int,
    "snapshot_every": int,
    "train_seed": int,
    "network": str,
    "threads": int,
    "schedule": str,
    "reward_steps": int,
    "reward_keys": str,
    "policy_average": float,
    "input_shift": int,
    "pu_loss": str,
    "eval_episodes": int,
    "eval_base_seed": int,
    "deterministic": bool,
    "reference": str,
}
SCHEDULES = ("joint", "two_phase")
PU_LOSSES = ("log", "sigmoid", "bounded_negative")  # oril_learning's
_learner_agents = None


def learner_agents():
    """The learner's own table of its agents (`train --list-agents`):
    name -> {learner, learns_reward, demonstrations_only}; ORIL is ORIL_P."""
    global _learner_agents
    if _learner_agents is None:
        command = ["rosrun", "oril_learning", "train", "--list-agents"]
        try:
            agents = yaml.safe_load(subprocess.check_output(command,
                                                            text=True))
            agents["ORIL"] = agents["ORIL_P"]
        except (OSError, subprocess.CalledProcessError, yaml.YAMLError,
                TypeError, KeyError) as error:
            raise PipelineError("%s failed (%s): is the workspace built "
                                "(and rebuilt) and sourced?"
                                % (" ".join(command), error))
        _learner_agents = agents
    return _learner_agents


def read_text(path):
    """The text of a file, None when there is none."""
    try:
        with open(path) as f:
            return f.read()
    except FileNotFoundError:
        return None


# Agent keys that change how fast a run goes, not what it learns (the
# learner lets a resumed run change them too).
RUNTIME_KEYS = ("device", "intra_op_threads", "blas_threads",
                "update_threads")


def agent_settings(train_config):
    """The `agent` mapping of a train config's text without its runtime
    keys (what the learner learns with), None without a readable one."""
    try:
        agent = yaml.safe_load(train_config or "")["agent"]
    except (yaml.YAMLError, TypeError, KeyError):
        return None
    if not isinstance(agent, dict):
        return None
    return {k: v for k, v in agent.items() if k not in RUNTIME_KEYS}


def load_yaml(path):
    """The top-level mapping of a YAML file (the demo config, the
    recorder's episode summaries)."""
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as error:
        raise PipelineError("%s: %s" % (path, error))
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise PipelineError("%s: not a YAML mapping" % path)
    return data


def convert(name, text, kind):
    """A setting as `kind`, from a command-line string or a YAML value."""
    if isinstance(text, kind) and not (kind is int and isinstance(text, bool)):
        return text
    text = "" if text is None else str(text)
    try:
        if kind is bool:
            if text.lower() in ("true", "1", "yes"):
                return True
            if text.lower() in ("false", "0", "no"):
                return False
            raise ValueError(text)
        return kind(text)
    except ValueError:
        raise PipelineError("setting '%s': '%s' is not a %s"
                            % (name, text, kind.__name__))


def add_setting_options(parser, kinds):
    """A --<name> option per setting of `kinds` (name -> type)."""
    for name, kind in kinds.items():
        parser.add_argument("--" + name.replace("_", "-"), dest=name,
                            metavar=kind.__name__.upper())


def resolve_settings(kinds, options, config_files):
    """Each setting of `kinds` (name -> type) as its type: the command-line
    option of `options` (an argparse namespace; None = not given), else the
    first of the YAML `config_files` that holds it; a setting that none
    holds is an error naming the first file."""
    files = [(path, load_yaml(path)) for path in config_files]
    settings = {}
    for name, kind in kinds.items():
        text = getattr(options, name)
        if text is None:
            holders = [values for _, values in files if name in values]
            if not holders:
                raise PipelineError("%s: missing setting '%s'"
                                    % (config_files[0], name))
            text = holders[0][name]
        settings[name] = convert(name, text, kind)
    return settings


def episode_summaries(bags):
    """The recorder's episode summaries in a folder of bags (<id>.yaml
    beside <id>.bag), each with its bag's path as `bag_path`, by name."""
    episodes = []
    if not os.path.isdir(bags):
        return episodes
    for name in sorted(os.listdir(bags)):
        if not name.endswith(".yaml"):
            continue
        summary = load_yaml(os.path.join(bags, name))
        bag = os.path.join(bags, summary.get("bag", ""))
        if summary.get("episode_id") and os.path.isfile(bag):
            summary["bag_path"] = bag
            episodes.append(summary)
    return episodes


def markdown_table(header, rows):
    """A Markdown table, its columns padded to their widest cell."""
    widths = [max(len(str(row[i])) for row in [header] + rows)
              for i in range(len(header))]
    lines = ["| " + " | ".join(h.ljust(w) for h, w in
                               zip(header, widths)) + " |",
             "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    lines += ["| " + " | ".join(str(c).ljust(w) for c, w in
                                zip(row, widths)) + " |" for row in rows]
    return "\n".join(lines)


def find_executable(package, name):
    """Path of a catkin package's executable in the sourced workspaces."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        candidate = os.path.join(prefix, "lib", package, name)
        if prefix and os.access(candidate, os.X_OK):
            return candidate
    return None


def free_port():
    with socket.socket() as sock:
        sock.bind(("localhost", 0))
        return sock.getsockname()[1]


def roslaunch(args, log_path, echo=None, timeout=None):
    """roslaunch on a private master (free port), so runs never collide."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
    return process.run_logged(["roslaunch", "-p", str(port)] + args,
                              log_path, env=env, echo=echo, timeout=timeout)


class Demo:
    """The stages in one run folder. `settings`: SETTINGS by name;
    `console`: where progress and errors go; `bags`: the folder of the
    episode bags (default <run_dir>/data/bags)."""

    def __init__(self, settings, run_dir, console, bags=None):
        self.s = settings
        self.run = os.path.abspath(run_dir)
        self.console = console
        self.log = console.log
        self.bags = os.path.abspath(bags) if bags else os.path.join(
            self.run, "data", "bags")
        self.split_dir = os.path.join(self.run, "split")
        self.timings = []  # (stage, seconds, note)
        self.failures = []  # stages that failed without stopping the run
        self.agents = [a.strip() for a in settings["agents"].split(",")
                       if a.strip()]
        if settings["schedule"] not in SCHEDULES:
            raise PipelineError("setting 'schedule': '%s' is not one of %s"
                                % (settings["schedule"], ", ".join(SCHEDULES)))
        if settings["threads"] < 0:
            raise PipelineError("setting 'threads': %d is not >= 0"
                                % settings["threads"])
        if not 0.0 <= settings["policy_average"] < 1.0:
            raise PipelineError("setting 'policy_average': %s is not in "
                                "[0, 1) (0 = off)" % settings["policy_average"])
        if settings["input_shift"] < 0:
            raise PipelineError("setting 'input_shift': %d is not >= 0 "
                                "(0 = off)" % settings["input_shift"])
        if settings["pu_loss"] not in PU_LOSSES:
            raise PipelineError("setting 'pu_loss': '%s' is not one of %s"
                                % (settings["pu_loss"], ", ".join(PU_LOSSES)))
        self._learner_defaults = None  # looked up by the first train stage

    # --- helpers -----------------------------------------------------------
    def path(self, *parts):
        return os.path.join(self.run, *parts)

    def timed(self, stage, function):
        start = time.time()
        note = function() or ""
        seconds = time.time() - start
        self.timings.append((stage, seconds, note))
        self.log("%s: %.1f s%s" % (stage, seconds, " (%s)" % note if note else ""))

    def summaries(self):
        return episode_summaries(self.bags)

    # --- stages ------------------------------------------------------------
    def generate(self):
        wanted = self.s["episodes"]
        complete = [e for e in self.summaries()
                    if e.get("status") == "complete"]
        if any(e.get("task") != self.s["task"] for e in complete):
            self.log("generate: the bags in %s are of another task" % self.bags)
            complete = []
        if len(complete) >= wanted:
            return "skipped: %d complete episode bags in %s" % (
                len(complete), self.bags)
        if os.path.isdir(self.path("data")):
            self.log("generate: %d of %d complete episodes in %s; generating "
                "the dataset again" % (len(complete), wanted, self.bags))
            shutil.rmtree(self.path("data"))
        self.log("generate: %d episodes of %s, %d steps each, seeds %d.. -> %s"
            % (wanted, self.s["task"], self.s["episode_length"],
               self.s["base_seed"], self.bags))
        timeout = 60 + wanted * self.s["episode_length"] * 0.05
        extra = []
        if self.s["runner_config"]:
            extra.append("runner_config:=" + self.s["runner_config"])
        if self.s["topics"]:
            extra.append("topics:=" + self.s["topics"])
        if self.s["side_camera"]:
            extra.append("side_camera:=true")
        rc = roslaunch(
            ["oril_bringup", "demo.launch", "dir:=" + self.bags,
             "task:=" + self.s["task"], "episodes:=%d" % wanted,
             "base_seed:=%d" % self.s["base_seed"],
             "episode_length:=%d" % self.s["episode_length"],
             "report_dir:=" + self.path("data", "report")] + extra,
            self.path("logs", "generate.log"),
            echo=lambda l: "successful" in l or "FATAL" in l or "ERROR" in l,
            timeout=timeout)
        complete = [e for e in self.summaries()
                    if e.get("status") == "complete"]
        if len(complete) < wanted:
            raise PipelineError(
                "generate: %d of %d episodes recorded complete (roslaunch "
                "exit %d); see %s" % (len(complete), wanted, rc,
                                      self.path("logs", "generate.log")))
        inspect = subprocess.run(
            ["rosrun", "oril_recorder", "oril_dataset", "inspect", self.bags],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        for line in inspect.stdout.splitlines()[:9]:
            print("    " + line)
        return "%d episodes" % len(complete)

    def split(self):
        episodes = [e for e in self.summaries()
                    if e.get("status") == "complete"]
        successes = sorted(e["episode_id"] for e in episodes
                           if e.get("outcome") == "success")
        if not successes:
            raise PipelineError("split: no successful episode in %s; "
                                "nothing to use as demonstrations" % self.bags)
        count = splits.demo_count(len(successes), self.s["demo_fraction"],
                                  self.s["min_demos"])
        picked = splits.pick_demos(successes, count, self.s["split_seed"])
        if len(picked) == len(episodes):
            raise PipelineError("split: every episode is a demonstration; "
                                "record more episodes")
        rows = [[e["episode_id"], e.get("source", ""), e.get("outcome", ""),
                 splits.DEMONSTRATION if e["episode_id"] in picked
                 else splits.UNLABELED] for e in episodes]
        table = os.path.join(self.split_dir, splits.TABLE)
        text = splits.table_text(rows)
        if os.path.isfile(table) and open(table).read() != text:
            self.log("split: the split changed; removing training and evaluation "
                "outputs made from the old one")
            for stale in ("train", "eval"):
                shutil.rmtree(self.path(stale), ignore_errors=True)
        splits.remove_links(self.split_dir)
        # Relative links: the run folder can be moved as a whole.
        splits.link_split(
            self.split_dir,
            [e["bag_path"] for e in episodes if e["episode_id"] in picked],
            [e["bag_path"] for e in episodes if e["episode_id"] not in picked],
            relative=True)
        with open(table, "w") as out:
            out.write(text)
        return ("D_E %d of %d successful episodes (rule: %s), D_U %d "
                "episodes" % (count, len(successes),
                              splits.rule(self.s["demo_fraction"],
                                          self.s["min_demos"]),
                              len(episodes) - count))

    def train_dir(self, agent):
        return self.path("train", agent)

    def two_phase(self, agent):
        """`schedule: two_phase` trains the agents that learn a reward in
        two phases (oril_learning's crr.schedule), the model first."""
        return (self.s["schedule"] == "two_phase" and
                learner_agents().get(agent, {}).get("learns_reward", False))

    def training_steps(self, agent):
        """The learner's steps for `agent`: `steps` policy updates, after
        `reward_steps` reward-model updates when it trains in two phases,
        so that every agent's policy gets the same number of updates."""
        return self.s["steps"] + (self.s["reward_steps"]
                                  if self.two_phase(agent) else 0)

    def steps_note(self, agent):
        """The training steps as the table shows them."""
        if self.two_phase(agent):
            return "%d + %d" % (self.s["reward_steps"], self.s["steps"])
        return str(self.s["steps"])

    def checkpoint_step(self, agent):
        """The step of the checkpoint in the agent's train folder, 0
        without one."""
        path = os.path.join(self.train_dir(agent), "checkpoint",
                            "checkpoint.json")
        try:
            with open(path) as f:
                return int(json.load(f).get("step", 0))
        except (OSError, ValueError, TypeError, AttributeError):
            return 0

    def trained(self, agent):
        return (self.checkpoint_step(agent) >= self.training_steps(agent)
                and os.path.isfile(os.path.join(self.train_dir(agent),
                                                "policy", "dataset.yaml")))

    def defaults_fingerprint(self):
        """The learner defaults' fingerprint, looked up once per run."""
        if self._learner_defaults is None:
            self._learner_defaults = learner_defaults.fingerprint()
        return self._learner_defaults

    def train_config(self, agent):
        """oril_learning's train config for `agent` (YAML text)."""
        # A name of oril_bringup/config, or a path.
        dataset = os.path.join(paths.package_path("oril_bringup"), "config",
                               self.s["dataset"])
        steps = self.training_steps(agent)
        keys = [k.strip() for k in self.s["reward_keys"].split(",")
                if k.strip()]
        schedule = (", crr: {schedule: two_phase, reward_steps: %d}"
                    % self.s["reward_steps"] if self.two_phase(agent) else "")
        # Named only when on: a config without them trains as before.
        options = (", policy_average: %s" % repr(self.s["policy_average"])
                   if self.s["policy_average"] > 0 else "")
        if self.s["input_shift"] > 0:
            options += (", input_augmentation: {enabled: true, image_shift: "
                        "%d}" % self.s["input_shift"])
        reward = ("" if self.s["pu_loss"] == "log"
                  else ", pu_loss: %s" % self.s["pu_loss"])
        return ("# Written by run_demo; bags come from the command line.\n"
                "dataset: %s\n"
                "agent: {agent: %s, seed: %d, device: cpu, "
                "intra_op_threads: %d%s, network: {preset: %s}, "
                "reward: {observation_keys: [%s]%s}%s}\n"
                "training: {output_dir: %s, steps: %d, log_every: %d, "
                "checkpoint_every: %d, snapshot_every: %d, resume: true}\n"
                "annotate_bags: false\n"
                % (dataset, agent, self.s["train_seed"], self.s["threads"],
                   options, self.s["network"], ", ".join(keys), reward,
                   schedule,
                   self.train_dir(agent), steps, max(1, steps // 10),
                   self.s["checkpoint_every"], self.s["snapshot_every"]))

    def train(self, agent):
        # A run folder trained (or started) under other learner defaults is
        # neither skipped nor resumed as if it were this code's.
        defaults = self.defaults_fingerprint()
        made_under = learner_defaults.recorded(self.train_dir(agent))
        if (os.path.isdir(os.path.join(self.train_dir(agent), "checkpoint"))
                and made_under != defaults):
            raise PipelineError(
                "train %s: %s was trained under other learner defaults than "
                "oril_learning's config/agent_defaults.yaml holds now "
                "(fingerprint %s, now %s); run with --fresh or another "
                "--run-dir" % (agent, self.train_dir(agent), made_under,
                               defaults))
        # The learner resumes a longer run by exporting it again: a smaller
        # budget would pass its policy off as this config's.
        done = self.checkpoint_step(agent)
        if done > self.training_steps(agent):
            raise PipelineError(
                "train %s: %s holds a run of %d steps, more than the %d this "
                "config trains; run with --fresh or another --run-dir"
                % (agent, self.train_dir(agent), done,
                   self.training_steps(agent)))
        config = self.path("config", "train_%s.yaml" % agent)
        if self.trained(agent):
            # A finished run of other agent settings (e.g. --policy-average
            # on a folder trained without it) is not passed off as this
            # one's. Paths may differ: a folder moved, another checkout.
            then = agent_settings(read_text(config))
            now = agent_settings(self.train_config(agent))
            if then is not None and then != now:
                raise PipelineError(
                    "train %s: %s was trained with other agent settings (%s: "
                    "%s; now %s); run with --fresh or another --run-dir"
                    % (agent, self.train_dir(agent), config,
                       json.dumps(then, sort_keys=True),
                       json.dumps(now, sort_keys=True)))
            return "skipped: %d steps done in %s" % (
                self.training_steps(agent), self.train_dir(agent))
        learner_defaults.record(self.train_dir(agent), defaults)
        os.makedirs(os.path.dirname(config), exist_ok=True)
        with open(config, "w") as out:
            out.write(self.train_config(agent))
        self.log("train %s: %s steps -> %s" % (agent, self.steps_note(agent),
                                           self.train_dir(agent)))
        rc = process.run_logged(
            ["rosrun", "oril_learning", "train", "--config", config] +
            splits.learner_args(self.split_dir),
            self.path("logs", "train_%s.log" % agent),
            echo=lambda l: (l.startswith("learner:") or
                            l.startswith("dataset: ") and "dropped" not in l
                            or l.startswith("step ") or "train:" in l))
        if rc != 0 or not self.trained(agent):
            raise PipelineError("train %s: failed (exit %d); see %s" % (
                agent, rc, self.path("logs", "train_%s.log" % agent)))
        return "%s steps" % self.steps_note(agent)

    def eval_dir(self, name):
        return self.path("eval", name)

    def evaluate(self, name, source, policy_dir=None):
        report = os.path.join(self.eval_dir(name), "summary.json")
        if os.path.isfile(report):
            with open(report) as f:
                existing = json.load(f)
            wanted = {"episodes": self.s["eval_episodes"],
                      "base_seed": self.s["eval_base_seed"],
                      "episode_length": self.s["episode_length"],
                      "task": self.s["task"]}
            if all(existing.get(k) == v for k, v in wanted.items()):
                return "skipped: report exists (%s)" % report
            self.log("evaluate %s: the report in %s is of other settings; "
                "evaluating again" % (name, self.eval_dir(name)))
            os.remove(report)
        args = ["oril_bringup", "evaluate.launch",
                "source:=" + source, "task:=" + self.s["task"],
                "episodes:=%d" % self.s["eval_episodes"],
                "base_seed:=%d" % self.s["eval_base_seed"],
                "episode_length:=%d" % self.s["episode_length"],
                "deterministic:=%s" % str(self.s["deterministic"]).lower(),
                "report_dir:=" + self.eval_dir(name)]
        if self.s["side_camera"]:
            args.append("side_camera:=true")
        if policy_dir:
            if not find_executable("oril_learning", "policy_node"):
                raise PipelineError(
                    "evaluate %s: oril_learning's policy_node is not built "
                    "in the sourced workspace" % name)
            args += ["policy:=" + policy_dir, "policy_node:=true"]
        else:
            args += ["policy_node:=false"]
        self.log("evaluate %s: %d episodes as %s, seeds %d.." % (
            name, self.s["eval_episodes"], source,
            self.s["eval_base_seed"]))
        timeout = 120 + self.s["eval_episodes"] * (
            10 + self.s["episode_length"] * 0.05)
        log_path = self.path("logs", "eval_%s.log" % name)
        rc = roslaunch(args, log_path, timeout=timeout,
                       echo=lambda l: ("report in" in l or "FATAL" in l or
                                       "ERROR" in l or "refus" in l))
        if not os.path.isfile(report):
            raise PipelineError("evaluate %s: no report (roslaunch exit %d); "
                                "see %s" % (name, rc, log_path))
        return "%d episodes" % self.s["eval_episodes"]

    # --- the table ---------------------------------------------------------
    def table(self, rows):
        header = ["agent", "acting", "training steps", "episodes",
                  "return (mean +/- std)", "success rate"]
        lines = []
        for name, source, steps in rows:
            report = os.path.join(self.eval_dir(name), "summary.json")
            if not os.path.isfile(report):
                lines.append([name, source, steps, "-", "not evaluated", "-"])
                continue
            with open(report) as f:
                r = json.load(f)
            lines.append([name, source, steps, str(r["episodes"]),
                          "%.1f +/- %.1f" % (r["return_mean"],
                                             r["return_std"]),
                          "%.2f (%d/%d)" % (r["success_rate"],
                                            r["successes"], r["episodes"])])
        markdown = markdown_table(header, lines).splitlines()
        with open(self.path("results.csv"), "w", newline="") as out:
            writer = csv.writer(out)
            writer.writerow(["agent", "acting", "training_steps", "episodes",
                             "return_mean", "return_std", "success_rate"])
            for name, source, steps in rows:
                report = os.path.join(self.eval_dir(name), "summary.json")
                if os.path.isfile(report):
                    with open(report) as f:
                        r = json.load(f)
                    writer.writerow([name, source, steps, r["episodes"],
                                     "%.3f" % r["return_mean"],
                                     "%.3f" % r["return_std"],
                                     "%.3f" % r["success_rate"]])
        timing = ["| stage | seconds | note |", "|---|---|---|"]
        timing += ["| %s | %.1f | %s |" % t for t in self.timings]
        total = sum(t[1] for t in self.timings)
        timing.append("| total | %.1f | |" % total)
        s = self.s
        title = ("ORIL-ROS demo: task %s, %d dataset episodes of %d steps, "
                 "%d evaluation episodes (seeds %d..), %s policies"
                 % (s["task"], s["episodes"], s["episode_length"],
                    s["eval_episodes"], s["eval_base_seed"],
                    "deterministic" if s["deterministic"] else "sampled"))
        with open(self.path("results.md"), "w") as out:
            out.write("# " + title + "\n\n" + "\n".join(markdown) +
                      "\n\nStage timings (this run; skipped stages cost "
                      "~0 s):\n\n" + "\n".join(timing) + "\n")
        print("\n" + title)
        print("\n".join(markdown))
        print("\nstage timings [s]:")
        for stage, seconds, note in self.timings:
            print("  %-22s %7.1f  %s" % (stage, seconds, note))
        print("  %-22s %7.1f" % ("total", total))
        print("\nresults: %s, %s" % (self.path("results.md"),
                                     self.path("results.csv")))

    def main(self, stages):
        os.makedirs(self.run, exist_ok=True)
        rows = []
        if "generate" in stages:
            self.timed("generate", self.generate)
        if "split" in stages or "train" in stages:
            self.timed("split", self.split)
        if "train" in stages:
            for agent in self.agents:
                self.timed("train " + agent,
                           lambda agent=agent: self.train(agent))
        if "evaluate" in stages:
            ref = self.s["reference"]
            if ref:
                name = "reference_" + ref.split("/")[-1]
                self.timed("evaluate " + name,
                           lambda: self.evaluate(name, ref))
                rows.append((name, ref, "-"))
            for agent in self.agents:
                if not self.trained(agent):
                    self.log("evaluate %s: not trained; skipped" % agent)
                    rows.append((agent, "policy/" + agent.lower(), "-"))
                    continue
                try:
                    self.timed("evaluate " + agent, lambda agent=agent:
                               self.evaluate(agent, "policy/" + agent.lower(),
                                             os.path.join(
                                                 self.train_dir(agent),
                                                 "policy")))
                except PipelineError as error:
                    # The other agents are still evaluated and tabled.
                    self.console.error(str(error))
                    self.failures.append(str(error))
                rows.append((agent, "policy/" + agent.lower(),
                             self.steps_note(agent)))
        self.table(rows)
        if self.failures:
            raise PipelineError("%d stage(s) failed:\n  " % len(
                self.failures) + "\n  ".join(self.failures))
