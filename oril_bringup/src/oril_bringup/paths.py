"""Where a catkin package is, and where the scripts work."""

import os
import subprocess

from oril_bringup import PipelineError


def package_path(package):
    """The package's folder in the sourced workspaces (`rospack find`)."""
    try:
        return subprocess.check_output(["rospack", "find", package],
                                       text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        raise PipelineError("package '%s' not found: source the workspace "
                            "(source ws/devel/setup.bash)" % package)


def work_folder(variable, name):
    """A script's default folder for its heavy outputs: $<variable>, else
    $ROS_HOME/<name> (~/.ros/<name>)."""
    return os.environ.get(variable) or os.path.join(
        os.environ.get("ROS_HOME", os.path.expanduser("~/.ros")), name)
