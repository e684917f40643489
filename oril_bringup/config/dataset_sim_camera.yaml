# What a real arm has: the joints, the 64x64 camera and the tool pose from
# the arm's own kinematics (tf base_link -> tool_frame; on a Jaco, the
# driver's or robot_state_publisher's). Nothing from simulator object or
# goal frames (oril_sim_bridge/config/simulator_only.yaml; the
# dataset_inputs test checks it), so what learns here could run on the arm
# with dataset_real_jaco.yaml's topic names. Paths are relative to this file
# unless absolute.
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
    # JointState fields, in order [rad, rad/s].
    fields: [position, velocity]
  transforms:
    # Tool pose in the arm's base frame [m, quat].
    - {key: tool_pose, parent: base_link, child: tool_frame}
  # Model image size [px]; other camera sizes are resized (cv::INTER_AREA).
  # max_age [s]: the latest image at most this old.
  image: {topic: camera/image_raw, width: 64, height: 64, max_age: 0.15}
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
