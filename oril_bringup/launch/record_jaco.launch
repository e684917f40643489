<!-- Records a real Jaco 2 (j2n6s300, kinova-ros driver) and its camera,
     one bag per episode, cut by the episode operator:
       roslaunch oril_bringup record_jaco.launch dir:=/data/jaco/teleop
     Episodes from a joystick (joy_node on /joy; the buttons are args):
     start, end as success, end as failure, discard (the running episode,
     else the last one ended; labelled in <dir>/labels.yaml, no bag is
     rewritten). Or from a terminal: rosrun oril_recorder episode_ctl
     start | end -\-outcome success | discard. After every END the arm goes
     home (the driver's in/home_arm; home:=false to keep it where it is).
     The topics are the ones dataset_real_jaco.yaml reads (the driver's
     joint state, tool pose and velocity commands, the finger goals, the
     camera, tf) beside the policy's `command` when a policy drives. Wall
     clock (no simulator). Episodes get the source `source` (teleop, a
     script, policy/<name>), which datasets select by. Label them later
     with rosrun oril_recorder oril_dataset label. -->
<launch>
  <arg name="dir" doc="directory of the episode bags (&lt;dir&gt;/&lt;episode_id&gt;.bag + .yaml)"/>
  <arg name="driver" default="j2n6s300_driver" doc="namespace of the kinova-ros driver's topics"/>
  <arg name="camera" default="camera/color" doc="namespace of the camera's image_raw/compressed and camera_info"/>
  <arg name="source" default="teleop" doc="who acts in these episodes (EpisodeEvent.source): teleop, scripted/..., policy/..."/>
  <arg name="task" default="" doc="task name of the episodes (EpisodeEvent.task)"/>
  <arg name="lz4" default="false" doc="lz4 chunk compression"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>
  <arg name="operator" default="true" doc="false: no episode operator (rollout_jaco.launch runs its own)"/>
  <arg name="home" default="true" doc="send the arm home (driver's in/home_arm) after every END"/>
  <arg name="joystick" default="joy" doc="sensor_msgs/Joy topic of the episode buttons; empty = none"/>
  <arg name="start_button" default="7" doc="Joy.buttons index that starts an episode (7: Start on an Xbox pad)"/>
  <arg name="success_button" default="0" doc="... ends it as a success (0: A)"/>
  <arg name="failure_button" default="1" doc="... ends it as a failure (1: B)"/>
  <arg name="discard_button" default="3" doc="... discards it (3: Y)"/>

  <include file="$(find oril_bringup)/launch/record.launch">
    <arg name="dir" value="$(arg dir)"/>
    <arg name="use_sim_time" value="false"/>
    <arg name="topics" value="[$(arg driver)/out/joint_state, $(arg driver)/out/tool_pose, $(arg driver)/in/joint_velocity, $(arg driver)/fingers_action/finger_positions/goal, $(arg camera)/image_raw/compressed, $(arg camera)/camera_info, command, /tf, /tf_static]"/>
    <arg name="lz4" value="$(arg lz4)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node if="$(arg operator)" pkg="oril_recorder" type="episode_operator"
        name="episode_operator" output="$(arg output)">
    <param name="dir" value="$(arg dir)"/>
    <param name="source" value="$(arg source)"/>
    <param name="task" value="$(arg task)"/>
    <param name="id_prefix" value="jaco"/>
    <param name="wait_for_recorder" value="/recorder"/>
    <param name="driver" value="$(arg driver)" if="$(arg home)"/>
    <param name="joystick/topic" value="$(arg joystick)"/>
    <param name="joystick/start" value="$(arg start_button)"/>
    <param name="joystick/success" value="$(arg success_button)"/>
    <param name="joystick/failure" value="$(arg failure_button)"/>
    <param name="joystick/discard" value="$(arg discard_button)"/>
  </node>
</launch>
