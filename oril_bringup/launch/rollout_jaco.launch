<!-- Rollouts of a deployed policy on a real Jaco 2, with the operator's
     outcome per episode, recorded like any other episode:
       roslaunch oril_bringup rollout_jaco.launch policy:=/data/jaco_run/policy \
         dir:=/data/jaco/rollouts report_dir:=/data/jaco/eval episodes:=10
     Nothing moves until the operator starts an episode (joystick start
     button, or rosrun oril_recorder episode_ctl start): the rollout runner
     publishes START, then enables the policy node and the bridge. It ends
     on the success or failure button (or episode_ctl end -\-outcome ...):
     the bridge and the policy are disabled, END is published with the
     outcome, and the arm goes home (in/home_arm) for the next episode. The
     discard button ends and discards the running episode (else the last
     one). After `max_duration` seconds the arm stops and waits for the
     outcome. <report_dir>/episodes.csv and summary.json are those of the
     simulated evaluation (success from the operator; no return: a real arm
     has no ground-truth reward) and are rewritten after every episode. The
     bridge's limits, deadman and faults hold throughout (deploy_jaco.launch). -->
<launch>
  <arg name="policy" doc="policy artifact folder (policy/ in the training output_dir)"/>
  <arg name="dir" doc="directory of the rollouts' episode bags"/>
  <arg name="report_dir" doc="where episodes.csv and summary.json go"/>
  <arg name="episodes" default="10" doc="rollouts to run; 0 = until stopped"/>
  <arg name="max_duration" default="30" doc="[s] the arm stops after this long in an episode (0 = no limit)"/>
  <arg name="source" default="policy/deployed" doc="EpisodeEvent.source of the rollouts, e.g. policy/oril_round_1"/>
  <arg name="task" default="" doc="task name of the episodes"/>
  <arg name="driver" default="j2n6s300_driver" doc="namespace of the kinova-ros driver"/>
  <arg name="camera" default="camera/color" doc="namespace of the camera's topics"/>
  <arg name="deadman" default="none" doc="none | joy | heartbeat (deploy_jaco.launch)"/>
  <arg name="deadman_button" default="4" doc="joy: the button to hold (4: LB on an Xbox pad)"/>
  <arg name="joystick" default="joy" doc="sensor_msgs/Joy topic of the episode buttons; empty = none"/>
  <arg name="start_button" default="7" doc="Joy.buttons index that starts a rollout (7: Start)"/>
  <arg name="success_button" default="0" doc="... ends it as a success (0: A)"/>
  <arg name="failure_button" default="1" doc="... ends it as a failure (1: B)"/>
  <arg name="discard_button" default="3" doc="... discards it (3: Y)"/>
  <arg name="output" default="screen" doc="screen | log"/>

  <include file="$(find oril_bringup)/launch/deploy_jaco.launch">
    <arg name="policy" value="$(arg policy)"/>
    <arg name="driver" value="$(arg driver)"/>
    <arg name="deadman" value="$(arg deadman)"/>
    <arg name="deadman_topic" value="$(arg joystick)"/>
    <arg name="deadman_button" value="$(arg deadman_button)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find oril_bringup)/launch/record_jaco.launch">
    <arg name="dir" value="$(arg dir)"/>
    <arg name="driver" value="$(arg driver)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="operator" value="false"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node pkg="oril_recorder" type="episode_operator" name="rollout_runner"
        output="$(arg output)" required="true">
    <param name="dir" value="$(arg dir)"/>
    <param name="source" value="$(arg source)"/>
    <param name="task" value="$(arg task)"/>
    <param name="id_prefix" value="rollout"/>
    <param name="wait_for_recorder" value="/recorder"/>
    <rosparam param="wait_for_actors">[/policy_node]</rosparam>
    <rosparam param="motion_services">[/policy_node/enable, /jaco_driver_bridge/enable]</rosparam>
    <param name="driver" value="$(arg driver)"/>
    <param name="report_dir" value="$(arg report_dir)"/>
    <param name="report_label" value="$(arg source)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="max_duration" value="$(arg max_duration)"/>
    <param name="joystick/topic" value="$(arg joystick)"/>
    <param name="joystick/start" value="$(arg start_button)"/>
    <param name="joystick/success" value="$(arg success_button)"/>
    <param name="joystick/failure" value="$(arg failure_button)"/>
    <param name="joystick/discard" value="$(arg discard_button)"/>
  </node>
</launch>
