# As dataset_sim_state.yaml, plus the 64x64 camera (pixels setting).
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
    fields: [position, velocity]
  # Model image size [px]; other camera sizes are resized (cv::INTER_AREA).
  # max_age [s]: the latest image at most this old (a camera slower than the
  # control loop keeps every step).
  image: {topic: camera/image_raw, width: 64, height: 64, max_age: 0.15}
action:
  topic: command
  type: oril_msgs/ActionCommand
  joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
           j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,
           j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
           j2n6s300_joint_finger_3]
alignment_tolerance: 0.025
reward_topic: task_status
