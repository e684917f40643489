#!/usr/bin/env bash
# The installed layout works: installs the built workspace into a temporary
# folder (cmake --install with DESTDIR: no rebuild), then, in a clean environment that
# sources only that prefix, finds every package there, runs every installed
# script's --help, checks run_study and run_demo find their settings and
# programs, prints the arm's URDF, and runs a short lockstep episode through
# an installed launch file. One JUnit case per check.
#   test_install.sh [--junit DIR]
set -uo pipefail
source "$(dirname "$0")/common.sh"
junit_dir=""
[[ "${1:-}" == --junit ]] && junit_dir="${2:?--junit needs a directory}"

work=$(mktemp -d /tmp/oril_install.XXXXXX)
# Staged with DESTDIR (as packagers do): catkin installs its setup files to
# the configured prefix, which DESTDIR moves under $work; setup.bash finds
# its own folder, so the staged tree works where it is.
configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$ORIL_WS/build/CMakeCache.txt")
prefix="$work$configured"
trap 'rm -rf "$work"' EXIT
status=0

write_case() {  # name status output
  [[ -z $junit_dir ]] && return 0
  mkdir -p "$junit_dir"
  local body=""
  if [[ $2 -ne 0 ]]; then
    body="<failure message=\"$1 failed\">$(printf '%s' "$3" | tail -c 8000 |
      sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g')</failure>"
  fi
  printf '<testsuite name="install" tests="1" failures="%d" errors="0">\n<testcase classname="install" name="%s">%s</testcase>\n</testsuite>\n' \
    "$(( $2 != 0 ))" "$1" "$body" >"$junit_dir/install_$1.xml"
}

check() {  # name command...: runs the command in the installed environment
  local name=$1 out rc
  shift
  out=$(env -i HOME="$work" PATH=/usr/bin:/bin ROS_HOME="$work/ros" \
    ROS_MASTER_URI="http://localhost:$port" bash -c \
    "source '$prefix/setup.bash' && $*" 2>&1)
  rc=$?
  if [[ $rc -eq 0 ]]; then
    echo "test_install: $name ok"
  else
    echo "test_install: $name FAILED (exit $rc):"
    echo "$out" | tail -20
    status=1
  fi
  write_case "$name" "$rc" "$out"
}

port=$((12000 + RANDOM % 2000))
out=$(DESTDIR="$work" cmake --install "$ORIL_WS/build" 2>&1)
rc=$?
write_case install "$rc" "$out"
if [[ $rc -ne 0 ]]; then
  echo "$out" | tail -20
  echo "test_install: cmake --install failed"
  exit 1
fi

# Every package resolves into the prefix, not the source tree or devel.
for pkg in $(oril_packages); do
  check "find_$pkg" "[[ \$(rospack find $pkg) == '$prefix/share/$pkg' ]] || { rospack find $pkg; exit 1; }"
done

# Every installed script and command-line tool answers --help.
for tool in oril_bringup/run_demo oril_study/run_study oril_learning/train \
    oril_recorder/oril_dataset oril_learning/plot_training \
    oril_recorder/benchmark.py oril_study/evaluate_in_sim \
    oril_learning/eager_update_benchmark oril_learning/reward_by_source; do
  pkg=${tool%%/*}
  exe=${tool#*/}
  check "help_${exe//./_}" "[[ -x '$prefix/lib/$tool' ]] && rosrun $pkg $exe --help >/dev/null"
done

check run_study_finds_its_settings \
  "rosrun oril_study run_study --check --work-dir '$work/study' | tee /dev/stderr | grep -q '^config $prefix/share/oril_study/config/study.yaml'"
check arm_urdf "rosrun oril_sim_bridge arm_urdf | grep -q 'j2n6s300_joint_6'"
check launch_args_documented \
  "args=\$(roslaunch --ros-args oril_bringup sim.launch) && ! grep -q undocumented <<<\"\$args\""
# A short lockstep episode through the installed launch file, nodes, MuJoCo
# scene and renderer; the runner ends the launch when done.
check lockstep_episode_from_install \
  "timeout 120 roslaunch -p $port oril_sim_bridge sim_bridge.launch runner:=true episodes:=1 episode_length:=20 task:=lift | grep -q 'END after 20 steps'"

echo "test_install: $([[ $status -eq 0 ]] && echo passed || echo FAILED)"
exit $status
