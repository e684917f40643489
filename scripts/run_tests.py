#!/usr/bin/env python3
"""Runs every catkin test (gtest executables and rostests) of a built
workspace one at a time, each under a real time limit. Run it in the
workspace's environment (source devel/setup.bash first).

catkin registers each test with CTest as well as with `make run_tests`;
`ctest --show-only=json-v1` lists them with their command lines and
properties. Each command is catkin's own wrapper (run_tests.py), which runs
the test and checks that its JUnit result exists. This runner adds what
catkin lacks: a limit per test (the CTest TIMEOUT property a CMakeLists sets
with set_tests_properties, else --default-limit) after which the test's
whole process tree is stopped and a failing JUnit result naming the limit is
written where the test's own result belongs. So a hang costs one test's
limit, not the CI run, and shows as a failure.

roslaunch starts each node in a session of its own (setsid), so a test's
process group does not hold its nodes. The runner makes itself the
subreaper of everything it starts (PR_SET_CHILD_SUBREAPER): a node whose
parent died stays its descendant, and the whole tree is stopped at a limit.
Whatever a test leaves running after it ends is stopped the same way and
named.

Exit status: 0 when every test ran to its end (pass or fail is the JUnit
summary's business), 1 when one was killed at its limit.
"""
import argparse
import ctypes
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import time
from xml.sax.saxutils import escape, quoteattr

# After SIGTERM a test gets this long to stop (rostest shuts its nodes
# down) before what is left of its tree is killed.
GRACE_SECONDS = 15
PR_SET_CHILD_SUBREAPER = 36  # <linux/prctl.h>


def become_subreaper():
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        print("run_tests: cannot become a subreaper (errno %d): a node that "
              "outlives its parent may outlive its test" % ctypes.get_errno())


def descendants(root):
    """Pids of every live process below `root`, from /proc."""
    children = {}
    for entry in pathlib.Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            # The command name is in parentheses and may hold spaces.
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if fields[0] != "Z":
            children.setdefault(int(fields[1]), []).append(int(entry.name))
    found, pending = [], [root]
    while pending:
        for child in children.get(pending.pop(), []):
            found.append(child)
            pending.append(child)
    return found


def stop_tree(pids):
    """SIGTERM, then after the grace period SIGKILL, to every pid; reaps
    what became the runner's children."""
    alive = []
    for pid in pids:
        try:
            os.kill(pid, signal.SIGTERM)
            alive.append(pid)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + GRACE_SECONDS
    while alive and time.monotonic() < deadline:
        reap()
        alive = [p for p in alive if pathlib.Path("/proc/%d" % p).exists()
                 and not is_zombie(p)]
        time.sleep(0.2)
    for pid in alive:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    time.sleep(0.2)
    reap()


def is_zombie(pid):
    try:
        stat = pathlib.Path("/proc/%d/stat" % pid).read_text()
        return stat.rsplit(")", 1)[1].split()[0] == "Z"
    except (OSError, IndexError):
        return False


def reap():
    """Collects the exit status of orphans the runner inherited."""
    while True:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return


def list_tests(build_dir):
    """(name, command, working directory, limit or None) of every test
    CTest knows in the build folder, in CTest's order."""
    listing = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build_dir,
                             stdout=subprocess.PIPE, check=True, text=True)
    tests = []
    for test in json.loads(listing.stdout)["tests"]:
        properties = {p["name"]: p["value"]
                      for p in test.get("properties", [])}
        limit = properties.get("TIMEOUT")
        command = test["command"]
        # catkin's env_cached.sh restores the environment of the CMake run
        # that configured the build; on a fresh build that environment has
        # no PYTHONPATH to the workspace's Python packages (oril_msgs,
        # oril_bringup). The tests run in the caller's environment instead,
        # a sourced devel/setup.bash (test.sh sources it).
        if command and command[0].endswith("env_cached.sh"):
            command = command[1:]
        tests.append((test["name"], command,
                      properties.get("WORKING_DIRECTORY", build_dir),
                      float(limit) if limit else None))
    return tests


def result_path(command):
    """The JUnit file catkin's wrapper checks: its first argument."""
    for i, arg in enumerate(command):
        if arg.endswith("run_tests.py"):
            return pathlib.Path(command[i + 1])
    raise ValueError("not a catkin test command: %s" % " ".join(command))


def write_junit_case(path, suite, classname, name, problem=None, text=""):
    """A JUnit file of one case at `path`: passed, or failed with the
    message `problem` and `text` (its last 8000 characters) as the detail."""
    path.parent.mkdir(parents=True, exist_ok=True)
    body = ""
    if problem is not None:
        # A log's terminal colours and other control characters are not XML.
        text = re.sub(r"[\x00-\x08\x0b\x0c\x0e-\x1f]", "", text[-8000:])
        body = "<failure message=%s>%s</failure>" % (quoteattr(problem),
                                                     escape(text))
    path.write_text(
        '<testsuite name=%s tests="1" failures="%d" errors="0">\n'
        '<testcase classname=%s name=%s>%s</testcase>\n</testsuite>\n' % (
            quoteattr(suite), problem is not None, quoteattr(classname),
            quoteattr(name), body))


def process_name(pid):
    try:
        return pathlib.Path("/proc/%d/comm" % pid).read_text().strip()
    except OSError:
        return str(pid)


def run_one(name, command, cwd, limit, log_dir):
    """Runs one test in a session of its own; (True when it ended by itself
    within `limit` seconds, its wall time)."""
    log = log_dir / (name + ".log")
    started = time.monotonic()
    with open(log, "w") as out:
        process = subprocess.Popen(command, cwd=cwd, stdout=out,
                                   stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL,
                                   start_new_session=True)
        try:
            process.wait(timeout=limit)
            finished = True
        except subprocess.TimeoutExpired:
            finished = False
            stop_tree([process.pid] + descendants(process.pid))
            process.wait()
    seconds = time.monotonic() - started
    # Whatever is still below the runner now was left by this test.
    strays = descendants(os.getpid())
    if strays:
        names = sorted({process_name(p) for p in strays})
        stop_tree(strays)
        print("run_tests: %s left %d processes running (%s): stopped" % (
            name, len(strays), ", ".join(names)))
    text = log.read_text(errors="replace")
    sys.stdout.write(text)
    if not finished:
        write_junit_case(result_path(command), name, "timeout", name,
                         "killed after its time limit of %.0f s" % limit, text)
        print("run_tests: %s KILLED after its limit of %.0f s" % (name, limit))
    else:
        print("run_tests: %s ended in %.0f s" % (name, seconds))
    return finished, seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", required=True, type=pathlib.Path,
                        help="the catkin build folder (ws/build)")
    parser.add_argument("--default-limit", type=float, default=600.0,
                        help="limit [s] of a test without a TIMEOUT property")
    parser.add_argument("--only", default="",
                        help="run only tests whose name contains this")
    args = parser.parse_args()

    tests = [t for t in list_tests(args.build) if args.only in t[0]]
    if not tests:
        print("run_tests: no test registered in %s" % args.build)
        return 1
    become_subreaper()
    log_dir = args.build / "test_logs"
    log_dir.mkdir(exist_ok=True)
    killed = []
    times = []
    for name, command, cwd, limit in tests:
        limit = limit or args.default_limit
        print("run_tests: %s (limit %.0f s)" % (name, limit), flush=True)
        finished, seconds = run_one(name, command, cwd, limit, log_dir)
        times.append((seconds, name))
        if not finished:
            killed.append(name)
    print("run_tests: %d tests in %.0f s; slowest: %s" % (
        len(tests), sum(s for s, _ in times), ", ".join(
            "%s %.0f s" % (n, s) for s, n in sorted(times)[::-1][:5])))
    if killed:
        print("run_tests: killed at their limit: " + ", ".join(killed))
    return 1 if killed else 0


if __name__ == "__main__":
    sys.exit(main())
