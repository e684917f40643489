"""A command run with its output into a log file."""

import os
import subprocess
import time

from oril_bringup import PipelineError


def run_logged(command, log_path, env=None, echo=None, timeout=None,
               append=False):
    """Runs `command`, its output into `log_path` (after a "$ <command>"
    line; `append`: after what the log holds already). Lines for which
    `echo` returns true are also printed; past `timeout` seconds the command
    is stopped (PipelineError). Returns the exit code."""
    os.makedirs(os.path.dirname(log_path), exist_ok=True)
    with open(log_path, "a" if append else "w") as out:
        out.write("$ " + " ".join(command) + "\n")
        out.flush()
        if echo is None and timeout is None:
            # Nothing to watch: the command writes straight into the log,
            # live for `tail -f` during hours of training.
            return subprocess.call(command, stdout=out,
                                   stderr=subprocess.STDOUT, env=env)
        process = subprocess.Popen(command, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True,
                                   env=env)
        start = time.time()
        try:
            for line in process.stdout:
                out.write(line)
                if echo and echo(line):
                    print("    " + strip_colour(line.rstrip()), flush=True)
                if timeout and time.time() - start > timeout:
                    process.terminate()
                    raise PipelineError("%s: timed out after %.0f s (log %s)"
                                        % (command[0], timeout, log_path))
            return process.wait()
        except BaseException:
            process.terminate()
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
            raise


def strip_colour(text):
    """`text` without its ANSI colour codes (roslaunch colours errors)."""
    out, skip = [], False
    for char in text:
        if char == "\x1b":
            skip = True
        elif skip:
            skip = char != "m"
        else:
            out.append(char)
    return "".join(out)
