# The demo pipeline (oril_bringup/scripts/run_demo): record -> split ->
# train -> deploy + evaluate in simulation. Flat `key: value` entries only;
# every key can be overridden on the command line (--episodes 80, ...).
# The defaults are budgeted to finish in at most 15 minutes on a 2-core
# machine (state-based learning, 1 LibTorch thread per training run).

# --- dataset generation (demo.launch: recorder + simulator + runner) ---
# Task: reach, the task the learned agents do within this budget (what they
# give: results/demo/README.md).
task: reach
# Episodes of the mixed dataset (sources: sim_runner.yaml's mix) [count].
episodes: 60
# Control steps per episode (0.05 s each) [steps]; also for evaluation.
episode_length: 200
# Episode i of the dataset uses seed base_seed + i.
base_seed: 0
# Episode runner preset with the dataset's source mix ("" = sim_runner.yaml).
runner_config: ""
# Recorded topics as a YAML list ("" = demo.launch's state topics).
topics: ""
# The simulator's second camera (side_camera/image_raw), recorded and seen
# by the policy when `topics` and `dataset` name it (dataset_sim_two_cameras).
side_camera: false

# --- demonstrations (the paper: each success picked with chance 1/16) ---
# D_E = min(successes, max(min_demos, round(demo_fraction * successes)))
# successful episodes drawn at random (split_seed); every other episode,
# the unpicked successes included, is unlabeled (D_U). The ground-truth
# outcome of the bag summaries is used for this split only.
demo_fraction: 0.0625
# Floor for small datasets: 1/16 of a few dozen successes is 0 or 1.
min_demos: 6
split_seed: 0

# --- training (rosrun oril_learning train) ---
# Dataset config: a file of oril_bringup/config or a path. The pixels
# setting: dataset_sim_pixels.yaml with a camera topic in `topics`.
dataset: dataset_sim_state.yaml
# Comma-separated agents: ORIL_P (= ORIL), BC_all, BC_pos, ORIL_R, ORIL_T, FR, CRR_GT.
agents: ORIL_P,BC_all,BC_pos
# Updates per agent [steps] (update rates: oril_learning/doc/benchmarks.md).
steps: 10000
# Checkpoint period [steps]: an interrupted run resumes from the last one.
checkpoint_every: 1000
# Also export the policy every N updates (train/<agent>/snapshots/step_<N>;
# 0 = only the final policy/). The flywheel scores a round over them.
snapshot_every: 0
# Learner seed (initialisation, sampling, the D_U split).
train_seed: 0
# The exported policy: a moving average of its weights over the policy
# updates with this decay per update (oril_learning's policy_average;
# training unchanged); 0 = the last weights.
policy_average: 0.0
# DrQ's random shift of the policy's and critic's image inputs, up to this
# many pixels (oril_learning's input_augmentation.image_shift); 0 = off.
input_shift: 0
# ORIL_P's surrogate losses (oril_learning's reward.pu_loss): log (the
# paper's), sigmoid, or bounded_negative (log for the demonstrations' class,
# sigmoid for the negative class). Agents without a PU reward ignore it.
pu_loss: log
# Network preset: cpu (width 256, 2 blocks) or paper (width 1024, 4 blocks).
network: cpu
# LibTorch threads per training run (intra_op_threads; 0 = the learner's
# choice: 2 with an image, 1 for state). The agents train one after another.
threads: 1
# joint: reward model and CRR updated together (the paper's Algorithm 1);
# two_phase: the reward model alone for reward_steps updates, every
# transition annotated once, then `steps` CRR updates (about 3x faster per
# update on pixels: oril_learning/doc/benchmarks.md). Agents without a
# reward model train `steps` updates either way.
schedule: joint
reward_steps: 0
# Observation keys the reward model sees, comma-separated ("" = all): the
# tool's position in the task object's frame and the object's in the goal's
# (dataset_sim_state.yaml). The whole state would let it tell the few
# demonstrations apart by the target's pose instead of by progress.
reward_keys: tool_in_object,object_in_goal

# --- evaluation (evaluate.launch) ---
# Seeded evaluation episodes per agent [count]; seeds eval_base_seed + i,
# apart from the dataset's seeds.
eval_episodes: 20
eval_base_seed: 100000
# Deterministic policy (mode of the most likely mixture component).
deterministic: true
# Reference row acted by a scripted agent on the same seeds ("" = none).
reference: scripted/expert
