#include "oril_learning/core/data/dataset_config.h"

#include <oril_msgs/robot_frames.h>

#include <algorithm>
#include <utility>

#include "oril_learning/core/config/config_keys.h"
#include "oril_learning/core/config/yaml_map_reader.h"
#include "oril_learning/core/runtime/text_file.h"
#include "oril_recorder/episode_labels.h"

namespace oril_learning {

bool ActionConfig::inferred() const {
  return type == "sensor_msgs/JointState" &&
         joint_state_field == kInferredVelocityField;
}

std::vector<std::string> ActionConfig::names() const {
  std::vector<std::string> all = joints;
  all.insert(all.end(), inferred_joints.begin(), inferred_joints.end());
  return all;
}
namespace {

const std::vector<std::string> kJointStateFields = {"position", "velocity",
                                                    "effort"};
const std::vector<std::string> kVectorTypes = {"geometry_msgs/PoseArray",
                                               "std_msgs/Float64MultiArray",
                                               "std_msgs/Float32MultiArray"};
const std::vector<std::string> kActionTypes = {
    "oril_msgs/ActionCommand", "std_msgs/Float64MultiArray",
    "sensor_msgs/JointState", "kinova_msgs/JointVelocity"};

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  for (const std::string& n : names) {
    if (n == name) return true;
  }
  return false;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Every key of a dataset config, each named once, in file order: the reader
// and the writer walk this table (config_keys.h). `Config` is DatasetConfig
// for reading, const DatasetConfig for writing.
template <typename Config, typename Keys>
void VisitDatasetKeys(Config& c, Keys& keys) {
  const auto selection = [](auto& bags) {
    return [&bags](auto& k) {
      k.Key("bags", bags.bags);
      k.Key("sources", bags.sources);
      k.Key("labels", bags.labels);
    };
  };
  keys.Section("demonstrations", selection(c.demonstrations));
  keys.Section("unlabeled", selection(c.unlabeled));
  keys.Key("episode_topic", c.episode_topic);
  keys.Section("observation", [&](auto& observation) {
    observation.Section("proprio", [&](auto& proprio) {
      proprio.Key("topic", c.proprio.topic);
      proprio.Key("joints", c.proprio.joints);
      proprio.Key("fields", c.proprio.fields);
    });
    observation.List("vectors", c.vectors, [](auto& k, auto& vector) {
      k.Key("key", vector.key);
      k.Key("topic", vector.topic);
      k.Key("type", vector.type);
      k.Key("size", vector.size);
    });
    observation.List("transforms", c.transforms, [](auto& k, auto& transform) {
      k.Key("key", transform.key);
      k.Key("parent", transform.parent);
      k.Key("child", transform.child);
      k.Key("rotation", transform.rotation);
    });
    observation.FlowSection("image", [&](auto& image) {
      image.Key("topic", c.image.topic);
      image.Key("more_topics", c.image.more_topics);
      image.Key("width", c.image.width);
      image.Key("height", c.image.height);
      image.Key("max_age", c.image.max_age);
    });
  });
  keys.Section("action", [&](auto& action) {
    action.Key("topic", c.action.topic);
    action.Key("type", c.action.type);
    action.Key("joints", c.action.joints);
    action.Key("inferred_joints", c.action.inferred_joints);
    action.Key("position_rate_joints", c.action.position_rate_joints);
    action.Key("joint_state_field", c.action.joint_state_field);
  });
  keys.Key("alignment_tolerance", c.alignment_tolerance);
  keys.Key("step_period", c.step_period);
  keys.Key("reward_topic", c.reward_topic);
  keys.Key("cache_dir", c.cache_dir);
  keys.Key("verify_cache", c.verify_cache);
  keys.Key("conversion_threads", c.conversion_threads);
  keys.Key("strict", c.strict);
}

// The checks of the values read, each error naming its key.
void ValidateObservation(const DatasetConfig& config,
                         const std::string& origin) {
  const std::string proprio = "observation.proprio.";
  for (const std::string& field : config.proprio.fields) {
    if (!Contains(kJointStateFields, field)) {
      throw YamlMapReader::KeyError(
          origin, proprio + "fields",
          "has '" + field + "', expected " + Joined(kJointStateFields));
    }
  }
  if (config.proprio.joints.empty()) {
    throw YamlMapReader::KeyError(origin, proprio + "joints",
                                  "must list at least one joint");
  }
  for (size_t i = 0; i < config.vectors.size(); ++i) {
    const VectorTopicConfig& vector = config.vectors[i];
    const std::string item = "observation.vectors[" + std::to_string(i) + "].";
    if (vector.key.empty())
      throw YamlMapReader::KeyError(origin, item + "key", "must be set");
    if (vector.topic.empty()) {
      throw YamlMapReader::KeyError(origin, item + "topic", "must be set");
    }
    if (!Contains(kVectorTypes, vector.type)) {
      throw YamlMapReader::KeyError(
          origin, item + "type",
          "is '" + vector.type + "', expected " + Joined(kVectorTypes));
    }
    if (vector.size < 0)
      throw YamlMapReader::KeyError(origin, item + "size", "must be >= 0");
  }
  for (size_t i = 0; i < config.transforms.size(); ++i) {
    const TransformConfig& transform = config.transforms[i];
    if (transform.key.empty() || transform.parent.empty() ||
        transform.child.empty()) {
      throw YamlMapReader::KeyError(
          origin, "observation.transforms[" + std::to_string(i) + "].key",
          "parent and child must all be set");
    }
  }
  if (config.image.width <= 0 || config.image.height <= 0) {
    throw YamlMapReader::KeyError(origin, "observation.image.width",
                                  "and height must be > 0");
  }
  const std::vector<std::string> cameras = config.image.topics();
  for (size_t i = 0; i < config.image.more_topics.size(); ++i) {
    const std::string& topic = config.image.more_topics[i];
    const std::string key =
        "observation.image.more_topics[" + std::to_string(i) + "]";
    if (config.image.topic.empty()) {
      throw YamlMapReader::KeyError(origin, key,
                                    "needs observation.image.topic");
    }
    if (topic.empty()) throw YamlMapReader::KeyError(origin, key, "is empty");
    if (std::count(cameras.begin(), cameras.end(), topic) > 1) {
      throw YamlMapReader::KeyError(origin, key,
                                    "'" + topic + "' is listed twice");
    }
  }
  if (!(config.image.max_age >= 0.0)) {
    throw YamlMapReader::KeyError(origin, "observation.image.max_age",
                                  "must be >= 0 [s]");
  }
}

void ValidateAction(const DatasetConfig& config, const std::string& origin) {
  const ActionConfig& action = config.action;
  const auto error = [&origin](const std::string& key, const std::string& why) {
    return YamlMapReader::KeyError(origin, "action." + key, why);
  };
  if (!Contains(kActionTypes, action.type)) {
    throw error("type",
                "is '" + action.type + "', expected " + Joined(kActionTypes));
  }
  if (action.joints.empty()) {
    throw error("joints", "must list at least one joint");
  }
  if (action.type == "kinova_msgs/JointVelocity" && action.joints.size() > 7) {
    throw error("joints",
                "names joint1.. of kinova_msgs/JointVelocity in order: at "
                "most 7 (the fingers are not in it)");
  }
  if (!Contains(kJointStateFields, action.joint_state_field) &&
      action.joint_state_field != kInferredVelocityField) {
    throw error("joint_state_field", "expected " + Joined(kJointStateFields) +
                                         " or " + kInferredVelocityField);
  }
  if (action.inferred() && !action.inferred_joints.empty()) {
    throw error("inferred_joints",
                "must be empty when the whole action is inferred "
                "(joint_state_field: " +
                    std::string(kInferredVelocityField) + ")");
  }
  for (const std::string& joint : action.inferred_joints) {
    if (!Contains(config.proprio.joints, joint)) {
      throw error(
          "inferred_joints",
          "names '" + joint + "', which observation.proprio.joints does not");
    }
    if (Contains(action.joints, joint)) {
      throw error("inferred_joints",
                  "names '" + joint + "', also in action.joints");
    }
  }
  for (const std::string& joint : action.position_rate_joints) {
    const bool inferred = Contains(action.inferred_joints, joint) ||
                          (action.inferred() && Contains(action.joints, joint));
    if (!inferred) {
      throw error("position_rate_joints",
                  "names '" + joint + "', which is not an inferred joint");
    }
  }
}

}  // namespace

std::vector<std::string> ImageConfig::topics() const {
  if (topic.empty()) return {};
  std::vector<std::string> all{topic};
  all.insert(all.end(), more_topics.begin(), more_topics.end());
  return all;
}

int ImageConfig::tiled_width() const {
  return width * static_cast<int>(1 + more_topics.size());
}

DatasetConfig ParseDatasetConfig(const std::string& yaml,
                                 const std::string& origin) {
  DatasetConfig config;
  KeyReader keys(YamlMapReader(YamlMapReader::Parse(yaml, origin), "", origin));
  VisitDatasetKeys(config, keys);
  keys.Finish();

  if (config.conversion_threads < 0) {
    throw YamlMapReader::KeyError(origin, "conversion_threads",
                                  "must be >= 0 (0: one per core)");
  }
  ValidateObservation(config, origin);
  ValidateAction(config, origin);
  if (config.demonstrations.bags.empty()) {
    throw YamlMapReader::KeyError(origin, "demonstrations.bags",
                                  "must list at least one bag or glob");
  }
  if (config.unlabeled.bags.empty()) {
    throw YamlMapReader::KeyError(origin, "unlabeled.bags",
                                  "must list at least one bag or glob");
  }
  for (const auto& [key, selection] :
       {std::pair<const char*, const BagSelection*>{"demonstrations.labels",
                                                    &config.demonstrations},
        {"unlabeled.labels", &config.unlabeled}}) {
    for (const std::string& label : selection->labels) {
      if (!Contains(oril_recorder::SelectableLabels(), label)) {
        throw YamlMapReader::KeyError(
            origin, key,
            "names '" + label + "', expected " +
                Joined(oril_recorder::SelectableLabels()));
      }
    }
  }
  if (!(config.alignment_tolerance >= 0.0)) {
    throw YamlMapReader::KeyError(origin, "alignment_tolerance",
                                  "must be >= 0 [s]");
  }
  if (!(config.step_period >= 0.0) || !std::isfinite(config.step_period)) {
    throw YamlMapReader::KeyError(
        origin, "step_period", "must be >= 0 [s] (0 = one step per command)");
  }
  return config;
}

std::string DatasetConfigToYaml(const DatasetConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  KeyWriter keys(&out);
  VisitDatasetKeys(config, keys);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

DatasetConfig LoadDatasetConfig(const std::string& path) {
  const std::optional<std::string> text = TryReadTextFile(path);
  if (!text) {
    throw std::invalid_argument("cannot read dataset config '" + path + "'");
  }
  return ParseDatasetConfig(*text, path);
}

bool PrefixTransformFrames(const std::string& prefix, DatasetConfig* config) {
  if (oril_msgs::RobotId(prefix).empty()) return false;
  for (TransformConfig& t : config->transforms) {
    t.parent = oril_msgs::RobotFrame(prefix, t.parent);
    t.child = oril_msgs::RobotFrame(prefix, t.child);
  }
  return !config->transforms.empty();
}

}  // namespace oril_learning
