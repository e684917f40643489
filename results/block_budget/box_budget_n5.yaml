# Box with 3x the study's budget and the learner's default 5-step critic
# targets (issue #14, diagnostic; 2026-12-22): box_budget.yaml made the same
# test with one-step targets. Only the CRR agents: the BC rows do not depend
# on the critic targets. README.md beside this file.
tasks:
- box
episodes: 240
episode_length: 200
base_seed: 0
demo_fraction: 0.0625
min_demos: 12
split_seed: 0
agents:
- ORIL_P
- CRR_GT
seeds:
- 0
- 1
- 2
steps: 30000
snapshot_every: 7500
network: cpu
eval_episodes: 10
eval_base_seed: 100000
eval_sampled: true
reward_keys:
- tool_in_object
- object_in_goal
figure1_task: box
figure1_agents:
- ORIL_P
- BC_all
figure1_unlabeled_fractions:
- 0.25
- 0.5
- 1.0
ablation_task: box
ablation_agents:
- ORIL_P
- BC_pos
ablation_demos:
- 4
- 12
- 24
- all
table3_tasks:
- box
- insertion
- slide
- stack
- reach
- lift
table3_agents:
- ORIL_P
- BC_all
table3_runner_config: low_quality_runner.yaml
pixel_task: reach
pixel_agents:
- BC_all
- BC_pos
- ORIL_P
pixel_seeds:
- 0
pixel_episodes: 120
pixel_steps: 2000
pixel_snapshot_every: 500
jobs: 1
