# Progress of a training run, published by the learner node every
# `log_every` updates. Each metric also goes out alone as std_msgs/Float64 on
# ~metrics/<name> for rqt_plot.

# stamp [s, ROS time] = when the update finished.
Header header
# Agent trained: FR, ORIL_R, ORIL_P, ORIL_T, CRR_GT, BC_pos, BC_all.
string agent
# Updates done so far, and the run's total [count].
uint64 step
uint64 total_steps
# Update rate over the last logging window [updates/s].
float64 steps_per_second
# Time to finish at that rate [s].
float64 eta
# Metrics of the latest update (critic_loss, policy_loss, reward_loss, ...),
# same length; units per metric, see oril_learning/README.md.
string[] names
float64[] values
