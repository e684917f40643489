"""Where the study runs from: the source checkout (its commit, its
committed results folder) or an install space."""

import os
import subprocess

from oril_bringup import paths


def code_version():
    """The commit of the source checkout the study runs from, with "+" when
    tracked files outside results/ (which the study itself writes) differ
    from it; None outside a git checkout (an install space)."""
    repo = checkout_root()
    git = lambda *args: subprocess.run(
        ["git", "-C", repo] + list(args), stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL, text=True)
    head = git("rev-parse", "--short=12", "HEAD")
    if head.returncode != 0:
        return None
    changed = git("diff", "--quiet", "HEAD", "--", ".", ":!results")
    return head.stdout.strip() + ("+" if changed.returncode != 0 else "")


def checkout_root():
    """The repository of a source checkout: the packages sit at its root
    (ws/src links to them)."""
    return os.path.dirname(os.path.realpath(paths.package_path("oril_study")))


def default_results(work_dir):
    """<repository>/results/study when run from a source checkout (the
    committed results), else <work-dir>/results (an install space)."""
    repo = checkout_root()
    if os.path.isdir(os.path.join(repo, "results")):
        return os.path.join(repo, "results", "study")
    return os.path.join(work_dir, "results")
