"""Which learner defaults a training run was made under.

A run folder that holds a finished or interrupted training keeps a
fingerprint of the values in oril_learning's config/agent_defaults.yaml
(which config_test holds equal to the code's defaults), so a script that
skips or resumes finished work never passes off a run of other defaults
(e.g. one-step critic targets, before crr.n_step became 5) as its own.
"""

import hashlib
import json
import os

import yaml

from oril_bringup import paths

FILE = "learner_defaults"
# Keys added after runs were fingerprinted, at the default that trains and
# exports exactly as before they existed: left out of the fingerprint, so
# those run folders still count as made under these defaults. A dotted key
# names a key of a section.
NEUTRAL_ADDITIONS = {"policy_average": 0.0, "reward.average": 0.0,
                     "reward.pu_loss": "log", "unlabeled_split_seed": -1,
                     "init_seed": -1}


def fingerprint():
    """16 hex digits of the defaults' values (comments do not count)."""
    path = os.path.join(paths.package_path("oril_learning"), "config",
                        "agent_defaults.yaml")
    with open(path) as f:
        values = yaml.safe_load(f)
    for dotted, neutral in NEUTRAL_ADDITIONS.items():
        *sections, key = dotted.split(".")
        section = values
        for name in sections:
            section = section.get(name) or {}
        if key in section and section[key] == neutral:
            del section[key]
    text = json.dumps(values, sort_keys=True).encode()
    return hashlib.sha256(text).hexdigest()[:16]


def recorded(folder):
    """The fingerprint `record` left in the folder, None without one."""
    path = os.path.join(folder, FILE)
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return f.read().strip()


def record(folder, value):
    """Notes in the folder that its training runs under `value`."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, FILE), "w") as f:
        f.write(value + "\n")
