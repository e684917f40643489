# The policy head ablation (oril_learning/README.md "Policy head"): which
# GMM head imitates. One agent (BC_pos) imitates every successful episode
# of each task's study dataset, so only the head differs between runs.
#   rosrun oril_study run_study --config $(rospack find oril_study)/config/study_head.yaml \
#       --only head --results results/head_ablation
# Datasets shared with study.yaml (same task list, same seeds, same work folder).
tasks: [box, insertion, slide, stack, reach, lift]
episodes: 240
episode_length: 200
base_seed: 0
demo_fraction: 0.0625
min_demos: 12
split_seed: 0
seeds: [0, 1, 2]
steps: 10000
snapshot_every: 2500
network: cpu
eval_episodes: 10
eval_base_seed: 100000
# Sampled actions are evaluated beside the deterministic ones.
eval_sampled: true
jobs: 2

head_tasks: [reach, lift]
head_agent: BC_pos
head_demos: all
# Variant name -> changes of oril_learning/config/agent_defaults.yaml.
# Floors are in normalised action units (1 = one standard deviation of the
# dataset's actions in that dimension).
head_variants:
  k5_floor0.001: {network: {min_scale: 0.001}}   # the paper-sized floor (the old default)
  k5_floor0.1: {network: {min_scale: 0.1}}
  k5_floor0.3: {network: {min_scale: 0.3}}
  k5_floor1: {network: {min_scale: 1.0}}
  k5_floor1_mean: {network: {min_scale: 1.0, deterministic_action: mean}}
  k1_floor1: {network: {min_scale: 1.0, mixture_components: 1}}
  k5_betanll0.5: {network: {min_scale: 0.001, nll_beta: 0.5}}
  k5_betanll1: {network: {min_scale: 0.001, nll_beta: 1.0}}
