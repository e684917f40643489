#!/usr/bin/env python3
"""The test run cannot be fooled: run_tests.py and summarize_tests.py on a
scratch CMake project of deliberately broken tests, built against the same
gtest and run through catkin's own wrapper, as the suite's tests are:
- a gtest whose SetUpTestSuite fails (gtest reports its cases as skipped,
  with no failure) fails the run; listed in allowed_skips, it passes;
- a test that hangs is stopped at its TIMEOUT, the process it started in a
  session of its own too, and leaves a failing result;
- a result file with fewer cases than expected, or none, fails the run.
One JUnit case per check (--junit DIR); exits non-zero when one fails."""
import argparse
import pathlib
import subprocess
import sys
import tempfile
import time

import run_tests  # the runner under test, beside this script

SCRIPTS = pathlib.Path(__file__).resolve().parent
HANG_LIMIT = 3  # [s]

CMAKE = """cmake_minimum_required(VERSION 3.10)
project(runner_check CXX)
find_package(GTest REQUIRED)
enable_testing()
add_executable(fixture_fails fixture_fails.cpp)
target_link_libraries(fixture_fails GTest::gtest_main)
set(wrap /usr/bin/python3 /usr/share/catkin/cmake/test/run_tests.py)
set(out ${CMAKE_BINARY_DIR}/test_results/pkg)
add_test(NAME fixture_fails COMMAND ${wrap} ${out}/gtest-fixture_fails.xml
  --return-code
  "$<TARGET_FILE:fixture_fails> --gtest_output=xml:${out}/gtest-fixture_fails.xml")
# In a session of its own, as roslaunch starts its nodes.
add_test(NAME hangs COMMAND ${wrap} ${out}/hangs.xml --return-code
  "setsid sleep 654")
set_tests_properties(hangs PROPERTIES TIMEOUT %d)
""" % HANG_LIMIT

FIXTURE = """#include <gtest/gtest.h>
class Fixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { FAIL() << "the fixture's set-up broke"; }
};
TEST_F(Fixture, One) {}
TEST_F(Fixture, Two) {}
TEST(Plain, Passes) {}
"""


def still_running(command_line):
    """Pids whose command line (NUL-separated) contains `command_line`."""
    found = []
    for entry in pathlib.Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and command_line in (
                    entry / "cmdline").read_text():
                found.append(entry.name)
        except OSError:
            pass
    return found


def run(command, cwd=None):
    done = subprocess.run(command, cwd=cwd, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    return done.returncode, done.stdout


def summarize(results, expected_text):
    expected = results.parent / "expected.yaml"
    expected.write_text(expected_text)
    return run([sys.executable, str(SCRIPTS / "summarize_tests.py"),
                str(results), "--expected", str(expected)])


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--junit", type=pathlib.Path)
    args = parser.parse_args()
    checks = []

    def check(name, ok, output):
        checks.append((name, ok, output))
        print("check_test_runner: %s %s" % (name, "ok" if ok else "FAILED"))
        if not ok:
            print(output)

    with tempfile.TemporaryDirectory(prefix="oril_runner_check_") as top:
        top = pathlib.Path(top)
        (top / "src").mkdir()
        (top / "src" / "CMakeLists.txt").write_text(CMAKE)
        (top / "src" / "fixture_fails.cpp").write_text(FIXTURE)
        build = top / "build"
        status, out = run(["cmake", "-S", str(top / "src"), "-B", str(build)])
        if status == 0:
            status, out = run(["cmake", "--build", str(build)])
        check("scratch_project_builds", status == 0, out)
        if status != 0:
            return finish(args.junit, checks)

        started = time.monotonic()
        status, out = run([sys.executable, str(SCRIPTS / "run_tests.py"),
                           "--build", str(build), "--default-limit", "60"])
        seconds = time.monotonic() - started
        left = still_running("sleep\x00654")
        check("a_hanging_test_is_killed_at_its_limit",
              status == 1 and "hangs KILLED after its limit of 3 s" in out
              and seconds < 60 and not left,
              out + "\n(%.0f s; still running: %s)" % (seconds, left))
        results = build / "test_results"
        counts = ("result_files:\n  pkg/gtest-fixture_fails.xml: 3\n"
                  "  pkg/hangs.xml: 1\n")
        status, out = summarize(results, counts)
        check("a_failed_fixture_and_a_hang_fail_the_run",
              status == 1 and "1 passed, 3 failed" in out.splitlines()[-1]
              and "Fixture.One: skipped" in out
              and "killed after its time limit of 3 s" in out, out)
        (results / "pkg" / "hangs.xml").unlink()
        status, out = summarize(results, counts + "allowed_skips:\n"
                                "  Fixture.One: on purpose\n"
                                "  Fixture.Two: on purpose\n")
        check("skips_listed_on_purpose_pass_and_a_vanished_file_fails",
              status == 1 and "3 passed, 1 failed" in out.splitlines()[-1]
              and "pkg/hangs.xml: expected 1 test cases, the file is "
                  "missing" in out, out)
        status, out = summarize(results, counts.replace(": 3", ": 4"))
        check("a_vanished_test_case_fails",
              status == 1 and "3 test cases" in out and "expects 4" in out,
              out)
    return finish(args.junit, checks)


def finish(junit, checks):
    if junit:
        for name, ok, output in checks:
            run_tests.write_junit_case(junit / (name + ".xml"), "test_runner",
                                       "test_runner", name,
                                       None if ok else name + " failed",
                                       output)
    return 0 if all(ok for _, ok, _ in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
