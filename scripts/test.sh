#!/usr/bin/env bash
# Runs every gtest and rostest of every package plus the lint checks, then
# summarises the JUnit results. The last line is `N passed, N failed`; the
# exit code is non-zero on any failure, error, or test that did not run.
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
cd "$ORIL_WS"
# run_tests records failures in JUnit XML and carries on; the summary below
# decides. Its own exit code still counts (a crash of the runner itself).
catkin_make run_tests -j1
run_status=$?

"$ORIL_ROOT/scripts/lint.sh" --junit "$results/lint"
# The installed layout: every script and launch file from an install tree.
"$ORIL_ROOT/scripts/test_install.sh" --junit "$results/install"

/usr/bin/python3 "$ORIL_ROOT/scripts/summarize_tests.py" "$results" \
  --runner-status "$run_status"
