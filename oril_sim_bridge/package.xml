<?xml version="1.0"?>
<package format="2">
  <name>oril_sim_bridge</name>
  <version>0.1.0</version>
  <description>
    Headless MuJoCo stand-in for a Kinova Jaco 2 arm and its camera: a
    ROS-free simulation core (model, tasks, renderer, scripted agents) and a
    thin ROS bridge node.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- MuJoCo 2.2 (Debian: libmujoco-dev; its CMake config needs libqhull-dev) -->
  <build_depend>libmujoco-dev</build_depend>
  <build_depend>libqhull-dev</build_depend>

  <test_depend>rosunit</test_depend>
</package>
