<?xml version="1.0"?>
<package format="2">
  <name>oril_recorder</name>
  <version>0.1.0</version>
  <description>
    Episode recorder: logs any configured topics into one rosbag per episode,
    cut at oril_msgs/EpisodeEvent START/END, with a summary and drop
    detection; crash recovery, an operator tool and a dataset inspector.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>cli11</build_depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>oril_episodes</depend>
  <depend>oril_msgs</depend>
  <depend>rosbag_storage</depend>
  <depend>roscpp</depend>
  <depend>roslz4</depend>
  <depend>topic_tools</depend>
  <depend>yaml-cpp</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <!-- oril_dataset inspect: per-dimension statistics of joint states,
       commands and images -->
  <depend>sensor_msgs</depend>
  <!-- oril_dataset preview: camera frames decoded, the PNG drawn -->
  <depend>libopencv-dev</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rospy</test_depend>
</package>
