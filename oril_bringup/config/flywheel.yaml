# The flywheel (oril_bringup/scripts/flywheel): rounds of deploy -> record
# -> retrain -> evaluate. Flat `key: value` entries; every key can be
# overridden on the command line (--rounds 5, ...). The pipeline's own
# settings (task, dataset, agents, steps, evaluation, ...) come from
# demo.yaml unless a --config file or an option sets them.

# Rounds after round 0 (the initial dataset); a rerun with more resumes.
rounds: 3
# The agent whose policy is deployed each round to record the next round's
# data (one of `agents`; every agent is retrained on the grown data).
deploy_agent: ORIL_P
# Episodes recorded per round [count].
rollouts: 100
# Round k's rollouts use seeds rollout_base_seed + 10000 k + i, apart from
# the dataset's (base_seed) and the evaluation's (eval_base_seed).
rollout_base_seed: 300000
# false: the rollouts are unlabeled data only (the demonstrations stay
# round 0's); true: the successful ones (the simulator's outcome, or the
# operator's on the arm) also join the demonstrations.
add_successes: false
# false: each round trains every agent afresh for `steps` updates; true:
# from its previous round's checkpoint, for warm_steps more.
warm_start: false
warm_steps: 5000
# sim: rollout_sim.launch records simulated rollouts, each round evaluates
# every agent on eval_episodes seeded episodes; jaco: rollout_jaco.launch on
# the arm (the operator starts and judges each rollout; set bags_dir to the
# lab's episodes), and the rollouts are the evaluation.
robot: sim
# robot jaco: more rollout_jaco.launch arguments, e.g.
# "driver:=j2n6s300_driver deadman:=joy camera:=camera/color".
jaco_args: ""
# The one folder of episode bags the rounds grow ("" = <run>/data/bags,
# round 0 recorded by run_demo's generate stage); a lab's folder: its
# episodes are round 0, its labels.yaml demonstrations the D_E.
bags_dir: ""
