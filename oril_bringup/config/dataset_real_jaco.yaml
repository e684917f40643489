# Template for a real Kinova Jaco 2 (j2n6s300) recorded with oril_recorder.
# Topic names are those of kinova-ros (kinova_bringup, robot name
# j2n6s300); a camera driver publishes the image. Commands as the driver
# takes them: kinova_msgs/JointVelocity (deg/s) on in/joint_velocity, read
# as they are (kinova_msgs need not be installed: the bag's md5sum is
# checked against the driver's). Also accepted: oril_msgs/ActionCommand
# (our policy/teleop nodes), std_msgs/Float64MultiArray (ros_control
# JointGroupVelocityController, one value per joint in `action.joints`
# order), sensor_msgs/JointState. The fingers move through the driver's
# finger-position goals, not velocities: their actions are inferred from the
# joint state's finger positions (action.inferred_joints), so the policy
# commands all 9 joints (jaco_driver_bridge turns finger velocities back
# into goals).
# Joystick bags (the Kinova joystick drives the arm inside its controller:
# no command topic): infer every action from the joint state instead,
#   action: {topic: j2n6s300_driver/out/joint_state, type: sensor_msgs/JointState,
#            joint_state_field: inferred_velocity, joints: [<all 9 joints>],
#            position_rate_joints: [<the 3 fingers>]}
# The action at a joint state is then the velocity reached over the next
# one (measured there; from position differences for the fingers). On the
# simulator, where the true command is known, that matches it at a lag of
# 0 steps (oril_study's inferred_actions_test prints the error).
demonstrations:
  bags: [/data/jaco/demos/*.bag]
  # Or select by who acted, e.g. [teleop], across all bags.
  sources: []
unlabeled:
  bags: [/data/jaco/**/*.bag]
  sources: []
episode_topic: episode
observation:
  proprio:
    # 10 Hz by default (status_interval_seconds 0.1), ~40 Hz at best.
    topic: j2n6s300_driver/out/joint_state
    joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
             j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6,
             j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
             j2n6s300_joint_finger_3]
    # The driver reports finger velocities as 0: positions only.
    fields: [position]
  transforms:
    - {key: tool_pose, parent: j2n6s300_link_base, child: j2n6s300_end_effector}
  # A 640x480 camera is resized to the model's 64x64. max_age [s]: a 15 Hz
  # camera's frame is at most ~0.07 s old at a step; 0.15 leaves jitter room.
  # Raw sensor_msgs/Image or CompressedImage (jpeg, png: image_transport's
  # .../compressed, as most labs record it) alike; the bag's type decides.
  image: {topic: camera/color/image_raw/compressed, width: 64, height: 64, max_age: 0.15}
action:
  topic: j2n6s300_driver/in/joint_velocity
  type: kinova_msgs/JointVelocity
  # joint1..joint6 of the message, in this order (joint7 is unused).
  joints: [j2n6s300_joint_1, j2n6s300_joint_2, j2n6s300_joint_3,
           j2n6s300_joint_4, j2n6s300_joint_5, j2n6s300_joint_6]
  # Appended to the action: the velocity the fingers reached over the joint
  # state period holding the step [rad/s].
  inferred_joints: [j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
                    j2n6s300_joint_finger_3]
  # The driver reports finger velocities as 0: from position differences.
  position_rate_joints: [j2n6s300_joint_finger_1, j2n6s300_joint_finger_2,
                         j2n6s300_joint_finger_3]
# The driver's joint state at 10 Hz is older than a 100 Hz command by up
# to 0.1 s.
alignment_tolerance: 0.12
# One dataset step every 0.05 s (the policy node's 20 Hz in
# deploy_jaco.launch), its action the latest command before it, instead of
# one step per 100 Hz command (which repeats each 10 Hz joint state ~10
# times). The policy node refuses to run at another rate. 0 = one step per
# command message.
step_period: 0.05
reward_topic: ""
strict: false
