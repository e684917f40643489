# Marks the start or the end of one episode. The recorder cuts one bag per
# episode at these events; the dataset builder reads them back.

uint8 START=0
uint8 END=1

int8 OUTCOME_UNKNOWN=-1
int8 OUTCOME_FAILURE=0
int8 OUTCOME_SUCCESS=1

# stamp [s, ROS time] = when the episode started (START) or ended (END).
Header header
# START or END.
uint8 event
# Unique id of the episode; the recorder writes <dir>/<episode_id>.bag.
# Characters: letters, digits, '_', '-', '.'.
string episode_id
# Task name, e.g. "insertion" (free text on real robots).
string task
# Who acted: "teleop", "scripted/expert", "scripted/noisy_0.5",
# "policy/oril", ... Dataset configs select demonstrations by it.
string source
# OUTCOME_UNKNOWN unless the simulator or an operator knows it. Only
# meaningful on END; START carries OUTCOME_UNKNOWN.
int8 outcome
