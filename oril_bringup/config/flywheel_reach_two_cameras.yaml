# What a real arm with two cameras has: joints, front and side camera, tool pose (dataset_sim_two_cameras.yaml).
# The flywheel on reach from camera + joints, issue #37's measurement:
#   rosrun oril_bringup flywheel --config $(rospack find oril_bringup)/config/flywheel_reach_two_cameras.yaml \
#     --run-dir /data/flywheel_reach_cameras_seed0 --train-seed 0
# ORIL_P is deployed; BC_all, the control, trains on the same grown data.
# The bags hold only what the arm and its cameras publish (no object poses);
# the simulator's outcome labels the episodes for the split and the table.
task: reach
episodes: 240
episode_length: 200
base_seed: 40000
topics: "[joint_states, command, task_status, camera/image_raw, side_camera/image_raw, /tf, /tf_static]"
side_camera: true
min_demos: 12
dataset: dataset_sim_two_cameras.yaml
agents: ORIL_P,BC_all
# Pixel updates cost ~50x state ones (ORIL_P ~2 updates/s on 2 cores).
steps: 2000
checkpoint_every: 250
# Scored over the snapshots at 1000, 1500 and 2000 updates.
snapshot_every: 500
# The reward model sees what the policy sees.
reward_keys: ""
eval_episodes: 50
eval_base_seed: 100000
