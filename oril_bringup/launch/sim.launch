<!-- The simulated Jaco arm + camera, a scripted agent, and optionally the
     episode runner that generates a dataset's episodes.
       roslaunch oril_bringup sim.launch task:=insertion mode:=lockstep
       roslaunch oril_bringup sim.launch task:=lift mode:=realtime
       roslaunch oril_bringup sim.launch task:=box runner:=true episodes:=100
     Topics (relative, remappable): camera/image_raw, camera/camera_info,
     joint_states, object_poses, task_status, episode, command (in);
     service reset_episode; tf; /clock when use_sim_time. -->
<launch>
  <!-- reach, lift, slide, box, insertion, stack -->
  <arg name="task" default="reach"/>
  <!-- lockstep | realtime -->
  <arg name="mode" default="lockstep"/>
  <!-- Stamps from the simulated clock (published on /clock). -->
  <arg name="use_sim_time" default="true"/>
  <!-- The scripted agent answers episodes whose source is scripted/*. -->
  <arg name="agent" default="true"/>
  <!-- Source of the episodes started without the runner. -->
  <arg name="source" default="scripted/expert"/>
  <!-- The runner drives `episodes` episodes with the mix of sim_runner.yaml. -->
  <arg name="runner" default="false"/>
  <arg name="episodes" default="10"/>
  <arg name="base_seed" default="0"/>
  <!-- Control steps per episode (20 s at 20 Hz). -->
  <arg name="episode_length" default="400"/>
  <arg name="bridge_config" default="$(find oril_bringup)/config/sim.yaml"/>
  <arg name="runner_config" default="$(find oril_bringup)/config/sim_runner.yaml"/>
  <!-- With the runner: the recorder it waits for before the first episode
       (record.launch's /recorder; "" = no recording, start at once). -->
  <arg name="wait_for_recorder" default="/recorder"/>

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
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="wait_for_recorder" value="$(arg wait_for_recorder)"/>
  </include>
</launch>
