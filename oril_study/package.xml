<?xml version="1.0"?>
<package format="2">
  <name>oril_study</name>
  <version>0.1.0</version>
  <description>
    The paper's experiments in simulation: one resumable command generates
    the datasets, trains every agent, evaluates policy snapshots in-process
    (the policy node's observation assembly and safety filter) and writes
    the tables and plots into results/.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>libtorch-dev</build_depend>
  <build_depend>libmujoco-dev</build_depend>
  <build_depend>cli11</build_depend>
  <depend>yaml-cpp</depend>
  <depend>geometry_msgs</depend>
  <depend>oril_episodes</depend>
  <depend>oril_learning</depend>
  <depend>oril_sim_bridge</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>oril_bringup</exec_depend>
  <exec_depend>oril_recorder</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-rospkg</test_depend>
  <test_depend>rostest</test_depend>
</package>
