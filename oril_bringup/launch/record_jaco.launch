<!-- Records a real Jaco 2 (j2n6s300, kinova-ros driver) and its camera,
     one bag per episode, cut by the episode operator:
       roslaunch oril_bringup record_jaco.launch dir:=/data/jaco/teleop
       rosrun oril_recorder episode_ctl start      (then: episode_ctl end, with
       its outcome option: success, failure or unknown; oril_recorder/README.md)
     The topics are the ones dataset_real_jaco.yaml reads (the driver's
     joint state, tool pose and velocity commands, the finger goals, the
     camera, tf) beside the policy's `command` when a policy drives. Wall
     clock (no simulator). Episodes get the source `source` (teleop, a
     script, policy/<name>), which datasets select by. -->
<launch>
  <arg name="dir" doc="directory of the episode bags (&lt;dir&gt;/&lt;episode_id&gt;.bag + .yaml)"/>
  <arg name="driver" default="j2n6s300_driver" doc="namespace of the kinova-ros driver's topics"/>
  <arg name="camera" default="camera/color" doc="namespace of the camera's image_raw/compressed and camera_info"/>
  <arg name="source" default="teleop" doc="who acts in these episodes (EpisodeEvent.source): teleop, scripted/..., policy/..."/>
  <arg name="task" default="" doc="task name of the episodes (EpisodeEvent.task)"/>
  <arg name="lz4" default="false" doc="lz4 chunk compression"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <include file="$(find oril_bringup)/launch/record.launch">
    <arg name="dir" value="$(arg dir)"/>
    <arg name="use_sim_time" value="false"/>
    <arg name="topics" value="[$(arg driver)/out/joint_state, $(arg driver)/out/tool_pose, $(arg driver)/in/joint_velocity, $(arg driver)/fingers_action/finger_positions/goal, $(arg camera)/image_raw/compressed, $(arg camera)/camera_info, command, /tf, /tf_static]"/>
    <arg name="lz4" value="$(arg lz4)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node pkg="oril_recorder" type="episode_operator" name="episode_operator" output="$(arg output)">
    <param name="dir" value="$(arg dir)"/>
    <param name="source" value="$(arg source)"/>
    <param name="task" value="$(arg task)"/>
    <param name="id_prefix" value="jaco"/>
    <param name="wait_for_recorder" value="/recorder"/>
  </node>
</launch>
