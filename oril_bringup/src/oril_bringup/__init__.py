"""What oril_bringup's run_demo and oril_study's run_study share, one
purpose per module:

  console  their "[<script>] ..." progress lines and one-line errors
  paths    where a catkin package is (rospack)
  process  a command run with its output into a log file
  splits   the demonstration split: the D_E rule, split.csv, the folders of
           bag symlinks the learner reads

The scripts import these from the sourced workspace (catkin_python_setup);
each falls back to this source folder when run unsourced (`--help`).
"""


class PipelineError(RuntimeError):
    """A failure the scripts report as one line on stderr (exit 1), not as
    a traceback."""
