<?xml version="1.0"?>
<package format="2">
  <name>oril_learning</name>
  <version>0.1.0</version>
  <description>
    Offline Reinforced Imitation Learning on LibTorch: a ROS-free core
    (dataset, networks, reward models, CRR, BC, evaluation math) and a thin
    ROS layer (bag to dataset, learner node and CLI, policy node).
  </description>
  <maintainer email="oril-ros@example.org">ORIL-ROS maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- LibTorch 1.13 (Debian: libtorch-dev) on OpenBLAS; c10d's Gloo
       process group header includes Gloo's (data-parallel training) -->
  <build_depend>libtorch-dev</build_depend>
  <build_depend>libgloo-dev</build_depend>
  <exec_depend>libopenblas0-pthread</exec_depend>
  <!-- configs (YAML), checkpoint and policy specs (JSON), benchmark CLI -->
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>

  <!-- ROS layer: bags, messages, tf, images; roscpp for the nodes only -->
  <depend>geometry_msgs</depend>
  <depend>oril_episodes</depend>
  <depend>oril_msgs</depend>
  <depend>oril_recorder</depend>
  <depend>rosbag_storage</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <!-- jaco_driver_bridge: the finger action's client -->
  <build_depend>actionlib</build_depend>
  <exec_depend>actionlib</exec_depend>
  <!-- policy node: diagnostics, enable service -->
  <depend>actionlib_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>std_srvs</depend>
  <depend>topic_tools</depend>
  <depend>libopencv-dev</depend>

  <!-- plot_training -->
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- eager_update_benchmark: the eager-PyTorch baseline -->
  <exec_depend>python3-torch</exec_depend>

  <test_depend>rosunit</test_depend>
  <!-- policy node rostests: the simulator, launched by the test files -->
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>oril_sim_bridge</test_depend>
</package>
