<!-- The policy node on live topics:
       roslaunch oril_bringup deploy.launch policy:=/data/run1/policy
       roslaunch oril_bringup deploy.launch policy:=... trigger:=observation   (lockstep simulator)
     Subscribes (relative, in `ns`): the topics the policy's dataset.yaml
     names (joint_states, object_poses, camera/image_raw, /tf ...);
     publishes `command` (oril_msgs/ActionCommand); service ~enable
     (std_srvs/SetBool); /diagnostics. Parameters: config/deploy.yaml. -->
<launch>
  <arg name="policy" doc="Policy artifact directory (&lt;training output_dir&gt;/policy)."/>
  <arg name="trigger" default="timer" doc="timer (real robot, real-time sim) | observation (lockstep sim, bags)"/>
  <arg name="rate" default="20.0" doc="Control rate [Hz]."/>
  <arg name="deterministic" default="true" doc="true: mode of the most likely component; false: sampled."/>
  <arg name="ns" default="/" doc="Namespace of the robot's topics."/>
  <arg name="frame_prefix" default="" doc="tf_prefix of the robot's frames on the shared /tf (empty = none), e.g. ns:=robot_1 frame_prefix:=robot_1 for a robot of record_multi_robot.launch."/>
  <arg name="command" default="command" doc="Topic the commands go to (relative to ns), e.g. policy_command when replaying a bag that holds the recorded command."/>
  <arg name="config" default="$(find oril_bringup)/config/deploy.yaml" doc="policy node parameters (safety limits, timeouts): YAML; empty = set by the including launch (deploy_jaco.launch)"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <group ns="$(arg ns)">
    <node pkg="oril_learning" type="policy_node" name="policy_node" output="$(arg output)" required="true">
      <rosparam if="$(eval arg('config') != '')" command="load" file="$(arg config)"/>
      <param name="policy" value="$(arg policy)"/>
      <param name="trigger" value="$(arg trigger)"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="deterministic" value="$(arg deterministic)"/>
      <param name="frame_prefix" type="str" value="$(arg frame_prefix)"/>
      <remap from="command" to="$(arg command)"/>
    </node>
  </group>
</launch>
