# Probe of issue #14 (results/lift_budget/README.md, "Relative observations"):
# dataset_sim_state.yaml without the absolute poses (object_poses, tool_pose);
# the policy sees the joints, the tool's pose in the object's frame and the
# object's position in the goal's. Not a default.
# The bags come from train's -d/-u, as run_study passes them.
demonstrations:
  # Bags of demonstration episodes (globs or paths).
  bags: [demos/*.bag]
  # Keep only episodes whose EpisodeEvent.source is listed; [] = any.
  sources: []
unlabeled:
  bags: [bags/*.bag]
  sources: []
# oril_msgs/EpisodeEvent topic that cuts episodes (absent: one per bag).
episode_topic: episode
observation:
  proprio:
    topic: joint_states
    # Vector order; every joint must be in each message.
    joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
             j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,
             j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
             j2n6s300_joint_finger_3]
    # JointState fields, in order [rad, rad/s].
    fields: [position, velocity]
  transforms:
    # The tool's position in the object's frame and the object's in the
    # goal's [m], the reward model's two keys as in dataset_sim_state.yaml.
    - {key: tool_in_object, parent: object, child: tool_frame, rotation: false}
    # The same transform with its rotation [m, quat], for the grasp's yaw:
    # the policy's only orientation input once the absolute poses are gone.
    - {key: tool_pose_in_object, parent: object, child: tool_frame}
    - {key: object_in_goal, parent: goal, child: object, rotation: false}
action:
  topic: command
  # oril_msgs/ActionCommand | std_msgs/Float64MultiArray | sensor_msgs/JointState
  type: oril_msgs/ActionCommand
  # Action vector order [rad/s]: the arm joints, then one entry per finger.
  joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
           j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,
           j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
           j2n6s300_joint_finger_3]
# An observation belongs to the action stamped t when stamped in
# [t - tolerance, t] [s]. The simulator stamps both identically.
alignment_tolerance: 0.025
# Ground-truth reward (CRR_GT only; ORIL never reads it). "" = none.
reward_topic: task_status
# Converted-dataset cache; "" = .oril_cache beside the first demonstration bag.
cache_dir: ""
# false: skip a bag that fails to convert and report it; true: refuse.
strict: false
