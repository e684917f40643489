<!-- Multi-robot recording: up to 4 simulated robots, each in its own
     namespace (/robot_1 .. /robot_<robots>) with its own seed range, and ONE
     recorder writing every robot's episodes into one dataset directory:
       roslaunch oril_bringup record_multi_robot.launch dir:=/data/multi robots:=2 episodes:=50
     Robot k runs seeds base_seed + (k-1) * seed_stride + [0, episodes).
     Bags are <dir>/robot_<k>_<task>_<run>_<index>_s<seed>.bag; every summary
     YAML has `robot: robot_<k>`. tf: one /tf, frames prefixed by the robot id
     (robot_1/base_link). Clock: no /clock, use_sim_time false (the
     simulators step independently, so stamps are the wall clock). -->
<launch>
  <arg name="dir" doc="Directory of the episode bags and summaries, shared by all robots."/>
  <arg name="robots" default="2" doc="Number of robots, 1..4."/>
  <arg name="task" default="reach" doc="reach, lift, slide, box, insertion or stack"/>
  <arg name="mode" default="lockstep" doc="lockstep | realtime"/>
  <arg name="episodes" default="10" doc="Episodes per robot."/>
  <arg name="episode_length" default="400" doc="control steps per episode (0.05 s each)"/>
  <arg name="base_seed" default="0" doc="episode i uses seed base_seed + i"/>
  <arg name="total_step_rate" default="800" doc="lockstep: control steps per wall second of ALL robots together, shared equally (0 = each as fast as its agent answers). One recorder keeps up with about 1000 simulator steps/s (64x64 images); beyond, END events fall behind the data and episodes come out incomplete."/>
  <arg name="seed_stride" default="100000" doc="Seeds between the first episodes of two consecutive robots."/>
  <arg name="topics" default="[camera/image_raw, camera/camera_info, joint_states, object_poses, command, task_status, /tf, /tf_static]" doc="Recorded per robot (relative) or shared (absolute, tf filed by frame prefix); the episode topic is always added."/>
  <arg name="lz4" default="false" doc="lz4 chunk compression of the bags"/>
  <arg name="shutdown_when_done" default="true" doc="end the launch when every runner is done"/>
  <arg name="runner_config" default="$(find oril_bringup)/config/sim_runner.yaml" doc="episode runner parameters (YAML: the mix of sources, delays)"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <param name="/use_sim_time" value="false"/>

  <include file="$(find oril_recorder)/launch/recorder.launch">
    <arg name="dir" value="$(arg dir)"/>
    <arg name="topics" value="$(arg topics)"/>
    <arg name="robots" value="$(eval str(['robot_%d' % k for k in range(1, int(arg('robots')) + 1)]))"/>
    <arg name="lz4" value="$(arg lz4)"/>
    <arg name="output" value="$(arg output)"/>
    <!-- Wall-clock stamps of lockstep simulators have no period (a robot
         pauses whenever its agent or the recorder is slow): no coverage
         rule; loss is still counted (drops, header.seq, the pre-roll). -->
    <arg name="check_coverage" value="false"/>
  </include>

  <include if="$(eval int(arg('robots')) >= 1)" file="$(find oril_bringup)/launch/sim_robot.launch">
    <arg name="robot" value="robot_1"/>
    <arg name="base_seed" value="$(eval int(arg('base_seed')) + 0 * int(arg('seed_stride')))"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="max_step_rate" value="$(eval float(arg('total_step_rate')) / int(arg('robots')))"/>
    <arg name="shutdown_when_done" value="$(arg shutdown_when_done)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include if="$(eval int(arg('robots')) >= 2)" file="$(find oril_bringup)/launch/sim_robot.launch">
    <arg name="robot" value="robot_2"/>
    <arg name="base_seed" value="$(eval int(arg('base_seed')) + 1 * int(arg('seed_stride')))"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="max_step_rate" value="$(eval float(arg('total_step_rate')) / int(arg('robots')))"/>
    <arg name="shutdown_when_done" value="$(arg shutdown_when_done)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include if="$(eval int(arg('robots')) >= 3)" file="$(find oril_bringup)/launch/sim_robot.launch">
    <arg name="robot" value="robot_3"/>
    <arg name="base_seed" value="$(eval int(arg('base_seed')) + 2 * int(arg('seed_stride')))"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="max_step_rate" value="$(eval float(arg('total_step_rate')) / int(arg('robots')))"/>
    <arg name="shutdown_when_done" value="$(arg shutdown_when_done)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include if="$(eval int(arg('robots')) >= 4)" file="$(find oril_bringup)/launch/sim_robot.launch">
    <arg name="robot" value="robot_4"/>
    <arg name="base_seed" value="$(eval int(arg('base_seed')) + 3 * int(arg('seed_stride')))"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="max_step_rate" value="$(eval float(arg('total_step_rate')) / int(arg('robots')))"/>
    <arg name="shutdown_when_done" value="$(arg shutdown_when_done)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
