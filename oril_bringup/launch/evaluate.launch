<!-- Evaluates a policy in simulation: the simulator in lockstep, the policy
     node on its topics (answering every observation), and the episode runner
     for `episodes` seeded episodes; writes <report_dir>/episodes.csv and
     summary.json (ground-truth return, success, length per episode; mean
     +/- std) and exits when done.
       roslaunch oril_bringup evaluate.launch policy:=/tmp/run/policy name:=oril report_dir:=/tmp/run/eval
     Dry run without a learned policy (the scripted agent acts instead):
       roslaunch oril_bringup evaluate.launch policy_node:=false source:=scripted/expert report_dir:=/tmp/eval_expert -->
<launch>
  <arg name="policy" default="" doc="Policy artifact folder (&lt;train output&gt;/policy)."/>
  <arg name="name" default="policy" doc="Name of the policy in EpisodeEvent.source (policy/&lt;name&gt;) and the report."/>
  <arg name="source" default="policy/$(arg name)" doc="Who acts: policy/&lt;name&gt; (the policy node); scripted/* lets the scripted agent act."/>
  <arg name="policy_node" default="$(eval arg('source').startswith('policy/'))" doc="Start the policy node (false: another node answers `command`)."/>
  <arg name="task" default="lift" doc="reach, lift, slide, box, insertion, stack"/>
  <arg name="episodes" default="10" doc="episodes to run"/>
  <arg name="base_seed" default="100000" doc="Episode i uses seed base_seed + i; keep it apart from the training seeds."/>
  <arg name="episode_length" default="150" doc="Control steps per episode (0.05 s each)."/>
  <arg name="report_dir" default="" doc="Folder of the report; empty = log only."/>
  <arg name="deterministic" default="true" doc="Mode of the most likely mixture component (false: sample actions)."/>
  <arg name="episode_timeout" default="120" doc="Give up on an episode after this long [s, wall]."/>
  <arg name="bridge_config" default="$(find oril_bringup)/config/sim.yaml" doc="simulator parameters (YAML)"/>
  <arg name="side_camera" default="false" doc="true: the simulator adds its second camera (side_camera/image_raw, for two-camera datasets such as dataset_sim_two_cameras.yaml); false: bridge_config decides (none by default)."/>
  <arg name="runner_config" default="$(find oril_bringup)/config/evaluate.yaml" doc="episode runner parameters (YAML: the mix of sources, delays)"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>
  <arg name="wait_for_recorder" default="" doc="A recorder node (e.g. `rosbag record __name:=eval_recorder ...`) the runner waits for before the first START, so that every step of the evaluation is recorded; empty = none."/>

  <include file="$(find oril_sim_bridge)/launch/sim_bridge.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="mode" value="lockstep"/>
    <arg name="use_sim_time" value="true"/>
    <!-- The scripted agent stays silent for policy/* sources. -->
    <arg name="agent" value="$(eval not arg('policy_node'))"/>
    <arg name="source" value="$(arg source)"/>
    <arg name="runner" value="true"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="base_seed" value="$(arg base_seed)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="bridge_config" value="$(arg bridge_config)"/>
    <arg name="side_camera" value="$(arg side_camera)"/>
    <arg name="runner_config" value="$(arg runner_config)"/>
    <arg name="wait_for_recorder" value="$(arg wait_for_recorder)"/>
  </include>
  <!-- After the include: these override the runner's preset. -->
  <rosparam param="/episode_runner/mix" subst_value="true">[{source: "$(arg source)", fraction: 1.0}]</rosparam>
  <param name="/episode_runner/report_dir" value="$(arg report_dir)"/>
  <param name="/episode_runner/report_label" value="$(arg source)"/>
  <param name="/episode_runner/episode_timeout" value="$(arg episode_timeout)"/>
  <!-- The first episode starts once the acting node subscribes to joint_states. -->
  <rosparam if="$(arg policy_node)" param="/episode_runner/wait_for_actors">[/policy_node]</rosparam>
  <rosparam unless="$(arg policy_node)" param="/episode_runner/wait_for_actors">[/scripted_agent]</rosparam>

  <!-- The policy node (deploy.launch, config/deploy.yaml) answers each
       joint_states of the lockstep simulator with a command stamped like it. -->
  <include if="$(arg policy_node)" file="$(find oril_bringup)/launch/deploy.launch">
    <arg name="policy" value="$(arg policy)"/>
    <arg name="trigger" value="observation"/>
    <arg name="deterministic" value="$(arg deterministic)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
