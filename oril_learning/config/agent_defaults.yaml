# Learner agent configuration (oril_learning core). Every key is optional;
# the values below are the defaults. Unknown keys are errors.
# Test: config_test.cpp checks that this file reads back as the defaults.

agent: ORIL_P            # FR | ORIL_R | ORIL_P (alias ORIL) | ORIL_T | CRR_GT | BC_pos | BC_all
seed: 0                  # seeds sampling, augmentation, and unless unlabeled_split_seed / init_seed the D_U split and initialisation
unlabeled_split_seed: -1  # seeds the D_U^1 / D_U^2 split apart from seed (e.g. several training seeds on one split); -1 = seed
init_seed: -1            # seeds the networks' initial weights apart from seed; -1 = seed
device: cpu              # cpu | cuda | cuda:N
intra_op_threads: 1      # ATen threads [count]; 0 = by input: 2 with an image (faster on an idle machine, much slower beside other load: doc/benchmarks.md), 1 for state
blas_threads: 1          # OpenBLAS threads [count]; 0 = leave as is
update_threads: 0        # CRR agents: 2 = rewards, TD target and reward step on a second thread beside the critic/policy step (same numbers; the reward step overlaps the backward pass; speed-up in doc/benchmarks.md); 1 = one thread; 0 = auto: 2 in a single process when 2 x intra_op_threads <= usable cores, else 1
policy_average: 0.0      # the exported policy: a moving average of the encoder's and policy's weights over the policy updates, this decay per update (e.g. 0.999; Polyak averaging, training unchanged; README "Policy average"); 0 = the last weights

network:
  preset: cpu            # cpu (width 256, 2 blocks) | paper (width 1024, 4 blocks, 256-d embeddings); keys below override it
  state_embedding: 64    # proprio/state encoder Linear -> LayerNorm -> tanh [units]
  cnn_channels: [16, 32, 32]  # IMPALA residual CNN stages (images only)
  image_embedding: 64    # CNN output Linear [units]
  image_head: flatten    # flatten (IMPALA: the last map into the Linear) | spatial_softmax (each channel's expected image position, 2 x channels values)
  torso_width: 256       # residual LayerNorm MLP width [units]
  torso_blocks: 2        # residual blocks
  mixture_components: 5  # GMM policy components
  min_scale: 1.0         # GMM scale floor [normalised action, 1 = one std of the data's actions]; README "Policy head"
  nll_beta: 0.0          # beta-NLL: weight each sample's log-likelihood by its variance^beta (no gradient); 0 = plain NLL
  deterministic_action: mode  # mode (mean of the most likely component, the paper's) | mean (of the mixture)
  atoms: 51              # categorical critic atoms
  v_min: 0.0             # critic support [return]
  v_max: 100.0           # rewards in (0, 1), gamma 0.99 -> returns <= 100

batch:                   # Algorithm 1: batch = B_E + B_U^1 + B_U^2
  expert: 32             # B_E from D_E [transitions]
  unlabeled_1: 32        # B_U^1 from D_U^1 (the reward model's half)
  unlabeled_2: 32        # B_U^2 from D_U^2
  early: 16              # ORIL_T: states from each early set (t < reward.early_steps)

reward:                  # ORIL_R, ORIL_P, ORIL_T
  eta: 0.5               # ORIL_P positive class prior
  pu_loss: log           # ORIL_P surrogate losses: log (the paper's), sigmoid (bounded; Kiryo et al. 2017) or bounded_negative (log for D_E's class, sigmoid for the negative class); README "PU surrogate"
  non_negative: true     # ORIL_P: clamp the negative-class risk at 0 (nnPU; false = the unbounded uPU risk)
  learning_rate: 0.0003  # Adam (every agent alike: 3e-4 for a budget of 1e4 updates; the paper's 1e-4 ran 1e6)
  gradient_clip: 40.0    # global gradient norm
  split_unlabeled: true  # reward model sees only D_U^1 (policy and critic see all)
  early_steps: 10        # ORIL_T early states: t < early_steps
  observation_keys: []   # observation keys the reward model sees (vector keys, image key); [] = all
  average: 0.0           # the target network (CRR's rewards, the two-phase annotation) copies a moving average of the online weights, this decay per reward update (e.g. 0.999); 0 = the last weights
  augmentation:
    enabled: true
    image_shift: 4       # random shift/crop up to +/- [px]
    brightness: 0.1      # per-image gain jitter +/- [fraction]
    channel_shift: 0.05  # per-image, per-channel offset +/- [0..1 intensity]
    state_noise: 0.01    # Gaussian noise on the normalised state [std]

crr:                     # FR, ORIL_*, CRR_GT
  discount: 0.99         # gamma; episodes are time-limited: always bootstrap
  target_update_period: 100  # hard copy of target networks every N updates
  n_step: 5              # TD target r_t + ... + gamma^(n-1) r_(t+n-1) + gamma^n z, cut at the episode's end; 1 = one-step (README "n-step targets")
  action_samples: 4      # m sampled actions for the advantage baseline
  baseline: mean         # mean | max over the m samples
  weights: binary        # binary 1[A > 0] | exp min(exp(A / beta), weight_clip)
  beta: 1.0
  weight_clip: 20.0
  learning_rate: 0.0003  # Adam, critic and policy
  gradient_clip: 40.0    # global gradient norm per network
  schedule: joint        # joint (Algorithm 1) | two_phase (reward first, annotate, then CRR)
  reward_steps: 5000     # two_phase: reward-model updates before CRR
  reward_cache: false    # joint, learned rewards: true = each state's target reward computed once per target period and kept, equal up to float rounding (README "Reward cache"); false = a reward pass per sampled state

bc:                      # BC_pos, BC_all
  learning_rate: 0.0003  # Adam
  gradient_clip: 40.0
  batch_size: 96         # [transitions]

input_augmentation:      # policy and critic inputs (DrQ's random shift), each state of an update drawn apart; rewards from unaugmented states
  enabled: false
  image_shift: 4         # random shift/crop up to +/- [px]: pad by the border, crop back
  brightness: 0.0        # per-image gain jitter +/- [fraction]
  channel_shift: 0.0     # per-image, per-channel offset +/- [0..1 intensity]
  state_noise: 0.0       # Gaussian noise on the normalised state [std]

auxiliary:               # losses on the image encoder, every agent alike
  final_state: 0.0       # weight of hindsight final-state prediction: the image features -> the normalised last state of the D_E episode a transition is in (for reach, the arm at the target); 0 = off
  episode_contrast: 0.0  # weight of an InfoNCE loss: the image features of two random steps of one episode pick each other out among contrast_pairs episodes of D_E + D_U (what stays within an episode: where the objects are); 0 = off
  contrast_pairs: 32     # episodes per update of episode_contrast (all of them when fewer)
