<!-- One simulated robot in its own namespace, for multi-robot recording
     (record_multi_robot.launch includes it once per robot): the bridge with
     tf_prefix-style frames (<robot>/base_link, ...) and episode ids
     prefixed by the robot id, the scripted agent, and the episode runner
     with this robot's seed range. Everything is relative to <robot>:
     /<robot>/joint_states, /<robot>/episode, /<robot>/reset_episode, ...
     No /clock: several lockstep simulators cannot share one clock, so
     stamps are the wall clock (use_sim_time false; see the README). -->
<launch>
  <arg name="robot" doc="Robot id: namespace, frame prefix and episode id prefix."/>
  <arg name="task" default="reach" doc="reach, lift, slide, box, insertion, stack"/>
  <arg name="mode" default="lockstep" doc="lockstep (as fast as the agent answers) | realtime (20 Hz)"/>
  <arg name="episodes" default="10" doc="Episodes of this robot; seeds base_seed .. base_seed + episodes - 1."/>
  <arg name="base_seed" default="0" doc="episode i uses seed base_seed + i"/>
  <arg name="episode_length" default="400" doc="Control steps per episode."/>
  <arg name="max_step_rate" default="0" doc="lockstep: at most this many steps per wall second (0 = unlimited)."/>
  <arg name="wait_for_recorder" default="/recorder" doc="Before its first reset the runner waits for this recorder (empty = none) to listen on every topic it records, and for the actors' commands to reach the simulator."/>
  <arg name="wait_for_actors" default="[/$(arg robot)/scripted_agent]" doc="nodes whose command must reach the bridge before the first START"/>
  <arg name="start_delay" default="1.0" doc="Wall seconds between the recorder being connected and the first reset."/>
  <arg name="reset_delay" default="0.25" doc="Wall seconds between an END and the next reset: lets the recorder file END before the next episode's first messages (wall-clock stamps)."/>
  <arg name="shutdown_when_done" default="true" doc="The runner exits when done (it is never required: the other robots go on)."/>
  <arg name="bridge_config" default="$(find oril_bringup)/config/sim.yaml" doc="simulator parameters (YAML)"/>
  <arg name="runner_config" default="$(find oril_bringup)/config/sim_runner.yaml" doc="episode runner parameters (YAML: the mix of sources, delays)"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <group ns="$(arg robot)">
    <!-- This robot's URDF, links prefixed like its tf frames. -->
    <param name="robot_description" command="rosrun oril_sim_bridge arm_urdf --frame-prefix=$(arg robot)"/>
    <node pkg="oril_sim_bridge" type="sim_bridge_node" name="sim_bridge"
          output="$(arg output)" required="true">
      <rosparam command="load" file="$(arg bridge_config)"/>
      <param name="task" value="$(arg task)"/>
      <param name="mode" value="$(arg mode)"/>
      <param name="episode_length" value="$(arg episode_length)"/>
      <param name="max_step_rate" value="$(arg max_step_rate)"/>
      <param name="frame_prefix" value="$(arg robot)"/>
      <param name="episode_id_prefix" value="$(arg robot)"/>
      <!-- Episodes start on the runner's resets. -->
      <param name="start_on_launch" value="false"/>
      <param name="auto_reset" value="false"/>
    </node>
    <node pkg="oril_sim_bridge" type="scripted_agent_node" name="scripted_agent"
          output="$(arg output)"/>
    <node pkg="oril_sim_bridge" type="episode_runner_node" name="episode_runner"
          output="$(arg output)">
      <rosparam command="load" file="$(arg runner_config)"/>
      <param name="task" value="$(arg task)"/>
      <param name="episodes" value="$(arg episodes)"/>
      <param name="base_seed" value="$(arg base_seed)"/>
      <param name="episode_length" value="$(arg episode_length)"/>
      <param name="shutdown_when_done" value="$(arg shutdown_when_done)"/>
      <param name="wait_for_recorder" value="$(arg wait_for_recorder)"/>
      <rosparam param="wait_for_actors" subst_value="true">$(arg wait_for_actors)</rosparam>
      <param name="start_delay" value="$(arg start_delay)"/>
      <param name="reset_delay" value="$(arg reset_delay)"/>
    </node>
  </group>
</launch>
