// How a dataset is made from episode bags: which bags are demonstrations and
// which are unlabeled, and how observations and actions are built from their
// topics (oril_learning/README.md, "From bags to a trained policy"). Loaded
// from YAML; every key is documented in oril_learning/README.md and
// oril_bringup/config/dataset_template.yaml. ROS-free: this is the plain
// options struct the converter consumes.
#ifndef ORIL_LEARNING_CORE_DATA_DATASET_CONFIG_H_
#define ORIL_LEARNING_CORE_DATA_DATASET_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

namespace oril_learning {

// Bags of one label: every bag matching any glob, optionally kept only when
// its episode's EpisodeEvent.source is one of `sources` and its label (the
// labels.yaml beside the recorded bag, oril_recorder/episode_labels.h) is
// one of `labels`. An episode labelled discard is in no selection.
struct BagSelection {
  std::vector<std::string> bags;     // glob patterns or paths (~ expands)
  std::vector<std::string> sources;  // empty = any source
  // demonstration (its role), success, failure, unknown (its outcome: the
  // label's, else its END's); empty = any.
  std::vector<std::string> labels;
};

// The proprioceptive vector from a sensor_msgs/JointState topic.
struct ProprioConfig {
  std::string topic = "joint_states";
  // Order of the joints in the vector; every one must be in each message.
  std::vector<std::string> joints;
  // Which JointState fields, in order: position, velocity, effort.
  std::vector<std::string> fields = {"position", "velocity"};
};

// An extra vector observation from another topic.
struct VectorTopicConfig {
  std::string key;    // observation key, e.g. "object_poses"
  std::string topic;  // e.g. "object_poses"
  // geometry_msgs/PoseArray (7 per pose: x y z qx qy qz qw [m, unitless]),
  // std_msgs/Float64MultiArray, or std_msgs/Float32MultiArray.
  std::string type = "geometry_msgs/PoseArray";
  // Values per message; 0 = take it from the first message. Every message
  // of the topic must then have this many.
  int size = 0;
};

// A transform observation looked up from the recorded /tf and /tf_static:
// 7 values x y z [m], qx qy qz qw, of `child` in `parent` (3 without the
// rotation).
struct TransformConfig {
  std::string key;       // e.g. "tool_pose"
  std::string parent;    // e.g. "base_link"
  std::string child;     // e.g. "tool_frame"
  bool rotation = true;  // false: the translation only

  int64_t size() const { return rotation ? 7 : 3; }
};

struct ImageConfig {
  std::string topic;  // empty = no image observation
  // Further cameras (e.g. a side view, which sees the depth the first one
  // cannot). Each image is resized to width x height and placed right of
  // the previous one: the model sees one image (1 + more_topics) * width
  // wide, and step t needs every camera's image within max_age.
  std::vector<std::string> more_topics;
  // The model's image size [px]; other sizes are resized to it with
  // cv::INTER_AREA, exactly as the policy node does.
  int width = 64;
  int height = 64;
  // The image of step t is the latest stamped in [t - max_age, t] [s]. A
  // camera is often slower than the control loop (15 Hz beside 20 Hz): the
  // default keeps every step of a camera at half a 20 Hz rate with 50 ms of
  // jitter. The other streams use alignment_tolerance.
  double max_age = 0.15;

  // topic, then more_topics; empty without an image.
  std::vector<std::string> topics() const;
  // The model's image width: one width per camera [px].
  int tiled_width() const;
};

struct ActionConfig {
  std::string topic = "command";
  // oril_msgs/ActionCommand, std_msgs/Float64MultiArray (ros_control
  // JointGroupVelocityController), sensor_msgs/JointState, or
  // kinova_msgs/JointVelocity (the kinova-ros driver's in/joint_velocity,
  // deg/s; read without kinova_msgs installed, checked by its md5sum).
  std::string type = "oril_msgs/ActionCommand";
  // Action vector order [rad/s]. ActionCommand/JointState: matched by name;
  // a named joint missing from a message is an error. Float64MultiArray:
  // the names of data[0..n-1] in that order. kinova_msgs/JointVelocity:
  // the names of joint1..jointN (N <= 7) in that order.
  std::vector<std::string> joints;
  // sensor_msgs/JointState only: the field holding the command, or
  // kInferredVelocityField for a bag with no command topic (joystick
  // teleoperation drives the arm inside its controller): the action at a
  // joint state is the velocity each joint reached over the next control
  // period, i.e. the velocity measured at the next joint state (for
  // position_rate_joints, (q[k+1] - q[k]) / (t[k+1] - t[k])). `topic` is
  // then the joint state's.
  std::string joint_state_field = "velocity";
  // Joints appended to the action, inferred from the proprio topic while
  // `joints` come from the command: the kinova-ros driver moves the fingers
  // through position goals, not velocities. Their action is the velocity
  // reached over the joint-state period that holds the step (as above).
  std::vector<std::string> inferred_joints;
  // Inferred joints whose velocity the robot does not measure (the driver
  // reports finger velocities as 0): their inferred action comes from
  // position differences instead.
  std::vector<std::string> position_rate_joints;

  // The whole action is inferred from joint states (joint_state_field).
  bool inferred() const;
  // The action vector's names: joints, then inferred_joints.
  std::vector<std::string> names() const;
};

constexpr char kInferredVelocityField[] = "inferred_velocity";

struct DatasetConfig {
  BagSelection demonstrations;
  BagSelection unlabeled;
  // Topic of oril_msgs/EpisodeEvent; a bag without events is one episode.
  std::string episode_topic = "episode";
  ProprioConfig proprio;
  std::vector<VectorTopicConfig> vectors;
  std::vector<TransformConfig> transforms;
  ImageConfig image;
  ActionConfig action;
  // An observation message belongs to an action at stamp t when its stamp is
  // in [t - tolerance, t] [s].
  double alignment_tolerance = 0.05;
  // The dataset's control period [s]. 0: one step per command message (the
  // simulator's and our nodes' rate). > 0: one step every step_period from
  // an episode's first command, its action the latest command in
  // (t - step_period, t] (commands held between steps), so a 100 Hz
  // in/joint_velocity gives steps at the deploy rate; the policy node then
  // refuses to run at another rate.
  double step_period = 0.0;
  // oril_msgs/TaskStatus ground truth (CRR_GT only); empty = none.
  std::string reward_topic;
  // Converted-dataset cache folder; empty = `.oril_cache` beside the first
  // demonstration bag.
  std::string cache_dir;
  // The cache key names each bag (and its recorder summary) by path, size,
  // modification time and inode, and hashes the content only of a file
  // whose time cannot be trusted (whole seconds, as on a coarse
  // filesystem). true: hash every byte of every bag (a full check; train
  // --verify-cache).
  bool verify_cache = false;
  // Bags converted at once (one thread each); 0 = one per core. The cache
  // is the same for any count.
  int conversion_threads = 0;
  // A bag that fails to convert: false = skip it and report, true = refuse
  // the whole dataset before training.
  bool strict = false;
};

// Every key with its value, in the layout ParseDatasetConfig reads. The
// learner writes it beside the policy artifact (kPolicyDatasetFile), so the
// policy node builds observations from topics exactly as training did.
std::string DatasetConfigToYaml(const DatasetConfig& config);
constexpr char kPolicyDatasetFile[] = "dataset.yaml";

// Parses the YAML file (throws std::invalid_argument naming the file and key).
DatasetConfig LoadDatasetConfig(const std::string& path);
// Parses a YAML document; `origin` names it in errors.
DatasetConfig ParseDatasetConfig(const std::string& yaml,
                                 const std::string& origin);

// The frames of one robot among several (the bridge's ~frame_prefix): every
// transform's parent and child become oril_msgs::RobotFrame(prefix, frame)
// (oril_msgs/robot_frames.h, "<prefix>/<frame>"); an empty prefix (or "/")
// changes nothing. Unlike the converter, which falls back frame by
// frame to the unprefixed name when a bag lacks the prefixed one, this
// prefixes every frame: a frame shared by all robots (an unprefixed
// "world") must not be one of the policy's transform frames. Returns
// whether it prefixed anything.
bool PrefixTransformFrames(const std::string& prefix, DatasetConfig* config);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_DATASET_CONFIG_H_
