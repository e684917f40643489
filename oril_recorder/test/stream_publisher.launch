<!-- Our test stream: 3 episodes of 20 images + 40 joint states each. -->
<launch>
  <arg name="episodes" default="3" doc="episodes to run"/>
  <arg name="images_per_episode" default="20" doc="camera images per episode"/>
  <arg name="joints_per_episode" default="40" doc="joint states per episode (a multiple of images_per_episode)"/>
  <arg name="joint_rate" default="100" doc="[Hz] joint state rate"/>
  <arg name="subscribers" default="1" doc="Subscribers to wait for on each topic before publishing."/>
  <node pkg="oril_recorder" type="stream_publisher_node" name="stream_publisher"
        output="screen">
    <param name="episodes" value="$(arg episodes)" />
    <param name="images_per_episode" value="$(arg images_per_episode)" />
    <param name="joints_per_episode" value="$(arg joints_per_episode)" />
    <param name="joint_rate" value="$(arg joint_rate)" />
    <param name="subscribers" value="$(arg subscribers)" />
  </node>
</launch>
