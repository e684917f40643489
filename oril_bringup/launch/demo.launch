<!-- The data-generation stage of the demo (scripts/run_demo): the recorder,
     the simulator with its scripted agent, and the episode runner with the
     dataset mix of sim_runner.yaml. The runner waits for the recorder to
     subscribe before the first episode and shuts the launch down after the
     last END (giving the recorder time to close the last bag).
       roslaunch oril_bringup demo.launch dir:=/tmp/oril_demo/data/bags episodes:=40
     Every episode becomes <dir>/<episode_id>.bag + .yaml (oril_recorder). -->
<launch>
  <arg name="dir" doc="folder of the recorded episode bags"/>
  <arg name="task" default="lift" doc="reach, lift, slide, box, insertion or stack"/>
  <arg name="episodes" default="40" doc="episodes to simulate and record"/>
  <arg name="base_seed" default="0" doc="Episode i uses seed base_seed + i."/>
  <arg name="episode_length" default="150" doc="Control steps per episode (0.05 s each)."/>
  <arg name="topics" default="[joint_states, object_poses, command, task_status, /tf, /tf_static]" doc="Recorded topics; the demo learns from state, so no camera by default."/>
  <arg name="report_dir" default="" doc="Optional evaluation report of the generated episodes (ground truth per source)."/>
  <arg name="side_camera" default="false" doc="true: the simulator adds its second camera (side_camera/image_raw, for two-camera datasets such as dataset_sim_two_cameras.yaml); false: bridge_config decides (none by default)."/>
  <arg name="runner_config" default="$(find oril_bringup)/config/sim_runner.yaml" doc="episode runner parameters (YAML: the mix of sources, delays)"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <include file="$(find oril_bringup)/launch/record.launch">
    <arg name="dir" value="$(arg dir)"/>
    <arg name="topics" value="$(arg topics)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find oril_bringup)/launch/sim.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="lockstep"/>
    <arg name="runner" value="true"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="base_seed" value="$(arg base_seed)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="side_camera" value="$(arg side_camera)"/>
  </include>
  <!-- After the include: these override the runner's preset. -->
  <!-- No START before the recorder listens on every recorded topic and the
       scripted agent's command reaches the simulator. -->
  <param name="/episode_runner/wait_for_recorder" value="/recorder"/>
  <rosparam param="/episode_runner/wait_for_actors">[/scripted_agent]</rosparam>
  <!-- [s, wall]: the recorder's subscriptions connect; its postroll (0.5 s) passes. -->
  <param name="/episode_runner/start_delay" value="1.0"/>
  <param name="/episode_runner/shutdown_delay" value="1.5"/>
  <param name="/episode_runner/report_dir" value="$(arg report_dir)"/>
</launch>
