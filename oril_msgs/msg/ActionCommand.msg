# One control step of joint-space velocity commands.
#
# stamp [s, ROS time] = stamp of the observation this command answers, so a
# recorded command lines up with the observation it was computed from.
# Joints are named as in sensor_msgs/JointState (j2n6s300_joint_1..6 for the
# arm, j2n6s300_joint_finger_1..3 for the fingers). The gripper is commanded
# with one entry per finger joint, never a shared "gripper" entry; joints not
# named keep zero velocity.
Header header
# Joint names, same length as velocity, no duplicates.
string[] name
# Joint velocity [rad/s], one per name; must be finite.
float64[] velocity
