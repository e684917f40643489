<!-- The episode recorder node with its parameters (see README.md). -->
<launch>
  <arg name="dir" doc="Directory of the episode bags; created if missing."/>
  <arg name="topics" default="[camera/image_raw, camera/camera_info, joint_states, object_poses, command, task_status, /tf, /tf_static]" doc="YAML list of topics to record (relative names resolve in ns)."/>
  <arg name="episode_topic" default="episode" doc="topic of the oril_msgs/EpisodeEvent START/END that cut the bags"/>
  <arg name="lz4" default="false" doc="lz4 chunk compression of the bags"/>
  <arg name="chunk_size" default="786432" doc="rosbag chunk size [bytes]: the most a SIGKILL can lose."/>
  <arg name="buffer_size" default="256" doc="Write queue [MB]."/>
  <arg name="preroll" default="1.0" doc="[s] messages kept for a START that arrives after them"/>
  <arg name="postroll" default="0.5" doc="[s] an episode stays open after its END for messages on the way"/>
  <arg name="use_header_stamps" default="true" doc="place messages by header.stamp (false: by receive time)"/>
  <arg name="robots" default="[]" doc="Multi-robot: YAML list of robot namespaces ([] = one robot, this namespace); relative topics are recorded per robot."/>
  <arg name="topic_rates" default="[]" doc="Completeness: YAML list of {topic, hz} for topics whose rate is known ([] = each topic's rate is learned from the episode), and topics the coverage rule leaves out (bursty ones)."/>
  <arg name="coverage_exempt" default="[]" doc="topics the coverage rule leaves out (YAML list; bursty ones)"/>
  <arg name="check_coverage" default="true" doc="false: completeness without the coverage rule (stamps with no period, e.g. the wall-clock stamps of lockstep simulators)."/>
  <arg name="name" default="recorder" doc="node name of the recorder"/>
  <arg name="output" default="screen" doc="where node output goes: screen | log"/>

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
    <rosparam param="topic_rates" subst_value="true">$(arg topic_rates)</rosparam>
    <rosparam param="coverage_exempt" subst_value="true">$(arg coverage_exempt)</rosparam>
    <param name="check_coverage" value="$(arg check_coverage)" />
  </node>
</launch>
