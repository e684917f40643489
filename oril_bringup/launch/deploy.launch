<!-- The policy node on live topics:
       roslaunch oril_bringup deploy.launch policy:=/data/run1/policy
       roslaunch oril_bringup deploy.launch policy:=... trigger:=observation   (lockstep simulator)
     Subscribes (relative, in `ns`): the topics the policy's dataset.yaml
     names (joint_states, object_poses, camera/image_raw, /tf ...);
     publishes `command` (oril_msgs/ActionCommand); service ~enable
     (std_srvs/SetBool); /diagnostics. Parameters: config/deploy.yaml. -->
<launch>
  <!-- Policy artifact directory (<training output_dir>/policy). -->
  <arg name="policy"/>
  <!-- timer (real robot, real-time sim) | observation (lockstep sim, bags) -->
  <arg name="trigger" default="timer"/>
  <!-- Control rate [Hz]. -->
  <arg name="rate" default="20.0"/>
  <!-- true: mode of the most likely component; false: sampled. -->
  <arg name="deterministic" default="true"/>
  <!-- Namespace of the robot's topics. -->
  <arg name="ns" default="/"/>
  <!-- tf_prefix of the robot's frames on the shared /tf ("" = none), e.g.
       ns:=robot_1 frame_prefix:=robot_1 for a robot of
       record_multi_robot.launch. -->
  <arg name="frame_prefix" default=""/>
  <!-- Topic the commands go to (relative to ns), e.g. policy_command when
       replaying a bag that holds the recorded command. -->
  <arg name="command" default="command"/>
  <arg name="config" default="$(find oril_bringup)/config/deploy.yaml"/>
  <arg name="output" default="screen"/>

  <group ns="$(arg ns)">
    <node pkg="oril_learning" type="policy_node" name="policy_node" output="$(arg output)" required="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="policy" value="$(arg policy)"/>
      <param name="trigger" value="$(arg trigger)"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="deterministic" value="$(arg deterministic)"/>
      <param name="frame_prefix" type="str" value="$(arg frame_prefix)"/>
      <remap from="command" to="$(arg command)"/>
    </node>
  </group>
</launch>
