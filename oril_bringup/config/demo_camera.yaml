# The camera demo (`make demo-camera`): the demo pipeline of demo.yaml from
# what a real arm with two cameras has: joints, front and side camera and
# the tool pose from the arm's kinematics (dataset_sim_two_cameras.yaml);
# nothing from simulator object or goal frames. Settings left out here are
# demo.yaml's. What it gives and how it was chosen: results/camera_levers/
# (ninth and tenth rounds).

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
agents: ORIL_P,BC_pos
# Policy updates per agent; ORIL_P's reward model trains reward_steps
# updates before them (two_phase). 3000: each agent's best snapshot on the
# tuning seeds 200000 (results/camera_levers/, tenth round).
steps: 3000
checkpoint_every: 500
threads: 0
schedule: two_phase
reward_steps: 5000
# The reward model sees the two images only: with the joints and the tool
# pose it rates the arm's posture (results/camera_levers/, eighth round).
reward_keys: image

eval_episodes: 40
eval_base_seed: 100000
