# Training run preset for simulator datasets:
#   rosrun oril_learning train --config train_sim.yaml --output /tmp/run
#   roslaunch oril_bringup train.launch config:=$(rospack find oril_bringup)/config/train_sim.yaml
# Keys of `agent` are documented in oril_learning/config/agent_defaults.yaml.
dataset: dataset_sim_state.yaml
agent:
  # FR, ORIL_R, ORIL_P (= ORIL), ORIL_T, CRR_GT, BC_pos, BC_all
  agent: ORIL_P
  seed: 0
  device: cpu
  intra_op_threads: 1
  network: {preset: cpu}
training:
  # Relative to this file; the CLI's --output overrides it.
  output_dir: runs/oril
  steps: 20000
  log_every: 100
  checkpoint_every: 2000
  resume: true
# Copy each bag with a `reward` topic of learned rewards (reward agents).
annotate_bags: true
