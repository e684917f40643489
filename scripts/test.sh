#!/usr/bin/env bash
# Runs every gtest and rostest of every package plus the lint checks, then
# summarises the JUnit results. The last line is `N passed, N failed`; the
# exit code is non-zero on any failure, error, skip, test that did not run
# or hung past its limit, and on a result file whose count of cases differs
# from scripts/expected_tests.yaml.
set -uo pipefail
source "$(dirname "$0")/common.sh"

results="$ORIL_WS/build/test_results"
rm -rf "$results"
mkdir -p "$results"

# Build the test executables first so a compile error is reported as such.
if ! "$ORIL_ROOT/scripts/build.sh" tests; then
  echo "test: building the tests failed" >&2
  echo "0 passed, 1 failed"
  exit 1
fi

source_workspace
# One test at a time, each under its time limit (a CTest TIMEOUT property,
# else the default); a test killed at its limit leaves a failing result.
# Failures are in the JUnit XML; the summary below decides.
/usr/bin/python3 "$ORIL_ROOT/scripts/run_tests.py" --build "$ORIL_WS/build" \
  --default-limit "${ORIL_TEST_LIMIT:-600}"
run_status=$?

# The runner's own promises, on deliberately broken tests: a failed
# fixture, a hang and a vanished test each fail a run.
/usr/bin/python3 "$ORIL_ROOT/scripts/check_test_runner.py" --junit "$results/runner"
"$ORIL_ROOT/scripts/lint.sh" --junit "$results/lint"
# The installed layout: every script and launch file from an install tree.
"$ORIL_ROOT/scripts/test_install.sh" --junit "$results/install"

/usr/bin/python3 "$ORIL_ROOT/scripts/summarize_tests.py" "$results" \
  --expected "$ORIL_ROOT/scripts/expected_tests.yaml" \
  --runner-status "$run_status"
