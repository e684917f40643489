<?xml version="1.0"?>
<package format="2">
  <name>oril_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages and services of ORIL-ROS: episode events, joint velocity
    commands, simulator ground-truth task status, and the episode reset
    service.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <!-- kinova_finger_action.h (header-only) uses its GoalID and GoalStatus -->
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>roscpp_serialization</test_depend>
  <test_depend>rosunit</test_depend>
</package>
