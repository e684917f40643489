#!/usr/bin/env python3
"""A dataset config meant for a policy that could run on a real arm reads
none of the simulator's privileged inputs as an observation: no topic and
no tf frame of oril_sim_bridge/config/simulator_only.yaml. Such configs are
the ones named for what a real arm has (`camera`, `real`) in
oril_bringup/config. The check itself is tested on a config that does read
them (the privileged state config)."""

import glob
import os
import sys
import unittest

import rospkg
import rostest
import yaml

# The observation inputs a dataset config can name (DatasetConfig); a new
# kind must be added here and checked.
KNOWN_INPUTS = {"proprio", "image", "vectors", "transforms"}
# Names of the configs that must hold to what a real arm has.
REAL_ARM_MARKERS = ("camera", "real")


def simulator_only():
    path = os.path.join(rospkg.RosPack().get_path("oril_sim_bridge"),
                        "config", "simulator_only.yaml")
    with open(path) as f:
        listed = yaml.safe_load(f)
    return set(listed["topics"]), set(listed["frames"])


def privileged_inputs(path, topics, frames):
    """Each observation input of the config at `path` that only the
    simulator has, as 'observation.<kind>: <name>'."""
    with open(path) as f:
        observation = yaml.safe_load(f).get("observation") or {}
    unknown = set(observation) - KNOWN_INPUTS
    if unknown:
        raise AssertionError("%s: observation input(s) %s unknown to this "
                             "test: check them and add them to "
                             "KNOWN_INPUTS" % (path, sorted(unknown)))
    found = []
    image = observation.get("image") or {}
    named = [("proprio", (observation.get("proprio") or {}).get("topic")),
             ("image", image.get("topic"))]
    named += [("image", t) for t in image.get("more_topics") or []]
    named += [("vectors", v.get("topic"))
              for v in observation.get("vectors") or []]
    for kind, topic in named:
        if topic and topic.strip("/") in topics:
            found.append("observation.%s: topic %s" % (kind, topic))
    for t in observation.get("transforms") or []:
        for end in ("parent", "child"):
            if t.get(end, "").strip("/") in frames:
                found.append("observation.transforms %s: frame %s" % (
                    t.get("key"), t[end]))
    return found


class DatasetInputs(unittest.TestCase):
    def setUp(self):
        self.topics, self.frames = simulator_only()
        self.configs = os.path.join(
            rospkg.RosPack().get_path("oril_bringup"), "config")

    def test_configs_for_the_real_arm_read_no_simulator_only_input(self):
        checked = []
        for path in sorted(glob.glob(os.path.join(self.configs,
                                                  "dataset_*.yaml"))):
            name = os.path.basename(path)
            if not any(m in name for m in REAL_ARM_MARKERS):
                continue
            checked.append(name)
            self.assertEqual(privileged_inputs(path, self.topics,
                                               self.frames), [], name)
        self.assertIn("dataset_sim_camera.yaml", checked)
        self.assertIn("dataset_sim_two_cameras.yaml", checked)
        self.assertIn("dataset_real_jaco.yaml", checked)

    def test_camera_pipelines_train_on_a_real_arm_config(self):
        # The camera demo and flywheel: their `dataset` is one of the
        # configs checked above.
        pipelines = [path for pattern in ("demo_*camera*.yaml",
                                          "flywheel_*camera*.yaml")
                     for path in glob.glob(os.path.join(self.configs,
                                                        pattern))]
        self.assertIn("demo_camera.yaml",
                      [os.path.basename(p) for p in pipelines])
        for path in pipelines:
            with open(path) as f:
                dataset = yaml.safe_load(f)["dataset"]
            name = os.path.basename(path)
            self.assertTrue(any(m in dataset for m in REAL_ARM_MARKERS),
                            "%s: dataset %s" % (name, dataset))
            self.assertEqual(privileged_inputs(
                os.path.join(self.configs, dataset), self.topics,
                self.frames), [], name)

    def test_the_check_finds_the_privileged_state_inputs(self):
        found = privileged_inputs(
            os.path.join(self.configs, "dataset_sim_state.yaml"),
            self.topics, self.frames)
        self.assertEqual(found, [
            "observation.vectors: topic object_poses",
            "observation.transforms tool_in_object: frame object",
            "observation.transforms object_in_goal: frame goal",
            "observation.transforms object_in_goal: frame object"])

    def test_the_check_reads_every_camera(self):
        path = os.path.join(self.configs, "dataset_sim_two_cameras.yaml")
        with open(path) as f:
            config = yaml.safe_load(f)
        config["observation"]["image"]["more_topics"] = ["object_poses"]
        spoiled = os.path.join(os.environ.get("TMPDIR", "/tmp"),
                               "dataset_spoiled_camera_%d.yaml" % os.getpid())
        with open(spoiled, "w") as f:
            yaml.safe_dump(config, f)
        try:
            found = privileged_inputs(spoiled, self.topics, self.frames)
        finally:
            os.remove(spoiled)
        self.assertEqual(found, ["observation.image: topic object_poses"])


if __name__ == "__main__":
    rostest.rosrun("oril_bringup", "dataset_inputs", DatasetInputs, sys.argv)
