<!-- The episode recorder node with its parameters (see README.md). -->
<launch>
  <!-- Directory of the episode bags; created if missing. -->
  <arg name="dir" />
  <!-- YAML list of topics to record (relative names resolve in ns). -->
  <arg name="topics" default="[camera/image_raw, camera/camera_info, joint_states, object_poses, command, task_status, /tf, /tf_static, /clock]" />
  <arg name="episode_topic" default="episode" />
  <arg name="lz4" default="false" />
  <!-- rosbag chunk size [bytes]: the most a SIGKILL can lose. -->
  <arg name="chunk_size" default="786432" />
  <!-- Write queue [MB]. -->
  <arg name="buffer_size" default="256" />
  <arg name="preroll" default="1.0" />
  <arg name="postroll" default="0.5" />
  <arg name="use_header_stamps" default="true" />
  <!-- Multi-robot: YAML list of robot namespaces ([] = one robot, this
       namespace); relative topics are recorded per robot. -->
  <arg name="robots" default="[]" />
  <arg name="name" default="recorder" />
  <arg name="output" default="screen" />

  <node pkg="oril_recorder" type="recorder_node" name="$(arg name)"
        output="$(arg output)" required="false">
    <param name="dir" value="$(arg dir)" />
    <rosparam param="topics" subst_value="true">$(arg topics)</rosparam>
    <param name="episode_topic" value="$(arg episode_topic)" />
    <param name="lz4" value="$(arg lz4)" />
    <param name="chunk_size" value="$(arg chunk_size)" />
    <param name="buffer_size" value="$(arg buffer_size)" />
    <param name="preroll" value="$(arg preroll)" />
    <param name="postroll" value="$(arg postroll)" />
    <param name="use_header_stamps" value="$(arg use_header_stamps)" />
    <rosparam param="robots" subst_value="true">$(arg robots)</rosparam>
  </node>
</launch>
