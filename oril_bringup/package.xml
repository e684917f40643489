<?xml version="1.0"?>
<package format="2">
  <name>oril_bringup</name>
  <version>0.1.0</version>
  <description>
    Suite-level launch files (record, train, deploy, sim, demo, evaluate),
    YAML presets, and the system rostests of ORIL-ROS.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>oril_learning</exec_depend>
  <exec_depend>oril_recorder</exec_depend>
  <exec_depend>oril_sim_bridge</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <!-- run_demo reads its settings and the recorder's summaries. -->
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>oril_msgs</test_depend>
  <test_depend>roscpp</test_depend>
  <test_depend>oril_recorder</test_depend>
  <test_depend>python3-rospkg</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rostest</test_depend>
</package>
