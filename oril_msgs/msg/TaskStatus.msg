# Ground truth from the simulator, one message per control step. Used for the
# CRR upper bound (CRR_GT), for marking demonstrations in generated datasets
# and for evaluation; never an input to ORIL itself.

# stamp [s, ROS time] = stamp of the observation this status describes.
Header header
# Task name, e.g. "insertion".
string task
# Sparse ground-truth reward of this step [unitless]: 1 when the task
# condition holds, else 0.
float32 reward
# True when the task condition holds at this step.
bool success
