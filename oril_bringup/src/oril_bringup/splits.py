"""The demonstration split of a recorded dataset.

D_E, the demonstrations, are successful episodes drawn at random with a
seed; every other episode is unlabeled, D_U (the ground-truth outcome is
used for this split only). A split is a folder with demos/ and unlabeled/,
one symlink per bag (what the learner's -d and -u globs read); run_demo's
split also lists every episode with its label in split.csv.
"""

import csv
import os
import random

DEMONSTRATION = "demonstration"
UNLABELED = "unlabeled"
TABLE = "split.csv"
# The label folders of a split, as the learner's -d and -u globs name them.
FOLDERS = ("demos", "unlabeled")


def demo_count(successes, fraction, minimum):
    """|D_E| of `successes` successful episodes: the paper's share of them
    (1/16), but at least `minimum` (a demo-sized dataset would get 0 or 1)
    and at most all of them."""
    return min(successes, max(minimum, int(round(fraction * successes))))


def rule(fraction, minimum):
    """demo_count as run_demo prints it."""
    return "min(successes, max(%d, round(%g x successes)))" % (minimum,
                                                               fraction)


def pick_demos(successes, count, seed):
    """The ids of `count` of the successful episodes `successes`, drawn
    uniformly without replacement; the same for a seed whatever order the
    ids come in."""
    return set(random.Random(seed).sample(sorted(successes), count))


def table_text(rows):
    """split.csv of (episode_id, source, outcome, label) rows."""
    return "episode_id,source,outcome,label\n" + "".join(
        ",".join(row) + "\n" for row in rows)


def read_table(split_dir):
    """The rows of <split_dir>/split.csv, as dicts by column."""
    with open(os.path.join(split_dir, TABLE)) as f:
        return list(csv.DictReader(f))


def learner_args(split_dir):
    """`rosrun oril_learning train`'s -d and -u of a split folder (globs
    the learner expands)."""
    return ["-d", os.path.join(split_dir, "demos", "*.bag"),
            "-u", os.path.join(split_dir, "unlabeled", "*.bag")]


def remove_links(split_dir):
    """Empties the label folders of their bag links, for a split made again
    in place (other files there, e.g. the learner's cache, stay)."""
    for label in FOLDERS:
        folder = os.path.join(split_dir, label)
        os.makedirs(folder, exist_ok=True)
        for name in os.listdir(folder):
            if name.endswith(".bag"):
                os.remove(os.path.join(folder, name))


def link_split(split_dir, demos, unlabeled, relative=False):
    """<split_dir>/demos/ and unlabeled/: a symlink per bag path, named as
    the bag. `relative`: links relative to their folder (a run folder still
    works when moved as a whole); else the paths as given."""
    for label, bags in zip(FOLDERS, (demos, unlabeled)):
        folder = os.path.join(split_dir, label)
        os.makedirs(folder, exist_ok=True)
        for bag in bags:
            os.symlink(os.path.relpath(bag, folder) if relative else bag,
                       os.path.join(folder, os.path.basename(bag)))
