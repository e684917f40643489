# Suite preset of oril_sim_bridge sim_bridge_node (private parameters); sim.launch
# overrides task, mode, source, episode_length, start_on_launch and
# auto_reset from its arguments. Units in brackets.
# mode: "lockstep" (publish step t, wait for the command stamped t, step) or
#   "realtime" (step on the wall clock, zero-order hold, zero when stale).
mode: lockstep
# Task of the first episode: reach, lift, slide, box, insertion, stack.
task: reach
# Seed of the first episode's random placement [unitless].
seed: 0
# Source of the first episode (EpisodeEvent.source).
source: scripted/expert
# Start an episode at launch (false: wait for reset_episode).
start_on_launch: true
# After an episode ends, start the next (seed + 1) at once.
auto_reset: false
# Control period [s] (0.04-0.1, 10-25 Hz); physics substeps = period / timestep.
control_period: 0.05
# Physics timestep [s].
timestep: 0.005
# Control steps per episode; read again at every reset.
episode_length: 400
# Outcome rule: 0 -> SUCCESS iff the task condition holds on the last step;
# > 0 -> SUCCESS iff it holds on at least this fraction of the steps.
success_fraction: 0.0
# Camera image size [px].
image_width: 64
image_height: 64
# true: no shadows, no multisampling (fast software rendering).
fast_render: true
# camera/image_raw/compressed (sensor_msgs/CompressedImage, as a real
# camera's image_transport sends it), encoded only while subscribed:
# jpeg (jpeg_quality 1..100) or png (lossless).
compressed_format: jpeg
jpeg_quality: 90
# Broadcast tf: on /tf each step the arm's joints (base_link -> ... ->
# j2n6s300_link_6, fingers), object and goal; on /tf_static once world ->
# base_link, link_6 -> tool_frame, camera_optical_frame and basket.
publish_tf: true
# false: leave the arm's frames to a robot_state_publisher (sim.launch
# robot_state_publisher:=true); the bridge keeps world, camera, basket,
# object and goal.
publish_arm_tf: true
# lockstep: re-publish an unanswered step after this long [s, wall].
republish_period: 0.5
# realtime: commands older than this count as zero velocity [s, wall].
command_timeout: 0.5
