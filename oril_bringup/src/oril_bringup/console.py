"""The scripts' terminal output: "[<script>] ..." progress lines on stdout,
"<script>: ..." errors on stderr."""

import sys
import threading

from oril_bringup import PipelineError

# run_study logs from its worker threads and holds this lock while it
# rewrites the report: a line never lands inside another or in a report.
LOCK = threading.Lock()


class Console:
    def __init__(self, script):
        self.script = script

    def log(self, message):
        with LOCK:
            print("[" + self.script + "] " + message, flush=True)

    def error(self, message):
        print(self.script + ": " + message, file=sys.stderr)

    def exit_code(self, function):
        """function()'s exit code (None: 0). A PipelineError is its message
        and exit 1; Ctrl-C exit 130, since a rerun resumes."""
        try:
            return function() or 0
        except PipelineError as error:
            self.error(str(error))
            return 1
        except KeyboardInterrupt:
            self.error("interrupted; run again to resume")
            return 130
