# A policy on a real Jaco 2 (j2n6s300) through the kinova-ros driver:
# deploy_jaco.launch loads this file at the launch's root, so each section
# becomes its node's private parameters (`rosparam load deploy_jaco.yaml`
# does the same by hand). Units in brackets. Limits here are the real arm's,
# never the simulator's: deploy.yaml is for the simulator.
# Measure your own table and workspace before the first run (README,
# "A real arm"), and keep the limits at or below the driver's.

policy_node:
  # Starts disabled: zero commands until `rosservice call
  # /policy_node/enable true`. The bridge below starts disabled too.
  enabled: false
  trigger: timer
  rate: 20.0
  deterministic: true
  intra_op_threads: 1
  device: cpu
  # The driver's speed limits (10 deg/s joints 1-3, 20 deg/s joints 4-6)
  # in rad/s, then the fingers [rad/s]; the tighter of these and the
  # policy's recorded range wins.
  max_velocity: [0.1745, 0.1745, 0.1745, 0.349, 0.349, 0.349, 1.0, 1.0, 1.0]
  # Ramp from one command to the next [rad/s per step]: 0.05 at 20 Hz is
  # 1 rad/s^2. A stop is never delayed.
  max_delta: 0.05
  # The driver's joint state is 10 Hz by default, the camera 15-30 Hz [s].
  observation_timeout: 0.25
  alignment_tolerance: -1.0
  frame_prefix: ""

jaco_driver_bridge:
  # Only this node's commands reach the arm (the message's publisher);
  # others are refused and counted in /diagnostics. "" = anyone (never on
  # a real arm).
  commander: /policy_node
  # Re-send period of the driver's velocity interface [Hz].
  rate: 100.0
  # A command older than this gives zeros, and latches a fault once the
  # policy has commanded [s].
  command_timeout: 0.15
  # |velocity| per arm joint [deg/s]: larger commands are clamped. The
  # driver's defaults.
  max_velocity: [10, 10, 10, 20, 20, 20]
  # Joint-position limits [rad] from kinova-ros's j2n6s300 URDF: joint 2
  # 47-313 deg, joint 3 19-341 deg; the others turn without limit.
  position_min: [-.inf, 0.8203, 0.3316, -.inf, -.inf, -.inf]
  position_max: [.inf, 5.4629, 5.9516, .inf, .inf, .inf]
  # A command is judged by where it would take the arm (joints: by the
  # command; the tool: at its measured velocity) in this time [s]; a step
  # that would leave a limit is stopped and latches a fault.
  lookahead: 0.2
  # The tool (the driver's out/tool_pose, in the arm's base frame) stays in
  # this box [m] and above the table plane [m]. The base sits on the table:
  # z = 0 is the mounting plate. (The pose comes from <driver>/out/tool_pose;
  # ~tool_pose_topic names another.)
  workspace_min: [-0.7, -0.8, 0.0]
  workspace_max: [0.7, 0.3, 0.9]
  table_z: 0.03
  # The driver's inputs older than this latch a fault [s].
  joint_state_timeout: 0.5
  tool_pose_timeout: 0.5
  # Hold to run: none | joy (button `button` of sensor_msgs/Joy on `topic`
  # held; the joystick silent for `timeout` [s] is a fault) | heartbeat
  # (any message on `topic` at least every `timeout` [s]).
  deadman: {type: none, topic: joy, button: 4, timeout: 0.5}
  # true: enable calls the driver's in/start, disable and every fault its
  # in/stop.
  driver_services: true
  # Fingers: a new goal when the target moved this much [turns], at most
  # one per period [s].
  finger_goal_min_change: 50.0
  finger_goal_period: 0.1
