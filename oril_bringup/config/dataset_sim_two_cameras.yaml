# What a real arm with two cameras has: the joints, a front and a side
# camera (64x64 each, side by side: the model sees 128x64) and the tool pose
# from the arm's own kinematics. The side camera sees how far along the
# front camera's line of sight a target is, which one view cannot
# (results/camera_levers/, sixth round). Simulate it with the sim setting
# side_camera: true (oril_sim_bridge README). Nothing from simulator object
# or goal frames (the dataset_inputs test checks it). Paths are relative to
# this file unless absolute.
demonstrations: {bags: [demos/*.bag], sources: []}
unlabeled: {bags: [bags/*.bag], sources: []}
episode_topic: episode
observation:
  proprio:
    topic: joint_states
    joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
             j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,
             j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
             j2n6s300_joint_finger_3]
    # JointState fields, in order [rad]. Positions only: with two cameras,
    # joint velocities cost BC_pos 7-9 of 40 reach episodes
    # (results/camera_levers/, sixth round).
    fields: [position]
  transforms:
    # Tool pose in the arm's base frame [m, quat].
    - {key: tool_pose, parent: base_link, child: tool_frame}
  # Each camera's image size [px]; other sizes are resized (cv::INTER_AREA).
  # more_topics: further cameras, placed right of the first in this order.
  # max_age [s]: each camera's latest image at most this old.
  image: {topic: camera/image_raw, more_topics: [side_camera/image_raw],
          width: 64, height: 64, max_age: 0.15}
action:
  topic: command
  type: oril_msgs/ActionCommand
  joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
           j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,
           j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
           j2n6s300_joint_finger_3]
# An observation belongs to the action stamped t when stamped in
# [t - tolerance, t] [s]. The simulator stamps both identically.
alignment_tolerance: 0.025
# Ground-truth reward for CRR_GT only (its definition, not an observation).
reward_topic: task_status
# false: skip a bag that fails to convert and report it; true: refuse.
strict: false
