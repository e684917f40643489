<!-- A policy driving a real Jaco 2 (j2n6s300) through the kinova-ros driver:
       roslaunch oril_bringup deploy_jaco.launch policy:=/data/jaco_run/policy
     The policy node (deploy.launch, timer mode) reads the topics its
     dataset.yaml names (dataset_real_jaco.yaml: the driver's
     j2n6s300_driver/out/joint_state, the camera) and publishes `command`;
     jaco_driver_bridge re-sends it to j2n6s300_driver/in/joint_velocity in
     deg/s at 100 Hz, zeros when the policy is stale or disabled, and moves
     the fingers through finger-position goals. Stop switches (either one):
       rosservice call /jaco_driver_bridge/enable false
       rosservice call /policy_node/enable false
     Dry run first: bridge:=false, then `rostopic echo /command`. -->
<launch>
  <arg name="policy" doc="policy artifact folder (policy/ in the training output_dir)"/>
  <arg name="rate" default="20.0" doc="policy rate [Hz]"/>
  <arg name="driver" default="j2n6s300_driver" doc="namespace of the kinova-ros driver's topics"/>
  <arg name="joint_prefix" default="j2n6s300" doc="prefix of the driver's joint names"/>
  <arg name="command_timeout" default="0.15" doc="[s] a policy command older than this gives zeros (keep it above one policy period)"/>
  <arg name="bridge" default="true" doc="false: the policy runs, nothing reaches the driver (dry run)"/>
  <arg name="config" default="$(find oril_bringup)/config/deploy.yaml" doc="policy node safety parameters"/>
  <arg name="output" default="screen" doc="screen | log"/>

  <include file="$(find oril_bringup)/launch/deploy.launch">
    <arg name="policy" value="$(arg policy)"/>
    <arg name="trigger" value="timer"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node if="$(arg bridge)" pkg="oril_learning" type="jaco_driver_bridge"
        name="jaco_driver_bridge" output="$(arg output)" required="true">
    <param name="driver" value="$(arg driver)"/>
    <param name="joint_prefix" value="$(arg joint_prefix)"/>
    <param name="command_timeout" value="$(arg command_timeout)"/>
  </node>
</launch>
