<?xml version="1.0"?>
<package format="2">
  <name>oril_episodes</name>
  <version>0.1.0</version>
  <description>
    What those who run episodes (the simulator's episode runner, the
    rollout runner, the in-process evaluator) and those who record them (the
    recorder, the episode operator) share, so that neither depends on the
    other: the recorder's acknowledgement topic and its client, waiting for
    a run's listeners, the evaluation report, and the atomic file write.
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>nlohmann-json-dev</build_depend>
  <depend>oril_msgs</depend>
  <depend>roscpp</depend>

  <test_depend>rosunit</test_depend>
</package>
