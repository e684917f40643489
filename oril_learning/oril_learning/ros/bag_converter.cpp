#include "oril_learning/ros/bag_converter.h"

#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/TaskStatus.h>
#include <oril_msgs/robot_frames.h>
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <set>

#include "oril_learning/core/data/step_alignment.h"
#include "oril_learning/ros/msg_conversion.h"
#include "oril_learning/ros/observation_streams.h"
#include "oril_learning/ros/vector_messages.h"
#include "oril_learning/safety/jaco_driver_command.h"

namespace oril_learning {
namespace {

// [s] longer than any recording: the tf cache never prunes.
constexpr double kTfCacheSeconds = 1e6;

// Messages of one action-side topic (commands, inferred samples, rewards),
// in stamp order after Sort(). Unlike an observation stream
// (ObservationStreams), every message is kept: each command is a step.
template <typename Value>
struct Stream {
  std::vector<int64_t> stamps;  // [ns]
  std::vector<Value> values;

  void Add(int64_t stamp, Value value) {
    stamps.push_back(stamp);
    values.push_back(std::move(value));
  }
  // Header stamps need not arrive in order; stable so ties keep bag order.
  void Sort() {
    std::vector<size_t> order(stamps.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return stamps[a] < stamps[b]; });
    Stream sorted;
    for (const size_t i : order) sorted.Add(stamps[i], std::move(values[i]));
    *this = std::move(sorted);
  }
};

// Inferred actions, from joint states (a joystick bag has no command topic;
// the kinova driver's fingers take position goals): at each joint state k,
// the velocity a joint reached over the next control period, i.e. the
// velocity measured at joint state k+1, or for a joint in `position_rate`
// (whose velocity is not measured) (q[k+1] - q[k]) / (t[k+1] - t[k]). The
// last message has no successor and a repeated stamp no period: neither
// gives an action. A sample is [positions..., velocities...] (JointSample).
Stream<std::vector<float>> InferredVelocities(
    const Stream<std::vector<float>>& samples,
    const std::vector<bool>& position_rate) {
  const size_t n = position_rate.size();
  Stream<std::vector<float>> out;
  for (size_t k = 0; k + 1 < samples.stamps.size(); ++k) {
    const int64_t dt = samples.stamps[k + 1] - samples.stamps[k];
    if (dt <= 0) continue;
    const std::vector<float>& now = samples.values[k];
    const std::vector<float>& next = samples.values[k + 1];
    std::vector<float> velocity(n);
    for (size_t j = 0; j < n; ++j) {
      velocity[j] =
          position_rate[j]
              ? static_cast<float>((static_cast<double>(next[j]) - now[j]) /
                                   (dt * 1e-9))
              : next[n + j];
    }
    out.Add(samples.stamps[k], std::move(velocity));
  }
  return out;
}

// [positions..., velocities...] of `joints` in one joint state; velocities
// only where measured (!position_rate), else 0.
std::vector<float> JointSample(const sensor_msgs::JointState& msg,
                               const std::vector<std::string>& joints,
                               const std::vector<bool>& position_rate) {
  std::vector<float> sample = ActionFromJointState(msg, joints, "position");
  std::vector<std::string> measured;
  for (size_t j = 0; j < joints.size(); ++j) {
    if (!position_rate[j]) measured.push_back(joints[j]);
  }
  const std::vector<float> v =
      measured.empty() ? std::vector<float>{}
                       : ActionFromJointState(msg, measured, "velocity");
  for (size_t j = 0, m = 0; j < joints.size(); ++j) {
    sample.push_back(position_rate[j] ? 0.0f : v[m++]);
  }
  return sample;
}

std::vector<bool> PositionRateMask(const std::vector<std::string>& joints,
                                   const ActionConfig& action) {
  std::vector<bool> mask;
  for (const std::string& joint : joints) {
    mask.push_back(std::find(action.position_rate_joints.begin(),
                             action.position_rate_joints.end(),
                             joint) != action.position_rate_joints.end());
  }
  return mask;
}

// rosbag::Bag loads its encryptor through pluginlib, whose class loader
// registry is not thread-safe: the bags of a parallel conversion are
// constructed, opened and destroyed under one lock, and read without it.
std::mutex& BagPluginMutex() {
  static std::mutex mutex;
  return mutex;
}

struct LockedBagDeleter {
  void operator()(rosbag::Bag* bag) const {
    std::lock_guard<std::mutex> lock(BagPluginMutex());
    delete bag;
  }
};

std::unique_ptr<rosbag::Bag, LockedBagDeleter> OpenBagLocked(
    const std::string& path) {
  std::lock_guard<std::mutex> lock(BagPluginMutex());
  auto bag = std::make_unique<rosbag::Bag>();
  bag->open(path, rosbag::bagmode::Read);  // throws: deleted under the lock
  return std::unique_ptr<rosbag::Bag, LockedBagDeleter>(bag.release());
}

std::string StripSlash(const std::string& topic) {
  return !topic.empty() && topic[0] == '/' ? topic.substr(1) : topic;
}

// The bag's topic a configured (usually relative) name refers to: the same
// name up to a leading '/', else the one topic ending in "/<name>" (a robot
// recorded in its namespace).
std::string ResolveTopic(const std::map<std::string, std::string>& types,
                         const std::string& bag, const std::string& wanted,
                         const std::string& config_key) {
  const std::string name = StripSlash(wanted);
  std::vector<std::string> suffix_matches;
  for (const auto& [topic, type] : types) {
    (void)type;
    if (StripSlash(topic) == name) return topic;
    const std::string stripped = StripSlash(topic);
    if (stripped.size() > name.size() &&
        stripped.compare(stripped.size() - name.size() - 1, name.size() + 1,
                         "/" + name) == 0) {
      suffix_matches.push_back(topic);
    }
  }
  if (suffix_matches.size() == 1) return suffix_matches.front();
  if (suffix_matches.empty()) {
    throw BagConversionError(
        bag, wanted,
        "the bag has no such topic (configured as '" + config_key + "')");
  }
  std::string all;
  for (const std::string& t : suffix_matches) all += " " + t;
  throw BagConversionError(bag, wanted,
                           "the name is ambiguous in this bag:" + all);
}

// The namespace a configured name was found in: "robot_1" for
// "/robot_1/joint_states" found as "joint_states"; "" when it matched
// as it is.
std::string NamespaceOf(const std::string& resolved,
                        const std::string& wanted) {
  const std::string found = StripSlash(resolved);
  const std::string name = StripSlash(wanted);
  if (found.size() <= name.size() + 1) return "";
  return found.substr(0, found.size() - name.size() - 1);
}

// The remedy beside the error: a bag cut short (crash, full disk, killed
// recorder) still holds every closed chunk.
std::string UnreadableBag(const std::string& path, const std::string& what) {
  return "unreadable bag: " + what +
         ". If it was cut short, its closed chunks can be saved: `rosbag "
         "reindex " +
         path +
         "` (keeps the original as .orig.bag); a recorder's leftover "
         "<id>.bag.active: `rosrun oril_recorder oril_dataset recover <dir>`";
}

// A configured frame as this bag names it: the robot's frame
// (oril_msgs::RobotFrame, e.g. "robot_1/base_link") when the bag's tf holds
// it, else the frame as configured (one shared by all robots, "world").
std::string ResolveFrame(const ObservationStreams& streams,
                         const std::string& ns, const std::string& frame) {
  const std::string prefixed = oril_msgs::RobotFrame(ns, frame);
  return streams.HasFrame(prefixed) ? prefixed : frame;
}

void CheckType(const std::map<std::string, std::string>& types,
               const std::string& bag, const std::string& topic,
               const std::string& expected) {
  const std::string& actual = types.at(topic);
  if (actual != expected) {
    throw BagConversionError(bag, topic,
                             "has type " + actual + ", expected " + expected);
  }
}

int64_t Nanoseconds(const ros::Time& time) {
  return static_cast<int64_t>(time.toNSec());
}

// A message's stamp: its header's, or the bag's receive time without one.
template <typename M>
int64_t StampOf(const M& msg, const rosbag::MessageInstance& instance) {
  return StampOr(msg.header.stamp, Nanoseconds(instance.getTime()));
}

// Wraps a conversion so its std::invalid_argument names bag, topic and time.
template <typename F>
auto Converted(const std::string& bag, const std::string& topic, int64_t stamp,
               F&& convert) {
  try {
    return convert();
  } catch (const std::invalid_argument& error) {
    throw BagConversionError(
        bag, topic,
        "message at t=" + std::to_string(stamp * 1e-9) + " s: " + error.what());
  }
}

struct EpisodeSpan {
  oril_msgs::EpisodeEvent start;
  // [ns], half-open [begin, end): a step stamped at END answers the next
  // episode's first observation (a simulator's END and the next START share
  // a stamp, and a bag closed late holds that step too).
  int64_t begin = 0, end = 0;
  int outcome = -1;
  bool complete = false;
};

// Cuts the recording at START/END events; without events, one span.
std::vector<EpisodeSpan> EpisodeSpans(
    std::vector<oril_msgs::EpisodeEvent> events, const std::string& bag) {
  std::vector<EpisodeSpan> spans;
  if (events.empty()) {
    EpisodeSpan whole;
    std::string stem = bag.substr(bag.find_last_of('/') + 1);
    if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".bag") == 0) {
      stem.resize(stem.size() - 4);
    }
    whole.start.episode_id = stem;
    whole.begin = INT64_MIN;
    whole.end = INT64_MAX;
    whole.complete = true;
    spans.push_back(whole);
    return spans;
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& a, const auto& b) {
                     return a.header.stamp < b.header.stamp;
                   });
  std::optional<EpisodeSpan> open;
  for (const oril_msgs::EpisodeEvent& event : events) {
    if (event.event == oril_msgs::EpisodeEvent::START) {
      if (open) {  // START while open: the earlier one was cut off
        open->end = Nanoseconds(event.header.stamp);
        spans.push_back(*open);
      }
      open = EpisodeSpan{event, Nanoseconds(event.header.stamp), INT64_MAX, -1,
                         false};
    } else if (event.event == oril_msgs::EpisodeEvent::END && open &&
               event.episode_id == open->start.episode_id) {
      open->end = Nanoseconds(event.header.stamp);
      open->outcome = event.outcome;
      open->complete = true;
      spans.push_back(*open);
      open.reset();
    }
    // An END without its START has no steps to close: it is ignored.
  }
  if (open) spans.push_back(*open);
  return spans;
}

// The bag's topics for what the config reads, each checked for its type.
struct BagTopics {
  std::string proprio, action, reward, episode;  // "" = none
  std::vector<std::string> vectors, images, tf;  // images: one per camera
};

BagTopics ResolveBagTopics(const std::map<std::string, std::string>& types,
                           const std::string& path,
                           const DatasetConfig& config) {
  BagTopics t;
  t.proprio = ResolveTopic(types, path, config.proprio.topic,
                           "observation.proprio.topic");
  CheckType(types, path, t.proprio, "sensor_msgs/JointState");
  t.action = ResolveTopic(types, path, config.action.topic, "action.topic");
  CheckType(types, path, t.action, config.action.type);
  for (const VectorTopicConfig& v : config.vectors) {
    t.vectors.push_back(
        ResolveTopic(types, path, v.topic, "observation.vectors." + v.key));
    CheckType(types, path, t.vectors.back(), v.type);
  }
  const std::vector<std::string> cameras = config.image.topics();
  for (size_t c = 0; c < cameras.size(); ++c) {
    t.images.push_back(ResolveTopic(
        types, path, cameras[c],
        c == 0
            ? std::string("observation.image.topic")
            : "observation.image.more_topics[" + std::to_string(c - 1) + "]"));
    if (types.at(t.images.back()) != "sensor_msgs/CompressedImage") {
      CheckType(types, path, t.images.back(), "sensor_msgs/Image");
    }
  }
  if (!config.reward_topic.empty()) {
    t.reward = ResolveTopic(types, path, config.reward_topic, "reward_topic");
    CheckType(types, path, t.reward, "oril_msgs/TaskStatus");
  }
  try {
    t.episode =
        ResolveTopic(types, path, config.episode_topic, "episode_topic");
    CheckType(types, path, t.episode, "oril_msgs/EpisodeEvent");
  } catch (const BagConversionError&) {
    t.episode.clear();  // no events: the bag is one episode
  }
  if (!config.transforms.empty()) {
    for (const char* tf : {"/tf", "/tf_static"}) {
      if (types.count(tf)) t.tf.push_back(tf);
    }
    if (t.tf.empty()) {
      throw BagConversionError(path, "/tf",
                               "the bag has no /tf or /tf_static, needed by "
                               "observation.transforms");
    }
  }
  return t;
}

// One message of the action topic: its stamp and action; for an action
// inferred from joint states, the joint sample it is inferred from.
std::pair<int64_t, std::vector<float>> ReadAction(
    const rosbag::MessageInstance& m, const ActionConfig& a,
    const std::vector<bool>& action_mask, const std::string& path) {
  const std::string& topic = m.getTopic();
  if (a.type == "oril_msgs/ActionCommand") {
    const auto msg = m.instantiate<oril_msgs::ActionCommand>();
    const int64_t t = StampOf(*msg, m);
    return {t, Converted(path, topic, t,
                         [&] { return ActionFromCommand(*msg, a.joints); })};
  }
  if (a.type == kJointVelocityType) {
    // No kinova_msgs here: the bytes, checked by the type's md5sum.
    const int64_t t = Nanoseconds(m.getTime());
    if (m.getMD5Sum() != kJointVelocityMd5) {
      throw BagConversionError(
          path, topic,
          "kinova_msgs/JointVelocity with md5sum " + m.getMD5Sum() +
              ", expected the kinova-ros driver's " + kJointVelocityMd5);
    }
    std::vector<uint8_t> bytes(m.size());
    ros::serialization::OStream stream(bytes.data(),
                                       static_cast<uint32_t>(m.size()));
    m.write(stream);
    return {t, Converted(path, topic, t, [&] {
              return ActionFromKinovaJointVelocity(bytes, a.joints.size());
            })};
  }
  if (a.type == "sensor_msgs/JointState") {
    const auto msg = m.instantiate<sensor_msgs::JointState>();
    const int64_t t = StampOf(*msg, m);
    return {t, Converted(path, topic, t, [&] {
              // Inferred: samples now, velocities below.
              return a.inferred() ? JointSample(*msg, a.joints, action_mask)
                                  : ActionFromJointState(*msg, a.joints,
                                                         a.joint_state_field);
            })};
  }
  const auto msg = m.instantiate<std_msgs::Float64MultiArray>();
  const int64_t t = Nanoseconds(m.getTime());
  return {t, Converted(path, topic, t,
                       [&] { return ActionFromMultiArray(*msg, a.joints); })};
}

// Percentiles of one stream's ages over an episode's kept steps.
StreamAge SummariseAges(const std::string& topic, std::vector<int64_t> ages) {
  StreamAge out;
  out.topic = topic;
  if (ages.empty()) return out;
  std::sort(ages.begin(), ages.end());
  const auto at = [&ages](double q) {
    const auto i =
        static_cast<size_t>(q * static_cast<double>(ages.size() - 1));
    return static_cast<double>(ages[i]) * 1e-9;
  };
  out.p50 = at(0.5);
  out.p99 = at(0.99);
  out.max = static_cast<double>(ages.back()) * 1e-9;
  return out;
}

// One bag's conversion, stage by stage: the topics the config reads
// (resolved and type-checked at construction), every message of them
// (ReadMessages), the action streams made ready (PrepareActions), then each
// episode's steps, ages and rewards (CutEpisodes).
class BagConversion {
 public:
  BagConversion(rosbag::Bag& bag, const std::string& path,
                const DatasetConfig& config, std::vector<int64_t>* vector_sizes)
      : bag_(bag),
        path_(path),
        config_(config),
        vector_sizes_(*vector_sizes),
        topics_(ResolveBagTopics(TopicTypes(bag), path, config)),
        // Every observation message of the bag, and the tf cache with every
        // transform. A cache sized by the bag's duration would not do: its
        // record times need not span its stamps (a recorder may write a
        // whole lockstep episode within one clock tick).
        streams_(config, StreamTopics(topics_),
                 std::numeric_limits<size_t>::max(), kTfCacheSeconds),
        action_mask_(PositionRateMask(config.action.joints, config.action)),
        appended_mask_(
            PositionRateMask(config.action.inferred_joints, config.action)) {}

  // Reads every message of the topics the config reads into the streams.
  void ReadMessages() {
    std::vector<std::string> wanted = {topics_.proprio, topics_.action};
    for (const std::string& t : topics_.vectors) wanted.push_back(t);
    for (const std::string& t : topics_.tf) wanted.push_back(t);
    for (const std::string& t : topics_.images) wanted.push_back(t);
    for (const std::string& t : {topics_.reward, topics_.episode}) {
      if (!t.empty()) wanted.push_back(t);
    }
    rosbag::View view(bag_, rosbag::TopicQuery(wanted));
    for (const rosbag::MessageInstance& m : view) ReadMessage(m);
  }

  // Sorts the action-side streams, infers velocities where configured,
  // and resolves the transforms' frames in the robot's namespace.
  void PrepareActions() {
    actions_.Sort();
    if (config_.action.inferred()) {
      actions_ = InferredVelocities(actions_, action_mask_);
    }
    inferred_samples_.Sort();
    inferred_rates_ = InferredVelocities(inferred_samples_, appended_mask_);
    rewards_.Sort();
    if (actions_.stamps.empty()) {
      throw BagConversionError(path_, topics_.action, "holds no messages");
    }
    // Frames of a namespaced robot carry its namespace as prefix.
    robot_ns_ = NamespaceOf(topics_.proprio, config_.proprio.topic);
    std::vector<std::pair<std::string, std::string>> frames;
    for (const TransformConfig& tc : config_.transforms) {
      frames.emplace_back(ResolveFrame(streams_, robot_ns_, tc.parent),
                          ResolveFrame(streams_, robot_ns_, tc.child));
    }
    streams_.SetFrames(frames);
  }

  // The bag's episodes (cut at its START/END events), each with at least
  // one step.
  std::vector<ConvertedEpisode> CutEpisodes() {
    std::vector<ConvertedEpisode> episodes;
    for (const EpisodeSpan& span : EpisodeSpans(events_, path_)) {
      ConvertedEpisode episode = EpisodeOf(span);
      AddSteps(span, &episode);
      AttachRewards(&episode);
      if (!episode.steps.empty()) episodes.push_back(std::move(episode));
    }
    return episodes;
  }

 private:
  static std::map<std::string, std::string> TopicTypes(rosbag::Bag& bag) {
    std::map<std::string, std::string> types;
    rosbag::View everything(bag);
    for (const rosbag::ConnectionInfo* c : everything.getConnections()) {
      types[c->topic] = c->datatype;
    }
    return types;
  }

  static std::vector<std::string> StreamTopics(const BagTopics& topics) {
    std::vector<std::string> stream_topics = {topics.proprio};
    stream_topics.insert(stream_topics.end(), topics.vectors.begin(),
                         topics.vectors.end());
    stream_topics.insert(stream_topics.end(), topics.images.begin(),
                         topics.images.end());
    return stream_topics;
  }

  // The index of `topic` among the cameras; images.size() if none.
  size_t CameraOf(const std::string& topic) const {
    return static_cast<size_t>(
        std::find(topics_.images.begin(), topics_.images.end(), topic) -
        topics_.images.begin());
  }

  void ReadImage(size_t camera, const rosbag::MessageInstance& m) {
    const std::string& topic = m.getTopic();
    const int width = config_.image.width, height = config_.image.height;
    if (m.getDataType() == "sensor_msgs/CompressedImage") {
      const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
      const int64_t t = StampOf(*msg, m);
      streams_.AddImage(camera, t,
                        StreamEntry::Image(Converted(path_, topic, t, [&] {
                          return CompressedImageToRgb(*msg, width, height);
                        })));
    } else {
      const auto msg = m.instantiate<sensor_msgs::Image>();
      const int64_t t = StampOf(*msg, m);
      streams_.AddImage(camera, t,
                        StreamEntry::Image(Converted(path_, topic, t, [&] {
                          return ImageToRgb(*msg, width, height);
                        })));
    }
  }

  void ReadMessage(const rosbag::MessageInstance& m) {
    const std::string& topic = m.getTopic();
    if (topic == topics_.proprio || topic == topics_.action) {
      // One topic may be both (actions inferred from joint states).
      if (topic == topics_.proprio) ReadProprio(m);
      if (topic == topics_.action) {
        auto [t, action] = ReadAction(m, config_.action, action_mask_, path_);
        actions_.Add(t, std::move(action));
      }
    } else if (const size_t camera = CameraOf(topic);
               camera < topics_.images.size()) {
      ReadImage(camera, m);
    } else if (topic == topics_.reward) {
      const auto msg = m.instantiate<oril_msgs::TaskStatus>();
      rewards_.Add(StampOf(*msg, m), msg->reward);
    } else if (topic == topics_.episode) {
      events_.push_back(*m.instantiate<oril_msgs::EpisodeEvent>());
    } else if (topic == "/tf" || topic == "/tf_static") {
      streams_.AddTf(*m.instantiate<tf2_msgs::TFMessage>(),
                     topic == "/tf_static");
    } else {
      for (size_t i = 0; i < topics_.vectors.size(); ++i) {
        if (topic == topics_.vectors[i]) ReadVector(m, i);
      }
    }
  }

  void ReadProprio(const rosbag::MessageInstance& m) {
    const std::string& topic = m.getTopic();
    const auto msg = m.instantiate<sensor_msgs::JointState>();
    const int64_t t = StampOf(*msg, m);
    streams_.AddProprio(t, StreamEntry::Values(Converted(path_, topic, t, [&] {
                          return JointStateToVector(*msg,
                                                    config_.proprio.joints,
                                                    config_.proprio.fields);
                        })));
    if (!config_.action.inferred_joints.empty()) {
      inferred_samples_.Add(t, Converted(path_, topic, t, [&] {
                              return JointSample(*msg,
                                                 config_.action.inferred_joints,
                                                 appended_mask_);
                            }));
    }
  }

  // A message of config.vectors[i]; its size fixes the entry's size when
  // the config leaves it to the data.
  void ReadVector(const rosbag::MessageInstance& m, size_t i) {
    const std::string& topic = m.getTopic();
    int64_t t = Nanoseconds(m.getTime());
    std::vector<float> values;
    DispatchVectorType(config_.vectors[i].type, [&](auto type) {
      using M = typename decltype(type)::Type;
      const auto msg = m.instantiate<M>();
      t = VectorStamp(*msg, t);
      values = Converted(path_, topic, t, [&] { return VectorValues(*msg); });
    });
    int64_t& size = vector_sizes_[i];
    if (size == 0) size = static_cast<int64_t>(values.size());
    if (static_cast<int64_t>(values.size()) != size) {
      throw BagConversionError(path_, topic,
                               "message at t=" + std::to_string(t * 1e-9) +
                                   " s has " + std::to_string(values.size()) +
                                   " values, expected " + std::to_string(size));
    }
    streams_.AddVector(i, t, StreamEntry::Values(std::move(values)));
  }

  ConvertedEpisode EpisodeOf(const EpisodeSpan& span) const {
    ConvertedEpisode episode;
    episode.id = span.start.episode_id;
    episode.bag = path_;
    episode.source = span.start.source;
    episode.task = span.start.task;
    episode.robot = robot_ns_;
    episode.outcome = span.outcome;
    episode.complete = span.complete;
    return episode;
  }

  static void Drop(ConvertedEpisode* episode, const std::string& reason) {
    if (episode->dropped_steps++ == 0) episode->drop_reason = reason;
  }

  // The span's steps at the step times (one per action message, or per
  // step_period), each with its action and observation, and the ages of
  // the messages they used.
  void AddSteps(const EpisodeSpan& span, ConvertedEpisode* episode) {
    const int64_t period =
        static_cast<int64_t>(std::llround(config_.step_period * 1e9));
    // Ages of the messages used, per stream: proprio, vectors, images.
    const size_t vectors_count = config_.vectors.size();
    std::vector<std::vector<int64_t>> ages(1 + vectors_count +
                                           topics_.images.size());
    std::vector<int64_t> step_ages(ages.size(), 0);
    for (const auto& [t, a] :
         StepTimes(actions_.stamps, span.begin, span.end, period)) {
      if (a < 0) {
        Drop(episode, "no " + topics_.action +
                          " message in the step period before the "
                          "step (step_period)");
        continue;
      }
      ConvertedStep step;
      step.stamp = t;
      step.action = actions_.values[static_cast<size_t>(a)];
      if (!config_.action.inferred_joints.empty()) {
        // The joint-state period [t_k, t_k+1) holding the step.
        const int64_t r = LatestAtOrBefore(inferred_rates_.stamps, t,
                                           std::numeric_limits<int64_t>::max());
        if (r < 0 || t >= inferred_samples_.stamps.back()) {
          Drop(episode, "no " + topics_.proprio +
                            " period around the step for "
                            "action.inferred_joints");
          continue;
        }
        step.action.insert(step.action.end(), inferred_rates_.values[r].begin(),
                           inferred_rates_.values[r].end());
      }
      AssemblyFailure failure;
      std::string detail;
      std::optional<AssembledObservation> observation =
          streams_.Assemble(t, &failure, &detail);
      if (!observation && failure == AssemblyFailure::kNonFinite) {
        // Only a transform can be: every message was checked as read.
        throw BagConversionError(path_, "/tf", detail);
      }
      if (!observation) {
        Drop(episode, detail);
        continue;
      }
      step.observation = std::move(observation->observation);
      for (size_t k = 0; k < observation->used.size(); ++k) {
        step_ages[k] = t - observation->used[k];
      }
      episode->steps.push_back(std::move(step));
      for (size_t k = 0; k < ages.size(); ++k) {
        ages[k].push_back(step_ages[k]);
      }
    }
    episode->ages.push_back(SummariseAges(topics_.proprio, ages[0]));
    for (size_t i = 0; i < vectors_count; ++i) {
      episode->ages.push_back(SummariseAges(topics_.vectors[i], ages[1 + i]));
    }
    for (size_t c = 0; c < topics_.images.size(); ++c) {
      episode->ages.push_back(
          SummariseAges(topics_.images[c], ages[1 + vectors_count + c]));
    }
  }

  // Ground truth of (s_t, a_t, s_t+1) is the status of s_t+1; the last
  // step has no successor and keeps its own. Steps without one are dropped.
  void AttachRewards(ConvertedEpisode* episode) const {
    if (topics_.reward.empty()) return;
    const int64_t tolerance =
        static_cast<int64_t>(config_.alignment_tolerance * 1e9);
    std::vector<ConvertedStep> kept;
    for (size_t s = 0; s < episode->steps.size(); ++s) {
      const int64_t next =
          episode->steps[std::min(s + 1, episode->steps.size() - 1)].stamp;
      const int64_t r = LatestAtOrBefore(rewards_.stamps, next, tolerance);
      if (r < 0) {
        Drop(episode, "no " + topics_.reward + " within tolerance");
        continue;
      }
      episode->steps[s].reward = rewards_.values[r];
      kept.push_back(std::move(episode->steps[s]));
    }
    episode->steps = std::move(kept);
  }

  rosbag::Bag& bag_;
  const std::string& path_;
  const DatasetConfig& config_;
  std::vector<int64_t>& vector_sizes_;
  const BagTopics topics_;
  ObservationStreams streams_;
  const std::vector<bool> action_mask_, appended_mask_;
  // inferred_samples_: of action.inferred_joints, from the proprio topic.
  Stream<std::vector<float>> actions_, inferred_samples_, inferred_rates_;
  Stream<float> rewards_;
  std::vector<oril_msgs::EpisodeEvent> events_;
  std::string robot_ns_;
};

}  // namespace

BagConversionError::BagConversionError(const std::string& bag,
                                       const std::string& topic,
                                       const std::string& why)
    : std::runtime_error("bag '" + bag + "'" +
                         (topic.empty() ? "" : ", topic '" + topic + "'") +
                         ": " + why),
      bag_(bag),
      topic_(topic) {}

std::vector<ConvertedEpisode> ConvertBag(const std::string& path,
                                         const DatasetConfig& config,
                                         std::vector<int64_t>* vector_sizes) {
  vector_sizes->resize(config.vectors.size(), 0);
  for (size_t i = 0; i < config.vectors.size(); ++i) {
    if ((*vector_sizes)[i] == 0) (*vector_sizes)[i] = config.vectors[i].size;
  }
  try {
    const std::unique_ptr<rosbag::Bag, LockedBagDeleter> bag =
        OpenBagLocked(path);
    BagConversion conversion(*bag, path, config, vector_sizes);
    conversion.ReadMessages();
    conversion.PrepareActions();
    return conversion.CutEpisodes();
  } catch (const rosbag::BagException& error) {
    throw BagConversionError(path, "", UnreadableBag(path, error.what()));
  } catch (const ros::Exception& error) {
    throw BagConversionError(path, "", UnreadableBag(path, error.what()));
  }
}

}  // namespace oril_learning
