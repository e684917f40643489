# Policy node (oril_learning policy_node) private parameters; deploy.launch
# loads this file, then sets policy, trigger, rate and deterministic from its
# arguments. Units in brackets; defaults are the node's own when a key is
# missing.

# Policy artifact directory (policy.json, policy.pt, dataset.yaml), e.g.
# <training output_dir>/policy. Required; deploy.launch sets it.
# policy: ""

# When to act: "timer" = inference at `rate` on the newest complete
# observation (real robots, real-time simulator); "observation" = answer
# every new joint_states message once, as soon as its step is complete
# (the lockstep simulator, replayed bags). Default: timer.
trigger: timer
# Control rate [Hz] of the timer (and of the stale watchdog in observation
# mode). Default: 20.
rate: 20.0
# true: the mean of the most likely mixture component; false: a sample.
# Default: true.
deterministic: true
# Seed of the sampled actions [unitless]. Default: 0.
seed: 0
# LibTorch intra-op threads [count]; 1 is fastest for batch-1 inference on
# this 2-core machine. Default: 1.
intra_op_threads: 1
# Inference device: cpu, cuda, cuda:N. Default: cpu.
device: cpu
# Policy enabled at start (false: zero commands until ~enable true).
# Default: true.
enabled: true

# --- Safety (oril_learning/command_safety.h) ---
# Per-joint velocity limit [rad/s], one per action joint in the policy's
# order; the tighter of this and the policy's recorded action range wins on
# each side. [] = the recorded range only. Default: [].
# These are the simulator's actuator limits (36 deg/s joints 1-3, 48 deg/s
# joints 4-6, 1 rad/s fingers); on the real Jaco use the driver's limits.
max_velocity: [0.628, 0.628, 0.628, 0.838, 0.838, 0.838, 1.0, 1.0, 1.0]
# Largest change of a joint's command between consecutive commands
# [rad/s per step]; <= 0 = unlimited. A stop (zero) is never delayed; the
# ramp up from zero is. Default: 0.5.
max_delta: 0.5
# Any observation topic (joint_states, vectors, /tf; not /tf_static) older
# than this gives zero velocity [s]. Age = max(wall time since its last
# message, ROS time - the stamp of the oldest message used). Default: 0.25.
observation_timeout: 0.25
# Observation alignment [s]: a message belongs to the joint_states stamped t
# when stamped in [t - tolerance, t]. < 0 = the value in the policy's
# dataset.yaml (what training used). Default: -1.
alignment_tolerance: -1.0
# tf_prefix of this robot's frames when several robots share one /tf (the
# bridge's ~frame_prefix, e.g. robot_1): the policy's transforms are looked
# up between "<frame_prefix>/<frame>" frames. "" = the frames as trained.
# Default: "".
frame_prefix: ""
