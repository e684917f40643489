<!-- Records episodes into one bag per episode:
       roslaunch oril_bringup record.launch dir:=/data/run1
     By default it records the simulator's topic names on the clock the
     system runs on (/use_sim_time as sim.launch or the robot left it); on a
     real robot pass the robot's topics. Every topic is
     recorded generically (any type); see oril_recorder/README.md. -->
<launch>
  <arg name="dir" doc="Directory of the episode bags (&lt;dir&gt;/&lt;episode_id&gt;.bag + .yaml)."/>
  <arg name="ns" default="/" doc="Namespace of the robot / simulator topics (relative names resolve in it)."/>
  <arg name="topics" default="[camera/image_raw, camera/camera_info, joint_states, object_poses, command, task_status, /tf, /tf_static]" doc="Topics recorded (YAML list); the episode topic is always added. No /clock: on replay, rosbag play's clock option makes the clock from the bag's time, and a recorded /clock would play beside it and run time backwards. Add /clock to the list to record it anyway."/>
  <arg name="episode_topic" default="episode" doc="topic of the oril_msgs/EpisodeEvent START/END that cut the bags"/>
  <arg name="use_sim_time" default="" doc="true: timestamps from /clock (simulator), false: wall clock (real robot); empty = leave /use_sim_time as it is (sim.launch sets it true; unset means wall clock)"/>
  <arg name="lz4" default="false" doc="lz4 chunk compression."/>
  <arg name="chunk_size" default="786432" doc="Chunk size [bytes]: at most this much is lost on a SIGKILL."/>
  <arg name="buffer_size" default="256" doc="Write queue [MB] between subscriptions and the bag writer."/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

  <param if="$(eval arg('use_sim_time') != '')" name="/use_sim_time" value="$(arg use_sim_time)" />
  <group ns="$(arg ns)">
    <include file="$(find oril_recorder)/launch/recorder.launch">
      <arg name="dir" value="$(arg dir)" />
      <arg name="topics" value="$(arg topics)" />
      <arg name="episode_topic" value="$(arg episode_topic)" />
      <arg name="lz4" value="$(arg lz4)" />
      <arg name="chunk_size" value="$(arg chunk_size)" />
      <arg name="buffer_size" value="$(arg buffer_size)" />
      <arg name="output" value="$(arg output)" />
    </include>
  </group>
</launch>
