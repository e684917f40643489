# What only the simulator publishes: a real Jaco 2 (its driver, a camera,
# robot_state_publisher) gives none of it. A dataset config meant for a
# policy that could run on the arm reads none of these as an observation
# (oril_bringup's dataset_inputs test); the ground-truth reward topic of
# CRR_GT (reward_topic) is a label, not an observation.
# Topics (relative names, as the bridge publishes them).
topics: [object_poses, task_status]
# tf frames of the task's objects (the arm's links, the camera and the world
# frame have counterparts on a real setup).
frames: [object, goal, basket]
