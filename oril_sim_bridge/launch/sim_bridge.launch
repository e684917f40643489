<!-- The bridge, a scripted agent and (optionally) the episode runner. -->
<launch>
  <arg name="task" default="reach" doc="reach, lift, slide, box, insertion or stack"/>
  <arg name="mode" default="lockstep" doc="lockstep (waits for each command) or realtime (20 Hz wall clock)"/>
  <arg name="use_sim_time" default="false" doc="take time from /clock (the simulator publishes it)"/>
  <arg name="agent" default="true" doc="start the scripted agent (false: another node sends command)"/>
  <arg name="runner" default="false" doc="start the episode runner (seeded episodes of a mix of sources)"/>
  <arg name="episodes" default="10" doc="episodes to run"/>
  <arg name="base_seed" default="0" doc="episode i uses seed base_seed + i"/>
  <arg name="episode_length" default="400" doc="control steps per episode (0.05 s each)"/>
  <arg name="source" default="scripted/expert" doc="who acts: EpisodeEvent.source of the episodes (scripted/expert, policy/&lt;name&gt;)"/>
  <arg name="bridge_config" default="" doc="simulator parameters (YAML; empty = the node's defaults, which oril_bringup/config/sim.yaml lists)"/>
  <arg name="side_camera" default="false" doc="true: the simulator adds its second camera (side_camera/image_raw, for two-camera datasets such as dataset_sim_two_cameras.yaml); false: bridge_config decides (none by default)."/>
  <arg name="runner_config" default="$(find oril_sim_bridge)/config/runner.yaml" doc="episode runner parameters (YAML: the mix of sources, delays)"/>
  <arg name="wait_for_recorder" default="" doc="The runner starts no episode before this recorder listens on every topic it records (empty = record nothing, start at once) and before the scripted agent's command reaches the bridge."/>

  <arg name="robot_state_publisher" default="false" doc="true: robot_state_publisher publishes the arm's frames from robot_description and joint_states (as on the real arm); false: the bridge publishes them from MuJoCo each step (exact for every step at any rate: robot_state_publisher's joint_states queue of 1 drops steps when the machine is loaded)."/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <!-- The simulated arm's URDF, written from the MJCF (rviz's RobotModel). -->
  <param name="robot_description" command="rosrun oril_sim_bridge arm_urdf"/>
  <node if="$(arg robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <!-- Every joint_states message, at any control rate. -->
    <param name="publish_frequency" value="10000"/>
  </node>
  <node pkg="oril_sim_bridge" type="sim_bridge_node" name="sim_bridge" output="screen" required="true">
    <rosparam if="$(eval bridge_config != '')" command="load" file="$(arg bridge_config)"/>
    <param if="$(arg side_camera)" name="side_camera" value="true"/>
    <param name="task" value="$(arg task)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="source" value="$(arg source)"/>
    <param name="episode_length" value="$(arg episode_length)"/>
    <!-- With the runner, episodes start on its resets; alone, at launch. -->
    <param name="start_on_launch" value="$(eval not arg('runner'))"/>
    <param name="publish_arm_tf" value="$(eval not arg('robot_state_publisher'))"/>
    <param name="auto_reset" value="$(eval not arg('runner'))"/>
  </node>
  <node if="$(arg agent)" pkg="oril_sim_bridge" type="scripted_agent_node" name="scripted_agent" output="screen"/>
  <node if="$(arg runner)" pkg="oril_sim_bridge" type="episode_runner_node" name="episode_runner" output="screen" required="true">
    <rosparam command="load" file="$(arg runner_config)"/>
    <param name="task" value="$(arg task)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="base_seed" value="$(arg base_seed)"/>
    <param name="episode_length" value="$(arg episode_length)"/>
    <param name="wait_for_recorder" value="$(arg wait_for_recorder)"/>
    <rosparam if="$(arg agent)" param="wait_for_actors">[/scripted_agent]</rosparam>
  </node>
</launch>
