"""run_study's terminal output: "[run_study] ..." progress lines, and
StudyError, a failure it reports as one line (exit 1)."""

from oril_bringup import PipelineError, console


class StudyError(PipelineError):
    pass


CONSOLE = console.Console("run_study")
log = CONSOLE.log
