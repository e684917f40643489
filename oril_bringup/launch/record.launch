<!-- Records episodes into one bag per episode:
       roslaunch oril_bringup record.launch dir:=/data/run1
     By default it records the simulator's topics on simulated time; on a
     real robot pass use_sim_time:=false and the robot's topics. Every topic is
     recorded generically (any type); see oril_recorder/README.md. -->
<launch>
  <!-- Directory of the episode bags (<dir>/<episode_id>.bag + .yaml). -->
  <arg name="dir" />
  <!-- Namespace of the robot / simulator topics (relative names resolve in it). -->
  <arg name="ns" default="/" />
  <!-- Topics recorded (YAML list); the episode topic is always added. No
       /clock: on replay, rosbag play's clock option makes the clock from the
       bag's time, and a recorded /clock would play beside it and run time
       backwards. Add /clock to the list to record it anyway. -->
  <arg name="topics" default="[camera/image_raw, camera/camera_info, joint_states, object_poses, command, task_status, /tf, /tf_static]" />
  <arg name="episode_topic" default="episode" />
  <!-- Timestamps from /clock (the simulator publishes it). -->
  <arg name="use_sim_time" default="true" />
  <!-- lz4 chunk compression. -->
  <arg name="lz4" default="false" />
  <!-- Chunk size [bytes]: at most this much is lost on a SIGKILL. -->
  <arg name="chunk_size" default="786432" />
  <!-- Write queue [MB] between subscriptions and the bag writer. -->
  <arg name="buffer_size" default="256" />
  <arg name="output" default="screen" />

  <param name="/use_sim_time" value="$(arg use_sim_time)" />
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
