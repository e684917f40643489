# Update-budget probe (README.md, "Study"): at 4000 updates every agent,
# CRR with the true reward included, scores 0 on box. Does 5x the budget
# change that? Table 2's settings on box with 20000 updates, one seed, and
# BC on every successful episode (the ceiling of imitating the successes).
# Its own work folder, so its runs never mix with study.yaml's (run keys do
# not carry the budget); the datasets are the study's (symlinked, or made
# again if absent):
#   mkdir -p ~/.ros/oril_study_budget/datasets
#   ln -s ~/.ros/oril_study/datasets/box_state \
#       ~/.ros/oril_study_budget/datasets/
#   rosrun oril_study run_study --only table2,ablation --jobs 1 \
#       --config $(rospack find oril_study)/config/study_budget.yaml \
#       --work-dir ~/.ros/oril_study_budget --results results/study_budget

# --- datasets (like the paper's: mixed sources, ~25% successful) ---
tasks: [box]
# Episodes per task, control steps per episode (0.05 s each). The paper:
# 8000 episodes of 400 steps.
episodes: 240
episode_length: 200
# Episode i of task k uses seed base_seed + 10000 k + i.
base_seed: 0
# D_E: each successful episode is picked with chance demo_fraction (the
# paper's 1/16), but at least min_demos of them: 1/16 of ~60 successes is
# 4, too few for any reward model to generalise from (README, "Study").
demo_fraction: 0.0625
min_demos: 12
split_seed: 0

# --- Table 2 ---
agents: [BC_pos, ORIL_P, CRR_GT]
seeds: [0]
# Updates per run; policy snapshots every snapshot_every updates. The
# score of a run is the mean evaluation return over the snapshots of the
# second half of training (step >= steps / 2), the paper's protocol.
steps: 20000
snapshot_every: 5000
network: cpu
# Evaluation episodes per snapshot; seeds eval_base_seed + i, apart from
# every dataset seed.
eval_episodes: 10
eval_base_seed: 100000

# --- Figure 1: ORIL vs BC_all as D_U grows (D_E fixed) ---
# (Not run by this probe.)
figure1_task: box
figure1_agents: [ORIL_P, BC_all]
# Fractions of D_U kept (1.0 = the Table 2 dataset; runs are shared).
figure1_unlabeled_fractions: [0.25, 0.5, 1.0]

# --- demonstration-count ablation: BC_pos vs ORIL ---
ablation_task: box
ablation_agents: [BC_pos]
# "all" = every successful episode, the ceiling of imitating the successes.
ablation_demos: [all]

# --- Table 3: D_U doubled with low-quality episodes only ---
table3_tasks: [box]
table3_agents: [ORIL_P, BC_all]
# Runner preset of the extra episodes (random and heavily noisy agents).
table3_runner_config: low_quality_runner.yaml

# --- pixels: one task, reduced budget ---
pixel_task: box
pixel_agents: [BC_all, BC_pos, ORIL_P]
pixel_seeds: []
pixel_episodes: 120
pixel_steps: 600
pixel_snapshot_every: 200

# Parallel training runs (each LibTorch run uses one thread).
jobs: 1
