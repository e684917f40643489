# Episode runner preset of closed_loop_learning.test: every episode acted by
# the scripted expert (the keys of oril_bringup/config/sim_runner.yaml).
mix:
  - {source: scripted/expert, fraction: 1.0}
bridge: sim_bridge
episode_timeout: 600.0
shutdown_when_done: true
