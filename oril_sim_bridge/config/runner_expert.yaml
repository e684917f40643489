# episode_runner_node preset: experts only.
mix:
  - {source: scripted/expert, fraction: 1.0}
bridge: sim_bridge
episode_timeout: 600.0
shutdown_when_done: true
