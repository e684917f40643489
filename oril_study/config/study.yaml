# The paper's experiments in simulation (oril_study/scripts/run_study).
# Sized for a 2-core machine without a GPU: state-based observations, small
# datasets and a short training budget; the pixel setting on one task with a
# smaller budget still. Every run is skipped when its result exists, so the
# study can be stopped and started again at will.

# --- datasets (like the paper's: mixed sources, ~25% successful) ---
# The paper's four block tasks, then reach and lift (the tasks of the policy
# head ablation, results/head_ablation). The order fixes each task's seeds.
tasks: [box, insertion, slide, stack, reach, lift]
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
agents: [BC_all, BC_pos, ORIL_P, ORIL_T, ORIL_R, FR, CRR_GT]
seeds: [0, 1, 2]
# Updates per run; policy snapshots every snapshot_every updates. The
# score of a run is the mean evaluation return over the snapshots of the
# second half of training (step >= steps / 2), the paper's protocol.
# 10000: the demo's budget, at which the head ablation's BC_pos imitates
# reach and lift (results/head_ablation); the same for every agent.
steps: 10000
snapshot_every: 2500
network: cpu
# Evaluation episodes per snapshot; seeds eval_base_seed + i, apart from
# every dataset seed.
eval_episodes: 10
eval_base_seed: 100000
# Also evaluate each snapshot with actions sampled from the policy,
# reported beside the deterministic action (the paper's protocol).
eval_sampled: true
# Observation keys the reward model sees (state runs; "[]" = all): the
# tool's position in the task object's frame and the object's in the
# goal's, as in the demo (dataset_sim_state.yaml). The whole state lets a
# discriminator tell the few demonstrations apart by the target's pose
# (constant within an episode) instead of by progress.
reward_keys: [tool_in_object, object_in_goal]

# --- Figure 1: ORIL vs BC_all as D_U grows (D_E fixed) ---
# On lift: the manipulation task with the issue's target, chosen before any
# run of this study (not on which agent wins).
figure1_task: lift
figure1_agents: [ORIL_P, BC_all]
# Fractions of D_U kept (1.0 = the Table 2 dataset; runs are shared).
figure1_unlabeled_fractions: [0.25, 0.5, 1.0]

# --- demonstration-count ablation: BC_pos vs ORIL ---
# On lift, for the reason given at figure1_task.
ablation_task: lift
ablation_agents: [ORIL_P, BC_pos]
# |D_E| (12 = the Table 2 dataset; runs are shared); "all" = every
# successful episode, the ceiling of imitating the successes.
ablation_demos: [4, 12, 24, all]

# --- Table 3: D_U doubled with low-quality episodes only ---
table3_tasks: [box, insertion, slide, stack, reach, lift]
table3_agents: [ORIL_P, BC_all]
# Runner preset of the extra episodes (random and heavily noisy agents).
table3_runner_config: low_quality_runner.yaml

# --- pixels: one task, reduced budget ---
# Reach: the task a 64x64 camera policy can learn in a 2-core budget (a
# pixel update costs far more than a state update: oril_learning/doc/
# benchmarks.md).
pixel_task: reach
pixel_agents: [BC_all, BC_pos, ORIL_P]
pixel_seeds: [0]
pixel_episodes: 120
pixel_steps: 2000
pixel_snapshot_every: 500

# Parallel training runs (each LibTorch run uses one thread).
jobs: 2
