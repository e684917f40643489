#!/usr/bin/env bash
# Screenshot of the simulated arm in rviz, made headless: Xvfb, Debian's
# rviz with sim.rviz, the simulator in real time (lift, scripted expert),
# ImageMagick's `import` of the virtual screen. Installs what it needs
# (rviz, xvfb, imagemagick: not needed by the build or the tests).
#   scripts/rviz_screenshot.sh [out.png] [seconds into the episode]
set -euo pipefail
source "$(dirname "$0")/common.sh"
out="${1:-$ORIL_ROOT/oril_bringup/doc/rviz_sim.png}"
seconds="${2:-4}"

missing=()
for pkg in rviz xvfb imagemagick; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$pkg")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  SUDO=()
  [[ $(id -u) -eq 0 ]] || SUDO=(sudo)
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
    --no-install-recommends "${missing[@]}"
fi

source_workspace
display=":$((90 + RANDOM % 9))"
Xvfb "$display" -screen 0 1280x720x24 -nolisten tcp &
xvfb=$!
export ROS_MASTER_URI="http://localhost:$((11400 + RANDOM % 500))"
cleanup() {
  kill -INT "${launch:-0}" 2>/dev/null || true
  wait "${launch:-0}" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true
}
trap cleanup EXIT
sleep 1
# Software OpenGL (Mesa llvmpipe): no GPU, no real display.
DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 roslaunch --port "${ROS_MASTER_URI##*:}" \
  oril_bringup sim.launch task:=lift mode:=realtime use_sim_time:=false \
  rviz:=true episode_length:=1000 >/tmp/oril_rviz_screenshot.log 2>&1 &
launch=$!
sleep "$seconds"
mkdir -p "$(dirname "$out")"
import -display "$display" -window root "$out"
echo "rviz_screenshot: wrote $out (log: /tmp/oril_rviz_screenshot.log)"
