# Episode runner preset of closed_loop_learning.test: a mixed dataset in
# which most episodes do something else than the task (another reach point,
# random motion), so imitating everything (BC_all) does not reach the
# target while the few successes show what does.
mix:
  - {source: scripted/expert, fraction: 0.2}
  - {source: scripted/noisy_0.6, fraction: 0.2}
  - {source: scripted/other_task, fraction: 0.3}
  - {source: scripted/random, fraction: 0.3}
bridge: sim_bridge
episode_timeout: 600.0
shutdown_when_done: true
