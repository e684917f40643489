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

  <!-- MuJoCo 2.2 (Debian: libmujoco-dev; its CMake config needs libqhull-dev: rosdep key libqhull) -->
  <build_depend>libmujoco-dev</build_depend>
  <build_depend>libqhull</build_depend>
  <!-- Headless rendering through EGL (Mesa's software rasteriser suffices) -->
  <build_depend>libegl-dev</build_depend>
  <build_depend>libegl1-mesa-dev</build_depend>
  <exec_depend>libgl1-mesa-dri</exec_depend>
  <!-- jpeg / png of camera/image_raw/compressed -->
  <depend>libopencv-dev</depend>
  <!-- summary.json of the evaluation report -->
  <build_depend>nlohmann-json-dev</build_depend>

  <depend>geometry_msgs</depend>
  <depend>oril_msgs</depend>
  <!-- listener_wait: the runner waits for the recorder and the actors. -->
  <depend>oril_episodes</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_ros</depend>

  <!-- sim.launch robot_state_publisher:=true: the arm's tf from its URDF -->
  <exec_depend>robot_state_publisher</exec_depend>
  <!-- the URDF test parses the URDF as rviz does -->
  <test_depend>liburdfdom-dev</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
