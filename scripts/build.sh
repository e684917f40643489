#!/usr/bin/env bash
# Builds every ORIL-ROS package in the catkin workspace ws/ (incremental).
# Extra arguments go to catkin_make, e.g. `scripts/build.sh tests`.
set -euo pipefail
source "$(dirname "$0")/common.sh"

mkdir -p "$ORIL_WS/src"
# The workspace sits inside the repository; when the repository is itself
# cloned into another workspace's src/, catkin must not crawl into ws/.
touch "$ORIL_WS/CATKIN_IGNORE"

# src/ holds one relative symlink per selected package; links to packages
# removed or no longer selected go.
mapfile -t packages < <(oril_packages)
for link in "$ORIL_WS"/src/*; do
  [[ -L "$link" && "$(basename "$link")" != CMakeLists.txt ]] || continue
  [[ " ${packages[*]} " == *" $(basename "$link") "* && -e "$link/package.xml" ]] \
    || rm -f "$link"
done
for pkg in "${packages[@]}"; do
  [[ -f "$ORIL_ROOT/$pkg/package.xml" ]] || { echo "build: no package '$pkg'" >&2; exit 1; }
  ln -sfn "$(realpath --relative-to="$ORIL_WS/src" "$ORIL_ROOT/$pkg")" "$ORIL_WS/src/$pkg"
done

cd "$ORIL_WS"
catkin_make -DPYTHON_EXECUTABLE="$PYTHON_EXECUTABLE" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -j"$ORIL_JOBS" "$@"
