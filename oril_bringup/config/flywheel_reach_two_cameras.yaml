# What a real arm with two cameras has: joints, front and side camera, tool pose (dataset_sim_two_cameras.yaml).
# The flywheel on reach from camera + joints, issue #37's measurement:
#   rosrun oril_bringup flywheel --config $(rospack find oril_bringup)/config/flywheel_reach_two_cameras.yaml \
#     --run-dir /data/flywheel_reach_cameras_seed0 --train-seed 0
# ORIL_P is deployed; BC_all, the control, trains on the same grown data.
# The bags hold only what the arm and its cameras publish (no object poses);
# the simulator's outcome labels the episodes for the split and the table.
# Round 0 and the learner are the camera demo's (demo_camera.yaml): the
# setting in which ORIL_P learns reach from pixels at all (results/camera_levers/).
task: reach
# 1920 episodes: 1/16 of their ~1200 successes gives ~75 demonstrations.
episodes: 1920
episode_length: 200
base_seed: 40000
topics: "[joint_states, command, task_status, camera/image_raw, side_camera/image_raw, /tf, /tf_static]"
side_camera: true
demo_fraction: 0.0625
min_demos: 6
dataset: dataset_sim_two_cameras.yaml
agents: ORIL_P,BC_all
# 3000 policy updates per agent; ORIL_P's reward model trains 5000 before
# them (two_phase; fresh rounds only: warm_start false).
steps: 3000
schedule: two_phase
reward_steps: 5000
threads: 0
checkpoint_every: 500
# Scored over the policy snapshots of the second half: 2000 and 3000
# policy updates (ORIL_P: learner steps 7000 and 8000).
snapshot_every: 1000
# The reward model sees the two images only (results/camera_levers/, eighth round).
reward_keys: image
eval_episodes: 40
eval_base_seed: 100000
