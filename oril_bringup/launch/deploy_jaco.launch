<!-- A policy driving a real Jaco 2 (j2n6s300) through the kinova-ros driver:
       roslaunch oril_bringup deploy_jaco.launch policy:=/data/jaco_run/policy
     Nothing moves at start: the policy node and the bridge both start
     disabled. The policy node (deploy.launch, timer mode) reads the topics
     its dataset.yaml names (dataset_real_jaco.yaml: the driver's
     j2n6s300_driver/out/joint_state, the camera) and publishes `command`;
     jaco_driver_bridge takes commands from the policy node only, clamps
     them to the driver's speed limits, stops any step that would leave the
     joint limits, the workspace box or the table plane, and re-sends them
     to j2n6s300_driver/in/joint_velocity in deg/s at 100 Hz. Any fault
     latches zeros (and calls in/stop) until it is enabled again.
     Limits: config/deploy_jaco.yaml. To move (policy first, then the arm):
       rosservice call /policy_node/enable true
       rosservice call /jaco_driver_bridge/enable true     (calls in/start)
     Stop switches (either one; the bridge's calls the driver's in/stop):
       rosservice call /jaco_driver_bridge/enable false
       rosservice call /policy_node/enable false
     Hold to run: deadman:=joy (button deadman_button of /joy held).
     Dry run first: bridge:=false, then `rostopic echo /command`. -->
<launch>
  <arg name="policy" doc="policy artifact folder (policy/ in the training output_dir)"/>
  <arg name="rate" default="20.0" doc="policy rate [Hz]"/>
  <arg name="driver" default="j2n6s300_driver" doc="namespace of the kinova-ros driver's topics and services"/>
  <arg name="joint_prefix" default="j2n6s300" doc="prefix of the driver's joint names"/>
  <arg name="command_timeout" default="0.15" doc="[s] a policy command older than this gives zeros and latches a fault (keep it above one policy period)"/>
  <arg name="bridge" default="true" doc="false: the policy runs, nothing reaches the driver (dry run)"/>
  <arg name="config" default="$(find oril_bringup)/config/deploy_jaco.yaml" doc="both nodes' parameters (limits, timeouts), one section per node"/>
  <arg name="deadman" default="none" doc="none | joy (hold a sensor_msgs/Joy button) | heartbeat (any message on deadman_topic)"/>
  <arg name="deadman_topic" default="joy" doc="the deadman's topic"/>
  <arg name="deadman_button" default="4" doc="joy: the button to hold (index in Joy.buttons)"/>
  <arg name="output" default="screen" doc="screen | log"/>

  <rosparam command="load" file="$(arg config)"/>
  <include file="$(find oril_bringup)/launch/deploy.launch">
    <arg name="policy" value="$(arg policy)"/>
    <arg name="trigger" value="timer"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="config" value=""/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node if="$(arg bridge)" pkg="oril_learning" type="jaco_driver_bridge"
        name="jaco_driver_bridge" output="$(arg output)" required="true">
    <param name="driver" value="$(arg driver)"/>
    <param name="joint_prefix" value="$(arg joint_prefix)"/>
    <param name="command_timeout" value="$(arg command_timeout)"/>
    <param name="deadman/type" value="$(arg deadman)"/>
    <param name="deadman/topic" value="$(arg deadman_topic)"/>
    <param name="deadman/button" value="$(arg deadman_button)"/>
  </node>
</launch>
