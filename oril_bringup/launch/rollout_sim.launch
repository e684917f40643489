<!-- Rollouts of a deployed policy in simulation, recorded like any other
     episode: evaluate.launch (the simulator in lockstep, the policy node, the
     episode runner) beside the recorder. Each rollout becomes
     <dir>/<episode_id>.bag + .yaml with EpisodeEvent.source `source` and the
     simulator's outcome; the flywheel (scripts/flywheel) records each
     round's new data with it. The simulated twin of rollout_jaco.launch.
       roslaunch oril_bringup rollout_sim.launch policy:=/tmp/run/policy \
         dir:=/tmp/flywheel/data/bags source:=policy/round_1 episodes:=100 -->
<launch>
  <arg name="policy" doc="policy artifact folder (policy/ in the training output_dir)"/>
  <arg name="dir" doc="directory of the rollouts' episode bags"/>
  <arg name="source" default="policy/deployed" doc="EpisodeEvent.source of the rollouts, e.g. policy/round_1"/>
  <arg name="task" default="lift" doc="reach, lift, slide, box, insertion, stack"/>
  <arg name="episodes" default="10" doc="rollouts to run"/>
  <arg name="base_seed" default="200000" doc="Rollout i uses seed base_seed + i; keep it apart from the dataset's and the evaluation's seeds."/>
  <arg name="episode_length" default="150" doc="Control steps per episode (0.05 s each)."/>
  <arg name="deterministic" default="true" doc="Mode of the most likely mixture component (false: sample actions)."/>
  <arg name="topics" default="[joint_states, object_poses, command, task_status, /tf, /tf_static]" doc="Recorded topics (record.launch); the same as the dataset's."/>
  <arg name="side_camera" default="false" doc="true: the simulator adds its second camera (side_camera/image_raw)."/>
  <arg name="report_dir" default="" doc="Optional evaluation report of the rollouts (episodes.csv, summary.json)."/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <include file="$(find oril_bringup)/launch/record.launch">
    <arg name="dir" value="$(arg dir)"/>
    <arg name="topics" value="$(arg topics)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find oril_bringup)/launch/evaluate.launch">
    <arg name="policy" value="$(arg policy)"/>
    <arg name="source" value="$(arg source)"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="base_seed" value="$(arg base_seed)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="deterministic" value="$(arg deterministic)"/>
    <arg name="side_camera" value="$(arg side_camera)"/>
    <arg name="report_dir" value="$(arg report_dir)"/>
    <arg name="wait_for_recorder" value="/recorder"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <!-- After the include: as demo.launch, the recorder's subscriptions
       connect before the first reset, and it closes the last bag before
       the runner shuts the launch down. -->
  <param name="/episode_runner/start_delay" value="1.0"/>
  <param name="/episode_runner/shutdown_delay" value="1.5"/>
</launch>
