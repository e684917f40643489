<?xml version="1.0"?>
<package format="2">
  <name>oril_recorder</name>
  <version>0.1.0</version>
  <description>
    Episode recorder: logs any configured topics into one rosbag per episode,
    cut at oril_msgs/EpisodeEvent START/END, with a summary and drop
    detection.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>oril_msgs</depend>
  <depend>rosbag_storage</depend>

  <test_depend>rosunit</test_depend>
</package>
