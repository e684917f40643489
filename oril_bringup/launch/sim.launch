<!-- The simulated Jaco arm + camera, a scripted agent, and optionally the
     episode runner that generates a dataset's episodes.
       roslaunch oril_bringup sim.launch task:=insertion mode:=lockstep
       roslaunch oril_bringup sim.launch task:=lift mode:=realtime
       roslaunch oril_bringup sim.launch task:=box runner:=true episodes:=100
     Topics (relative, remappable): camera/image_raw, camera/camera_info,
     joint_states, object_poses, task_status, episode, command (in);
     service reset_episode; /tf (the arm's joints, object, goal) and
     /tf_static (world -> base_link, tool_frame, camera, basket);
     robot_description (the arm's URDF); /clock when use_sim_time.
       roslaunch oril_bringup sim.launch mode:=realtime rviz:=true -->
<launch>
  <arg name="task" default="reach" doc="reach, lift, slide, box, insertion, stack"/>
  <arg name="mode" default="lockstep" doc="lockstep | realtime"/>
  <arg name="use_sim_time" default="true" doc="Stamps from the simulated clock (published on /clock)."/>
  <arg name="agent" default="true" doc="The scripted agent answers episodes whose source is scripted/*."/>
  <arg name="source" default="scripted/expert" doc="Source of the episodes started without the runner."/>
  <arg name="runner" default="false" doc="The runner drives `episodes` episodes with the mix of sim_runner.yaml."/>
  <arg name="episodes" default="10" doc="episodes to run"/>
  <arg name="base_seed" default="0" doc="episode i uses seed base_seed + i"/>
  <arg name="episode_length" default="400" doc="Control steps per episode (20 s at 20 Hz)."/>
  <arg name="bridge_config" default="$(find oril_bringup)/config/sim.yaml" doc="simulator parameters (YAML)"/>
  <arg name="side_camera" default="false" doc="true: the simulator adds its second camera (side_camera/image_raw, for two-camera datasets such as dataset_sim_two_cameras.yaml); false: bridge_config decides (none by default)."/>
  <arg name="runner_config" default="$(find oril_bringup)/config/sim_runner.yaml" doc="episode runner parameters (YAML: the mix of sources, delays)"/>
  <arg name="robot_state_publisher" default="false" doc="true: robot_state_publisher publishes the arm's frames from the URDF and joint_states (as on the real arm); false: the simulator publishes them, exact for every step at any rate."/>
  <arg name="rviz" default="false" doc="Start rviz showing the arm, the camera image and the object and goal frames (needs Debian's rviz and a display)."/>
  <arg name="wait_for_recorder" default="/recorder" doc="With the runner: the recorder it waits for before the first episode (record.launch's /recorder; empty = no recording, start at once)."/>

  <include file="$(find oril_sim_bridge)/launch/sim_bridge.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="agent" value="$(arg agent)"/>
    <arg name="source" value="$(arg source)"/>
    <arg name="runner" value="$(arg runner)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="base_seed" value="$(arg base_seed)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="bridge_config" value="$(arg bridge_config)"/>
    <arg name="side_camera" value="$(arg side_camera)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="wait_for_recorder" value="$(arg wait_for_recorder)"/>
    <arg name="robot_state_publisher" value="$(arg robot_state_publisher)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find oril_bringup)/config/sim.rviz"/>
</launch>
