"""Tables, plots and the claims check of the study (run_study), written
again after every finished run from the runs' result.json records."""

import collections
import csv
import json
import os
import statistics

from oril_study import study_stats

PAPER_CLAIMS = [
    ("beats_bc", "ORIL beats both BC baselines (Table 2)"),
    ("close_to_crr_gt", "ORIL comes close to CRR with the true reward "
                        "(Table 2)"),
    ("robust_low_quality", "ORIL is more robust than BC_all to low-quality "
                           "data (Table 3)"),
    ("more_unlabeled", "ORIL improves with more unlabeled data (Figure 1)"),
    ("few_demos", "ORIL beats BC_pos with few demonstrations (ablation)"),
]


def cell(scores):
    """'mean +/- std (n)' over seeds; std is the sample std."""
    if not scores:
        return "-"
    mean = statistics.mean(scores)
    std = statistics.stdev(scores) if len(scores) > 1 else 0.0
    return "%.1f +/- %.1f (%d)" % (mean, std, len(scores))


def mean_or_none(scores):
    return statistics.mean(scores) if scores else None


def scores(results, **match):
    return [r["score"] for r in results
            if all(r.get(k) == v for k, v in match.items())]


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_runs_csv(path, results):
    with open(path + ".tmp", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["experiment", "task", "kind", "variant", "agent",
                         "seed", "demos", "unlabeled", "steps", "score",
                         "success", "score_sampled", "success_sampled",
                         "reward_auc", "reward_correlation", "evaluations",
                         "train_seconds"])
        optional = lambda r, key: ("" if r.get(key) is None
                                   else "%.4g" % r[key])
        for r in sorted(results, key=lambda r: (r["experiment"], r["task"],
                                                r["variant"], r["agent"],
                                                r["seed"])):
            evals = " ".join("%d:%.1f" % (e["step"], e["return_mean"])
                             for e in r["evaluations"])
            writer.writerow([r["experiment"], r["task"], r["kind"],
                             r["variant"], r["agent"], r["seed"], r["demos"],
                             r["unlabeled"], r["steps"],
                             "%.2f" % r["score"], optional(r, "success"),
                             optional(r, "score_sampled"),
                             optional(r, "success_sampled"),
                             optional(r, "reward_auc"),
                             optional(r, "reward_correlation"), evals,
                             r["train_seconds"]])
    os.rename(path + ".tmp", path)


RECORDS = "runs.jsonl"


def write_records(path, results):
    """Every run's whole record (run_study's result.json), one JSON object
    per line in key order. The committed record of the study: run_study
    on another machine, with a fresh work folder, takes a run found here as
    finished instead of training it again."""
    with open(path + ".tmp", "w") as out:
        for r in sorted((r for r in results if "key" in r),
                        key=lambda r: r["key"]):
            out.write(json.dumps(r, sort_keys=True) + "\n")
    os.rename(path + ".tmp", path)


def read_records(folder):
    """{key: record} of write_records' file in the folder ({} without
    one)."""
    path = os.path.join(folder, RECORDS)
    if not os.path.isfile(path):
        return {}
    records = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                records[record["key"]] = record
            except (ValueError, KeyError, TypeError) as error:
                raise ValueError("%s line %d: not a run record (%s)" % (
                    path, number, error))
    return records


def provenance(results):
    """Which learner defaults and which code made the runs: run_study
    records both per run (`learner_defaults`, `code`: the checkout's commit,
    "+" when its tracked files outside results/ had changes)."""
    count = lambda key: collections.Counter(
        r.get(key) or "unknown" for r in results)
    line = lambda counts: ", ".join("`%s` (%d)" % kv
                                    for kv in sorted(counts.items()))
    return ("Runs by learner-defaults fingerprint: %s. By commit: %s.\n" %
            (line(count("learner_defaults")) or "none",
             line(count("code")) or "none"))


def table2_tasks(config):
    """Tasks of Table 2: `table2_tasks`, or every dataset task."""
    return config.get("table2_tasks") or config["tasks"]


def table2(config, results, references):
    tasks = table2_tasks(config)
    header = ["agent"] + tasks
    rows = [["scripted expert (reference)"] +
            ["%.1f" % references[t] if t in references else "-"
             for t in tasks]]
    for agent in config["agents"]:
        rows.append([agent] + [cell(scores(results, experiment="table2",
                                           task=t, agent=agent))
                               for t in tasks])
    return markdown_table(header, rows)


def table2_success(config, results):
    """Table 2's runs as success rates: the deterministic action (the
    paper's protocol), then sampled actions when the study measures them."""
    tasks = table2_tasks(config)
    rows = []
    for agent in config["agents"]:
        row = [agent]
        for task in tasks:
            runs = [r for r in results if r["experiment"] == "table2" and
                    r["task"] == task and r["agent"] == agent]
            deterministic = success_cell(runs, "success")
            sampled = success_cell(runs, "success_sampled")
            row.append(deterministic if sampled == "-" else
                       "%s / %s" % (deterministic, sampled))
        rows.append(row)
    return markdown_table(["agent"] + tasks, rows)


def table3(config, results):
    header = ["task", "agent", "original D_U", "D_U + low-quality",
              "change"]
    rows = []
    for task in config["table3_tasks"]:
        for agent in config["table3_agents"]:
            # Table 2 runs are the "original" column when they exist.
            original = scores(results, experiment="table3", task=task,
                              agent=agent, variant="original") or scores(
                results, experiment="table2", task=task, agent=agent)
            amended = scores(results, experiment="table3", task=task,
                             agent=agent, variant="amended")
            change = "-"
            if original and amended:
                change = "%+.1f" % (statistics.mean(amended) -
                                    statistics.mean(original))
            rows.append([task, agent, cell(original), cell(amended), change])
    return markdown_table(header, rows)


def figure1_points(config, results):
    task = config["figure1_task"]
    demos = table2_demos(results, task)
    points = {}
    for agent in config["figure1_agents"]:
        for r in results:
            if r["task"] == task and r["agent"] == agent and \
                    r["kind"] == "state" and r["experiment"] in (
                        "figure1", "table2") and r["demos"] == demos:
                points.setdefault(agent, {}).setdefault(
                    r["unlabeled"], []).append(r["score"])
    return points


def table2_demos(results, task):
    for r in results:
        if r["experiment"] == "table2" and r["task"] == task:
            return r["demos"]
    return None


def figure1(config, results, png_path):
    points = figure1_points(config, results)
    sizes = sorted({u for p in points.values() for u in p})
    header = ["|D_U| episodes"] + config["figure1_agents"]
    rows = [[u] + [cell(points.get(a, {}).get(u, []))
                   for a in config["figure1_agents"]] for u in sizes]
    text = markdown_table(header, rows)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return text + "\n(matplotlib missing: no plot)\n"
    fig, ax = plt.subplots(figsize=(5, 3.5), dpi=100)
    for agent in config["figure1_agents"]:
        xs = sorted(points.get(agent, {}))
        if not xs:
            continue
        means = [statistics.mean(points[agent][x]) for x in xs]
        stds = [statistics.stdev(points[agent][x])
                if len(points[agent][x]) > 1 else 0.0 for x in xs]
        ax.errorbar(xs, means, yerr=stds, marker="o", capsize=3,
                    label=agent)
    if not ax.lines:
        plt.close(fig)
        return text  # nothing measured yet: no plot
    ax.set_xlabel("unlabeled episodes |D_U| (D_E fixed)")
    ax.set_ylabel("evaluation return")
    ax.set_title("%s: ORIL vs BC_all as D_U grows" % config["figure1_task"])
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path + ".tmp.png")
    plt.close(fig)
    os.rename(png_path + ".tmp.png", png_path)
    return text


def ablation(config, results):
    task = config["ablation_task"]
    size = dataset_size(results, task)
    # Runs on the whole dataset, with any D_E size.
    runs = [r for r in results if r["task"] == task and r["kind"] == "state"
            and r["experiment"] in ("ablation", "table2") and
            r["unlabeled"] + r["demos"] == size]
    header = ["|D_E| episodes"] + config["ablation_agents"]
    rows = []
    for count in sorted({r["demos"] for r in runs}):
        rows.append([count] + [cell([r["score"] for r in runs
                                     if r["agent"] == agent and
                                     r["demos"] == count])
                               for agent in config["ablation_agents"]])
    return markdown_table(header, rows)


def dataset_size(results, task):
    for r in results:
        if r["experiment"] == "table2" and r["task"] == task:
            return r["demos"] + r["unlabeled"]
    return None


def diagnostic_cell(values):
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    return "%.2f +/- %.2f (%d)" % (
        statistics.mean(values),
        statistics.stdev(values) if len(values) > 1 else 0.0, len(values))


def reward_quality(config, results):
    """Diagnostic: AUC of the learned reward (D_U successes vs failures)
    and its correlation with the true reward inside episodes."""
    agents = [a for a in config["agents"] if a in ("ORIL_P", "ORIL_T",
                                                   "ORIL_R")]
    tasks = table2_tasks(config)
    header = ["agent", "diagnostic"] + tasks
    rows = []
    for agent in agents:
        for key, name in (("reward_auc", "AUC"),
                          ("reward_correlation", "correlation")):
            rows.append([agent, name] + [diagnostic_cell(
                [r.get(key) for r in results
                 if r["experiment"] == "table2" and r["task"] == task and
                 r["agent"] == agent]) for task in tasks])
    return markdown_table(header, rows)


def success_cell(results, key):
    values = [r[key] for r in results if r.get(key) is not None]
    if not values:
        return "-"
    return "%.0f%%" % (100.0 * statistics.mean(values))


def head_ablation(config, results):
    """Policy head variants: return (success rate) of the deterministic
    action, and of sampled actions when measured, per task."""
    header = ["head variant"]
    for task in config["head_tasks"]:
        header += [task + " deterministic", task + " sampled"]
    rows = []
    for name in config["head_variants"]:
        row = [name]
        for task in config["head_tasks"]:
            runs = [r for r in results if r["experiment"] == "head" and
                    r["task"] == task and r["variant"] == name]
            for score, success in (("score", "success"),
                                   ("score_sampled", "success_sampled")):
                values = [r[score] for r in runs if r.get(score) is not None]
                row.append("%s, %s" % (cell(values), success_cell(
                    runs, success)) if values else "-")
        rows.append(row)
    return markdown_table(header, rows)


def pixels(config, results):
    header = ["agent", config["pixel_task"] + " (pixels)"]
    rows = [[a, cell(scores(results, experiment="pixels", agent=a))]
            for a in config["pixel_agents"]]
    return markdown_table(header, rows)


def tested(verdict, text, test):
    """A claim line: the verdict, its numbers and the test of its
    difference. A "holds" or "partly" whose test does not reject a zero
    difference at 5% is a direction, not a finding; a "does not hold" keeps
    its wording, the test saying whether the data can tell."""
    if verdict in ("holds", "partly") and not study_stats.beyond_noise(test):
        verdict += " (in direction only, not significant)"
    return "%s: %s (%s)" % (verdict, text, study_stats.describe(test))


def claims(config, results):
    """One line per claim: holds / does not hold / not measured, by how
    much, and the significance test of that difference (study_stats: Welch's
    t per task, and the mean of per-task differences with its own standard
    error across tasks). Means over seeds per task, then over tasks."""
    lines = {}
    tasks = table2_tasks(config)
    runs = lambda agent, task: scores(results, experiment="table2",
                                      task=task, agent=agent)
    per_task = lambda agent: {t: mean_or_none(runs(agent, t)) for t in tasks}
    oril, bc_all, bc_pos, gt = (per_task(a) for a in
                                ("ORIL_P", "BC_all", "BC_pos", "CRR_GT"))
    both = [t for t in tasks if None not in (oril[t], bc_all[t], bc_pos[t])]
    if both:
        better = {t: "BC_all" if bc_all[t] >= bc_pos[t] else "BC_pos"
                  for t in both}
        wins = [t for t in both if oril[t] > max(bc_all[t], bc_pos[t])]
        # Above both BC agents beyond noise: a per-task test against each.
        significant = [t for t in both if all(
            study_stats.beyond_noise(test) and test.estimate > 0
            for test in (study_stats.difference(runs("ORIL_P", t),
                                                runs(bc, t))
                         for bc in ("BC_all", "BC_pos")))]
        test = study_stats.mean_of_differences(
            [(runs("ORIL_P", t), runs(better[t], t)) for t in both])
        margin = statistics.mean(oril[t] - max(bc_all[t], bc_pos[t])
                                 for t in both)
        lines["beats_bc"] = tested(
            "holds" if len(wins) == len(both) else
            "partly" if wins else "does not hold",
            "ORIL beats the better BC baseline on %d of %d tasks, above both "
            "beyond noise on %d (%s); mean margin %+.1f return" % (
                len(wins), len(both), len(significant),
                ", ".join(significant) or "none", margin), test)
    ratio_tasks = [t for t in tasks if None not in (oril[t], gt[t])]
    if ratio_tasks:
        o = statistics.mean(oril[t] for t in ratio_tasks)
        g = statistics.mean(gt[t] for t in ratio_tasks)
        pairs = [(runs("ORIL_P", t), runs("CRR_GT", t)) for t in ratio_tasks]
        gap = study_stats.mean_of_differences(pairs)
        # The verdict's own line: ORIL - 0.8 CRR_GT, mean over tasks.
        k = len(ratio_tasks)
        line = study_stats.contrast(
            [term for a, b in pairs for term in ((1.0 / k, a),
                                                 (-0.8 / k, b))])
        verdict = ("not shown (CRR_GT itself scores %.1f)" % g if g <= 0 else
                   "holds" if o >= 0.8 * g else "does not hold")
        lines["close_to_crr_gt"] = tested(
            verdict,
            "ORIL %.1f vs CRR_GT %.1f mean return over %d tasks (%s of "
            "CRR_GT; 'close' taken as >= 80%%); ORIL - CRR_GT %+.1f (%s); "
            "against the 80%% line %+.1f" % (
                o, g, k, "%.0f%%" % (100 * o / g) if g > 0 else "n/a", o - g,
                study_stats.describe(gap), o - 0.8 * g), line)
    changes = {"ORIL_P": [], "BC_all": []}
    terms = []
    measured = []
    for t in config["table3_tasks"]:
        groups = {}
        for agent in changes:
            original = scores(results, experiment="table3", task=t,
                              agent=agent, variant="original") or runs(
                agent, t)
            amended = scores(results, experiment="table3", task=t,
                             agent=agent, variant="amended")
            groups[agent] = (original, amended)
        if all(o and a for o, a in groups.values()):
            measured.append(t)
            for agent, (original, amended) in groups.items():
                changes[agent].append(statistics.mean(amended) -
                                      statistics.mean(original))
                sign = 1.0 if agent == "ORIL_P" else -1.0
                terms += [(sign, amended), (-sign, original)]
    if measured:
        k = len(measured)
        oril_change = statistics.mean(changes["ORIL_P"])
        bc_change = statistics.mean(changes["BC_all"])
        lines["robust_low_quality"] = tested(
            "holds" if oril_change > bc_change else "does not hold",
            "adding low-quality episodes changes ORIL by %+.1f and BC_all by "
            "%+.1f mean return (%d tasks); difference %+.1f" % (
                oril_change, bc_change, k, oril_change - bc_change),
            study_stats.contrast([(c / k, x) for c, x in terms]))
    points = figure1_points(config, results).get("ORIL_P", {})
    if len(points) >= 2:
        small, large = min(points), max(points)
        a, b = statistics.mean(points[small]), statistics.mean(points[large])
        lines["more_unlabeled"] = tested(
            "holds" if b > a else "does not hold",
            "ORIL %.1f with %d unlabeled episodes, %.1f with %d" % (
                a, small, b, large),
            study_stats.difference(points[large], points[small]))
    task = config["ablation_task"]
    fewest = min((d for d in config["ablation_demos"] if d != "all"),
                 default=None)
    o = scores(results, task=task, agent="ORIL_P", demos=fewest, kind="state")
    p = scores(results, task=task, agent="BC_pos", demos=fewest, kind="state")
    if fewest is not None and o and p:
        lines["few_demos"] = tested(
            "holds" if statistics.mean(o) > statistics.mean(p) else
            "does not hold",
            "with %d demonstrations ORIL %.1f vs BC_pos %.1f mean return" % (
                fewest, statistics.mean(o), statistics.mean(p)),
            study_stats.difference(o, p))
    return "\n".join("- **%s** — %s" % (text, lines.get(
        key, "not measured yet (runs missing)")) for key, text in
        PAPER_CLAIMS) + "\n"


BLOCK_TASKS = ("box", "insertion", "slide", "stack")


def targets(config, results, references):
    """The study's acceptance targets (issue #14), each computed from the
    runs: met / not met / not measured yet, with the values."""
    tasks = table2_tasks(config)
    runs = lambda **m: [r for r in results
                        if all(r.get(k) == v for k, v in m.items())]
    mean_of = lambda rows, key: (statistics.mean(r[key] for r in rows)
                                 if rows and all(r.get(key) is not None
                                                 for r in rows) else None)
    verdict = lambda ok: "met" if ok else "not met"
    lines = []
    block = [t for t in BLOCK_TASKS if t in tasks and t in references]
    if block:
        per_agent = []
        all_measured = True
        for agent in config["agents"]:
            fractions = []
            for t in block:
                score = mean_or_none(scores(results, experiment="table2",
                                            task=t, agent=agent))
                if score is None:
                    all_measured = False
                    continue
                fractions.append(score / references[t])
            reached = sum(f >= 0.1 for f in fractions)
            per_agent.append((agent, reached, len(fractions)))
        ok = all(r >= 3 for _, r, _ in per_agent)
        lines.append("%s: every agent at >= 10%% of the expert's return on >= "
                     "3 of the %d block tasks (%s)" % (
                         verdict(ok) if all_measured else
                         "not measured yet", len(block),
                         ", ".join("%s %d/%d" % a for a in per_agent)))
        above = []
        for t in block:
            gt = mean_or_none(scores(results, experiment="table2", task=t,
                                     agent="CRR_GT"))
            bc = mean_or_none(scores(results, experiment="table2", task=t,
                                     agent="BC_all"))
            if gt is not None and bc is not None:
                above.append((t, gt > bc, gt, bc))
        lines.append("%s: CRR_GT above BC_all on >= 3 block tasks (%s)" % (
            verdict(sum(a[1] for a in above) >= 3)
            if len(above) == len(block) else "not measured yet",
            ", ".join("%s %.1f vs %.1f" % (t, g, b)
                      for t, _, g, b in above) or "-"))
    if "lift" in tasks:
        rates = [(agent, mean_of(runs(experiment="table2", task="lift",
                                      agent=agent), "success"))
                 for agent in ("ORIL_P", "BC_pos")]
        measured = all(v is not None for _, v in rates)
        lines.append("%s: lift, ORIL_P and BC_pos at >= 60%% success (%s)" % (
            verdict(all(v >= 0.6 for _, v in rates)) if measured else
            "not measured yet",
            ", ".join("%s %s" % (a, "%.0f%%" % (100 * v) if v is not None
                                 else "-") for a, v in rates)))
    for task in ("reach", "lift"):
        if task not in tasks:
            continue
        # The verdict on ORIL_P (ORIL's reward); the other reward agents
        # beside it.
        per_agent = []
        for agent in ("ORIL_P", "ORIL_T", "ORIL_R"):
            aucs = [r["reward_auc"] for r in runs(experiment="table2",
                                                  task=task, agent=agent)
                    if r.get("reward_auc") is not None]
            if aucs:
                per_agent.append((agent, min(aucs), len(aucs)))
        oril = [a for a in per_agent if a[0] == "ORIL_P"]
        lines.append("%s: ORIL_P's learned-reward AUC >= 0.85 on %s in every "
                     "run (lowest per agent: %s)" % (
                         verdict(oril[0][1] >= 0.85) if oril else
                         "not measured yet", task,
                         ", ".join("%s %.2f (%d runs)" % a
                                   for a in per_agent) or "-"))
    return "\n".join("- " + line for line in lines) + "\n"


def record_invocation(folder, started, seconds, runs_done):
    """Keeps one row per run_study invocation (start time, wall seconds, new
    runs) in invocations.csv; returns the total seconds and row count."""
    path = os.path.join(folder, "invocations.csv")
    rows = []
    if os.path.isfile(path):
        with open(path) as f:
            rows = [r for r in csv.DictReader(f)
                    if r["started"] != "%.0f" % started]
    rows.append({"started": "%.0f" % started, "seconds": "%.0f" % seconds,
                 "new_runs": str(runs_done)})
    with open(path + ".tmp", "w", newline="") as out:
        writer = csv.DictWriter(out, ["started", "seconds", "new_runs"])
        writer.writeheader()
        writer.writerows(rows)
    os.rename(path + ".tmp", path)
    return sum(float(r["seconds"]) for r in rows), len(rows)


def write(folder, config, results, references, datasets, seconds, runs_done,
          final, started=0.0, settings="oril_study/config/study.yaml",
          other_records=()):
    """The report of `results`; `other_records`: runs recorded before that
    this invocation does not plan (e.g. other experiments than --only's),
    kept in the records file only."""
    os.makedirs(folder, exist_ok=True)
    # The records first: run_study refuses a table with more runs than
    # records (an older report), which a kill between the two must not fake.
    write_records(os.path.join(folder, RECORDS),
                  list(results) + list(other_records))
    write_runs_csv(os.path.join(folder, "runs.csv"), results)
    parts = ["# Study results (written by `rosrun oril_study run_study`)\n",
             "Score of a run: mean evaluation return over the policy "
             "snapshots of the second half of training (%d evaluation "
             "episodes each, seeds %d..); cells: mean +/- std over seeds "
             "(number of seeds). Returns count rewarded steps of %d-step "
             "episodes. Settings: %s.%s\n" % (
                 config["eval_episodes"], config["eval_base_seed"],
                 config["episode_length"], settings,
                 (" Every agent here trains with these changes of the "
                  "defaults: `%s`." % json.dumps(config["agent_overrides"],
                                                sort_keys=True))
                 if config.get("agent_overrides") else "")]
    parts.append(provenance(results))
    if datasets:
        parts.append("## Datasets\n\n" + markdown_table(
            ["task", "episodes", "successful", "D_E"],
            [[t, d["episodes"], "%d (%.0f%%)" % (
                d["successes"], 100.0 * d["successes"] / d["episodes"]),
              d["demos"]] for t, d in sorted(datasets.items())]))
    # A settings file names the experiments it runs; the others have no
    # section.
    if config.get("agents"):
        parts.append("## Table 2: agents (state, %d updates)\n\n" %
                     config["steps"] + table2(config, results, references))
        parts.append(
            "## Table 2 as success rates\n\nShare of evaluation episodes "
            "that end in success, over the same snapshots and seeds: the "
            "deterministic action (the paper's protocol)%s.\n\n" % (
                " / actions sampled from the policy"
                if config.get("eval_sampled") else "") +
            table2_success(config, results))
        parts.append(
            "## Learned reward quality (diagnostic)\n\nAUC: area under the "
            "ROC curve of each D_U episode's mean learned reward, successful "
            "vs failed episodes (0.5 = chance, 1 = perfect ranking). "
            "Correlation: Pearson correlation of the learned and the true "
            "reward of each transition inside an episode, averaged over "
            "episodes. The ground truth is used for this check only.\n\n" +
            reward_quality(config, results))
    if config.get("table3_tasks"):
        parts.append("## Table 3: D_U doubled with low-quality episodes\n\n" +
                     table3(config, results))
    if config.get("figure1_task"):
        parts.append("## Figure 1: more unlabeled data (%s)\n\n" %
                     config["figure1_task"] + "![figure1](figure1.png)\n\n" +
                     figure1(config, results, os.path.join(folder,
                                                           "figure1.png")))
    if config.get("ablation_task"):
        parts.append("## Demonstration-count ablation (%s)\n\n" %
                     config["ablation_task"] + ablation(config, results))
    if config.get("pixel_task"):
        parts.append("## Pixels (%s, %d updates)\n\n" % (
            config["pixel_task"], config["pixel_steps"]) +
            pixels(config, results))
    if config.get("head_variants"):
        parts.append(
            "## Policy head ablation (%s imitating every successful "
            "episode, %d updates)\n\nReturn mean +/- std over seeds, then "
            "the mean success rate. Deterministic: the head's deterministic "
            "action; sampled: actions drawn from the policy.\n\n" % (
                config["head_agent"], config["steps"]) +
            head_ablation(config, results))
    if config.get("agents"):
        parts.append("## The paper's claims here\n\n" +
                     claims(config, results))
        parts.append("## Targets (issue #14)\n\n" +
                     targets(config, results, references))
    total, count = record_invocation(folder, started, seconds, runs_done)
    parts.append("## Wall time\n\nThis invocation: %.0f s, %d new runs%s. "
                 "All %d invocations so far (invocations.csv): %.0f s. Runs "
                 "recorded in total: %d (runs.csv).\n" % (
                     seconds, runs_done, " (finished)" if final else
                     " (in progress)", count, total, len(results)))
    text = "\n".join(parts)
    path = os.path.join(folder, "README.md")
    with open(path + ".tmp", "w") as out:
        out.write(text)
    os.rename(path + ".tmp", path)


def read_runs_csv(path):
    """The runs of a report's runs.csv as records (the fields the tables
    and claims read)."""
    integer = ("seed", "demos", "unlabeled", "steps")
    real = ("score", "success", "score_sampled", "success_sampled",
            "reward_auc", "reward_correlation", "train_seconds")
    runs = []
    with open(path, newline="") as f:
        for number, row in enumerate(csv.DictReader(f), 2):
            try:
                for key in integer:
                    row[key] = int(row[key])
                for key in real:
                    row[key] = float(row[key]) if row.get(key) else None
            except (KeyError, ValueError) as error:
                raise ValueError("%s line %d: not a run row (%s)" % (
                    path, number, error))
            runs.append(row)
    return runs


def main():
    """Prints the claim lines of a results folder from its runs.csv: the
    claims check of a study made by an older run_study, re-evaluated."""
    import argparse
    import yaml
    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("results", help="a results folder holding runs.csv")
    parser.add_argument("--config", required=True,
                        help="the study settings the runs were made with")
    args = parser.parse_args()
    with open(args.config) as f:
        config = yaml.safe_load(f)
    print(claims(config, read_runs_csv(os.path.join(args.results,
                                                    "runs.csv"))), end="")


if __name__ == "__main__":
    main()
