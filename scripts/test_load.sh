#!/usr/bin/env bash
# The whole test suite with two CPU hogs beside it (stress-ng, normal
# priority): every test must hold on a loaded machine. Ends with the suite's
# `N passed, N failed` line and its exit code.
set -uo pipefail
source "$(dirname "$0")/common.sh"

command -v stress-ng >/dev/null || { echo "test-load: stress-ng missing (scripts/install_deps.sh)" >&2; exit 1; }
hogs="${ORIL_LOAD_HOGS:-2}"
stress-ng --cpu "$hogs" --timeout 0 --quiet &
hog_pid=$!
trap 'kill "$hog_pid" 2>/dev/null; wait "$hog_pid" 2>/dev/null' EXIT
echo "test-load: $hogs CPU hogs running (stress-ng pid $hog_pid)"
"$ORIL_ROOT/scripts/test.sh"
