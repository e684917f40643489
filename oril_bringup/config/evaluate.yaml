# Suite preset of oril_sim_bridge episode_runner_node for evaluations
# (evaluate.launch). evaluate.launch replaces `mix` with its `source` and sets
# task, episodes, base_seed, episode_length, report_dir and report_label.
# One source acts in every episode: the evaluated policy.
mix:
  - {source: policy/policy, fraction: 1.0}
# Name of the bridge node (its ~episode_length is set before each reset).
bridge: sim_bridge
# Give up when an episode takes longer than this [s, wall]: a policy node
# that never answers shows up here instead of hanging the evaluation.
episode_timeout: 120.0
# Wait this long for the bridge's task_status (and wait_for_actors) [s, wall].
wait_timeout: 60.0
# Wall time before the first reset [s]; the policy node answers the first
# observation whenever it is ready (lockstep re-publishes every 0.5 s).
start_delay: 0.0
# Shut the node down (and, being required, the launch) when done.
shutdown_when_done: true
