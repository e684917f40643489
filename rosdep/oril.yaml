# rosdep keys the suite needs that rosdistro does not define (checked
# against ros/rosdistro rosdep/base.yaml and python.yaml, 2024-2025): each
# maps to the Debian 12 (bookworm) package of the same name, the platform
# the suite is built and tested on (Debian 12, as README.md says), and to
# Ubuntu 20.04 (focal, ROS Noetic's), where the robot computer of a lab
# runs. On focal LibTorch, Gloo and MuJoCo have no apt package: their keys
# install nothing (README "Other platforms" says what to fetch), and only
# the simulator packages need MuJoCo. To use them:
#   echo "yaml file://$(pwd)/rosdep/oril.yaml" | \
#     sudo tee /etc/ros/rosdep/sources.list.d/50-oril.list
#   rosdep update && rosdep install --from-paths . --ignore-src -y
libtorch-dev:  # LibTorch 1.13 (CPU); no apt key in rosdistro, only pip
  debian:
    bookworm: [libtorch-dev]
  ubuntu:
    focal: []  # the cxx11-ABI LibTorch 1.13.1 zip from pytorch.org on CMAKE_PREFIX_PATH
python3-torch:  # PyTorch for Python on the same LibTorch (eager_update_benchmark)
  debian:
    bookworm: [python3-torch]
  ubuntu:
    focal:
      pip:
        packages: [torch==1.13.1]
libgloo-dev:  # c10d's Gloo backend headers (data-parallel training)
  debian:
    bookworm: [libgloo-dev]
  ubuntu:
    focal: []  # in the LibTorch zip
libopenblas0-pthread:  # the threaded OpenBLAS LibTorch runs on
  debian:
    bookworm: [libopenblas0-pthread]
  ubuntu:
    focal: [libopenblas0-pthread]
libmujoco-dev:  # MuJoCo 2.2
  debian:
    bookworm: [libmujoco-dev]
  ubuntu:
    focal: []  # the MuJoCo 2.2.2 release tarball (simulator packages only)
libegl-dev:  # headless rendering through EGL
  debian:
    bookworm: [libegl-dev]
  ubuntu:
    focal: [libegl-dev]
libegl1-mesa-dev:
  debian:
    bookworm: [libegl1-mesa-dev]
  ubuntu:
    focal: [libegl1-mesa-dev]
libgl1-mesa-dri:  # Mesa's software EGL driver (no GPU needed)
  debian:
    bookworm: [libgl1-mesa-dri]
  ubuntu:
    focal: [libgl1-mesa-dri]
