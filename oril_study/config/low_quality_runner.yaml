# Episode runner preset of the low-quality episodes that double D_U in the
# study's Table 3 (the paper: "D_U doubled with low-quality data"): random
# and heavily noisy agents only. Otherwise as oril_bringup/config/sim_runner.yaml.
mix:
  - {source: scripted/random, fraction: 0.5}
  - {source: scripted/noisy_1.0, fraction: 0.5}
bridge: sim_bridge
episode_timeout: 600.0
shutdown_when_done: true
