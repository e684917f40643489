"""Flywheel runs across training seeds (oril_bringup's scripts/flywheel,
one run folder per seed): success per round and agent, the change from
round 0 to the last round tested across seeds, and #37's claims.

The change is paired: each seed's round-R success minus its own round-0
success (the same evaluation seeds every round), a one-sample t test of
the mean difference over seeds (study_stats.contrast with one group).
"""

import csv
import os
import statistics

from oril_study import study_stats

# The target: the deployed ORIL agent at the last round at least this many
# points of success above round 0, beyond noise.
TARGET_GAIN = 15.0


def read_run(folder):
    """{(round, agent): success rate} of a run folder's flywheel.csv (only
    evaluated rows): the score over the second half's snapshots where the
    run has one, else the final policy's success."""
    path = os.path.join(folder, "flywheel.csv")
    if not os.path.isfile(path):
        raise ValueError("%s: no flywheel.csv (not a flywheel run folder, "
                         "or no round finished yet)" % folder)
    rates = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            rate = row.get("score_success_rate") or row["success_rate"]
            if rate:
                rates[(int(row["round"]), row["agent"])] = float(rate)
    return rates


def change(runs, agent, last):
    """The paired test of `agent`'s success at round `last` minus round 0
    [points] over the runs that have both, and those differences; the
    test is None with fewer than two."""
    diffs = [100 * (r[(last, agent)] - r[(0, agent)]) for r in runs
             if (last, agent) in r and (0, agent) in r]
    return study_stats.contrast([(1.0, diffs)]), diffs


def cell(values):
    if not values:
        return "-"
    spread = (" +/- %.0f" % (100 * statistics.stdev(values))
              if len(values) > 1 else "")
    return "%.0f%%%s (%s)" % (100 * statistics.mean(values), spread,
                              ", ".join("%.0f" % (100 * v) for v in values))


def report(folders, deployed="ORIL_P", control="BC_all", title=""):
    """The Markdown report of the run folders (one per seed)."""
    runs = [read_run(f) for f in folders]
    agents = sorted({a for r in runs for _, a in r},
                    key=lambda a: (a != deployed, a))
    rounds = sorted({k for r in runs for k, _ in r})
    if not rounds:
        return "# %s\n\nNo evaluated round yet.\n" % title
    last = rounds[-1]
    lines = ["# " + (title or "Flywheel across seeds"), "",
             "%d run(s): %s. Success per round: mean +/- std over seeds "
             "(each seed's, in %%); a run's success is its score over the "
             "snapshots of each round's second half where it has them, else "
             "its final policy's." % (len(folders), ", ".join(
                 os.path.basename(os.path.normpath(f)) for f in folders)),
             "",
             "| round | " + " | ".join(agents) + " |",
             "|---|" + "---|" * len(agents)]
    for k in rounds:
        lines.append("| %d | " % k + " | ".join(
            cell([r[(k, a)] for r in runs if (k, a) in r])
            for a in agents) + " |")
    lines += ["", "Round %d minus round 0, paired by seed:" % last, ""]
    verdicts = {}
    for agent in agents:
        test, diffs = change(runs, agent, last)
        verdicts[agent] = (test, diffs)
        lines.append("- %s: %s points (%s); %s" % (
            agent, "%+.0f" % statistics.mean(diffs) if diffs else "-",
            ", ".join("%+.0f" % d for d in diffs),
            study_stats.describe(test)))
    lines += ["", "Claims (#37):", ""]
    lines.append("- %s at round %d at least %.0f points above round 0, "
                 "beyond noise: %s." % (deployed, last, TARGET_GAIN,
                                        claim(verdicts.get(deployed), True)))
    if control in verdicts:
        lines.append("- %s not better at round %d than at round 0: %s." % (
            control, last, claim(verdicts[control], False)))
    return "\n".join(lines) + "\n"


def claim(verdict, gain_wanted):
    """A claim's verdict in words: for the deployed agent, a gain of at
    least TARGET_GAIN beyond noise; for the control, no gain beyond noise.
    Untested without two seeds with both rounds."""
    test, diffs = verdict or (None, [])
    if test is None:
        return "**not tested** (%s)" % (
            "%d seed(s) with both rounds" % len(diffs))
    mean = statistics.mean(diffs)
    gained = mean > 0 and study_stats.beyond_noise(test)
    if gain_wanted:
        holds = gained and mean >= TARGET_GAIN
    else:
        holds = not gained
    return "**%s** (%+.0f points, p = %.3f, %s)" % (
        "holds" if holds else "does not hold", mean, test.p,
        "beyond noise at 5%" if study_stats.beyond_noise(test)
        else "within noise")
