# Lift from camera + joints (issue #34, thirteenth round; results/camera_levers/README.md): the camera demo's
# settings (demo_camera.yaml) on lift, with BC_all beside, 6000 policy updates per agent, snapshots every 2000.
task: lift
episodes: 1920
episode_length: 200
base_seed: 60000
topics: "[joint_states, command, task_status, camera/image_raw, side_camera/image_raw, /tf, /tf_static]"
side_camera: true
demo_fraction: 0.0625
min_demos: 12

dataset: dataset_sim_two_cameras.yaml
agents: ORIL_P,BC_pos,BC_all
steps: 6000
checkpoint_every: 500
snapshot_every: 2000
threads: 0
schedule: two_phase
reward_steps: 5000
reward_keys: image

eval_episodes: 40
eval_base_seed: 100000
