# Uses simulator-only inputs: the state demo's dataset_sim_state.yaml (the tool in the object's frame, the object in the goal's).
# The flywheel on lift, issue #37's measurement in state:
#   rosrun oril_bringup flywheel --config $(rospack find oril_bringup)/config/flywheel_lift_sim_state.yaml \
#     --run-dir /data/flywheel_lift_seed0 --train-seed 0
# ORIL_P is deployed; BC_all, the control, trains on the same grown data.
# The initial dataset is the study's lift dataset (240 episodes, seeds
# 50000..) with its demonstrations (D_E = 12 of ~85 successes).
task: lift
episodes: 240
episode_length: 200
base_seed: 50000
min_demos: 12
dataset: dataset_sim_state.yaml
agents: ORIL_P,BC_all
steps: 10000
checkpoint_every: 2500
# Each round is scored over the snapshots at 5000, 7500 and 10000 updates,
# 50 episodes each: one policy's success on lift swings from 10% to 70%
# between snapshots of one run (results/lift_budget).
snapshot_every: 2500
eval_episodes: 50
eval_base_seed: 100000
