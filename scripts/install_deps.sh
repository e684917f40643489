#!/usr/bin/env bash
# Installs the Debian 12 packages ORIL-ROS needs to build, test and run.
# Idempotent: installs only what is missing. Runs as root or through sudo.
# On anything but Debian 12 it stops and names what to install instead.
set -euo pipefail

# One list, grouped as in PLATFORM.md. Keep package.xml <depend>s in step.
PACKAGES=(
  # ROS 1 (Noetic-era API, Debian's own build)
  ros-base-dev catkin python3-catkin-pkg python3-rostest librostest-dev
  python3-roslaunch rosbash python3-rosmaster rosout python3-rosnode
  python3-rostopic python3-rosbag python3-rosmsg python3-rosservice
  libtf2-ros-dev libtopic-tools-dev ros-message-generation
  ros-message-runtime catkin-lint
  # messages
  libsensor-msgs-dev libgeometry-msgs-dev libstd-msgs-dev libstd-srvs-dev
  libdiagnostic-msgs-dev libdiagnostic-updater-dev libros-rosgraph-msgs-dev python3-rosgraph-msgs
  libactionlib-msgs-dev python3-actionlib-msgs libactionlib-dev
  python3-sensor-msgs python3-std-msgs python3-geometry-msgs python3-tf2-msgs
  # images
  libcv-bridge-dev libimage-transport-dev libopencv-dev
  # simulation and headless rendering
  libmujoco-dev libqhull-dev libegl-dev libegl1-mesa-dev libgl1-mesa-dri
  libgles-dev
  # learning (OpenBLAS: LibTorch is 10x slower on reference BLAS)
  libtorch-dev libopenblas-dev libopenblas0-pthread libgloo-dev
  libeigen3-dev
  # configs, specs, command lines
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  # tests, benchmarks, plots, tooling
  libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib python3-yaml
  # the eager-PyTorch baseline of eager_update_benchmark (same LibTorch)
  python3-torch
  cmake g++ make clang-format
  # `make test-load`: CPU hogs beside the suite
  stress-ng
  # rosservice / rostopic echo of the suite's service and diagnostics
  python3-std-srvs python3-diagnostic-msgs
  # the simulated arm's URDF: robot_state_publisher, urdfdom (its test)
  ros-robot-state-publisher liburdfdom-dev
)

die() { echo "install_deps: $*" >&2; exit 1; }

if [[ -r /etc/os-release ]]; then
  . /etc/os-release
fi
if [[ "${ID:-}" != "debian" || "${VERSION_ID:-}" != "12" ]]; then
  cat >&2 <<MSG
install_deps: this script installs Debian 12 (bookworm) packages only; this
machine is '${PRETTY_NAME:-unknown}'.
On Ubuntu 20.04 install ROS Noetic (ros-noetic-ros-base), then from the
workspace root run:  rosdep install --from-paths src --ignore-src -y
and install LibTorch (1.13) and MuJoCo (2.2) so that CMake's
find_package(Torch) and find_package(mujoco) find them.
Packages this script would install on Debian 12:
  ${PACKAGES[*]}
MSG
  exit 1
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || die "not root and no sudo; install as root: ${missing[*]}"
  SUDO=(sudo)
fi

echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install_deps: done"
