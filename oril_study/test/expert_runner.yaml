# Episode runner preset of closed_loop_learning.test: demonstrations of the
# scripted expert, half of them with action noise 0.3 (which still succeeds
# on every seed; noisy demonstrations show how to recover from a deviation,
# as DART's do). The keys of oril_bringup/config/sim_runner.yaml.
mix:
  - {source: scripted/expert, fraction: 0.5}
  - {source: scripted/noisy_0.3, fraction: 0.5}
bridge: sim_bridge
episode_timeout: 600.0
shutdown_when_done: true
