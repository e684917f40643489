<!-- Lockstep control steps/s through ROS: bridge + scripted agent in another
     process, 64x64 images rendered each step (an image subscriber is
     present), the bridge logs steps/s at every END. -->
<launch>
  <arg name="task" default="lift" doc="reach, lift, slide, box, insertion or stack"/>
  <arg name="episodes" default="3" doc="episodes to time"/>
  <arg name="use_sim_time" default="true" doc="take time from /clock (the simulator publishes it)"/>
  <include file="$(find oril_sim_bridge)/launch/sim_bridge.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="runner" value="true"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="runner_config" value="$(find oril_sim_bridge)/config/runner_expert.yaml"/>
  </include>
  <!-- The agent waits for each step's image too, like a vision policy. -->
  <param name="/scripted_agent/subscribe_image" value="true"/>
</launch>
