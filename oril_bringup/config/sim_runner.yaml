# Suite preset of oril_sim_bridge episode_runner_node (private parameters).
# Fractions of episodes per source (normalised; a list, because sources
# contain '/'), in the spirit of the paper's datasets: about a quarter
# expert, the rest of mixed quality. The scripted agent reads each
# episode's source from its START event.
mix:
  - {source: scripted/expert, fraction: 0.25}
  - {source: scripted/noisy_0.3, fraction: 0.25}
  - {source: scripted/noisy_0.6, fraction: 0.2}
  - {source: scripted/other_task, fraction: 0.15}
  - {source: scripted/random, fraction: 0.15}
# Name of the bridge node (its ~episode_length is set before each reset).
bridge: sim_bridge
# Give up when an episode takes longer than this [s, wall].
episode_timeout: 600.0
# Shut the node down (and, being required, the launch) when done.
shutdown_when_done: true
