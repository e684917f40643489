#include "oril_learning/core/dataset_config.h"

#include <oril_msgs/robot_frames.h>

#include <fstream>
#include <sstream>

#include "oril_learning/core/yaml_map_reader.h"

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

BagSelection ReadSelection(YamlMapReader reader) {
  BagSelection selection;
  reader.Read("bags", &selection.bags);
  reader.Read("sources", &selection.sources);
  reader.Finish();
  return selection;
}

}  // namespace

DatasetConfig ParseDatasetConfig(const std::string& yaml,
                                 const std::string& origin) {
  DatasetConfig config;
  YamlMapReader top(YamlMapReader::Parse(yaml, origin), "", origin);
  config.demonstrations = ReadSelection(top.Child("demonstrations"));
  config.unlabeled = ReadSelection(top.Child("unlabeled"));
  top.Read("episode_topic", &config.episode_topic);
  top.Read("alignment_tolerance", &config.alignment_tolerance);
  top.Read("reward_topic", &config.reward_topic);
  top.Read("cache_dir", &config.cache_dir);
  top.Read("verify_cache", &config.verify_cache);
  top.Read("conversion_threads", &config.conversion_threads);
  if (config.conversion_threads < 0) {
    throw top.KeyError("conversion_threads", "must be >= 0 (0: one per core)");
  }
  top.Read("strict", &config.strict);

  YamlMapReader observation = top.Child("observation");
  {
    YamlMapReader proprio = observation.Child("proprio");
    proprio.Read("topic", &config.proprio.topic);
    proprio.Read("joints", &config.proprio.joints);
    proprio.Read("fields", &config.proprio.fields);
    for (const std::string& field : config.proprio.fields) {
      if (!Contains(kJointStateFields, field)) {
        throw proprio.KeyError("fields", "has '" + field + "', expected " +
                                             Joined(kJointStateFields));
      }
    }
    if (config.proprio.joints.empty()) {
      throw proprio.KeyError("joints", "must list at least one joint");
    }
    proprio.Finish();
  }
  for (YamlMapReader item : observation.Children("vectors")) {
    VectorTopicConfig vector;
    item.Read("key", &vector.key);
    item.Read("topic", &vector.topic);
    item.Read("type", &vector.type);
    item.Read("size", &vector.size);
    if (vector.key.empty()) throw item.KeyError("key", "must be set");
    if (vector.topic.empty()) throw item.KeyError("topic", "must be set");
    if (!Contains(kVectorTypes, vector.type)) {
      throw item.KeyError(
          "type", "is '" + vector.type + "', expected " + Joined(kVectorTypes));
    }
    if (vector.size < 0) throw item.KeyError("size", "must be >= 0");
    item.Finish();
    config.vectors.push_back(vector);
  }
  for (YamlMapReader item : observation.Children("transforms")) {
    TransformConfig transform;
    item.Read("key", &transform.key);
    item.Read("parent", &transform.parent);
    item.Read("child", &transform.child);
    item.Read("rotation", &transform.rotation);
    if (transform.key.empty() || transform.parent.empty() ||
        transform.child.empty()) {
      throw item.KeyError("key", "parent and child must all be set");
    }
    item.Finish();
    config.transforms.push_back(transform);
  }
  {
    YamlMapReader image = observation.Child("image");
    image.Read("topic", &config.image.topic);
    image.Read("width", &config.image.width);
    image.Read("height", &config.image.height);
    image.Read("max_age", &config.image.max_age);
    if (config.image.width <= 0 || config.image.height <= 0) {
      throw image.KeyError("width", "and height must be > 0");
    }
    if (!(config.image.max_age >= 0.0)) {
      throw image.KeyError("max_age", "must be >= 0 [s]");
    }
    image.Finish();
  }
  observation.Finish();

  {
    YamlMapReader action = top.Child("action");
    action.Read("topic", &config.action.topic);
    action.Read("type", &config.action.type);
    action.Read("joints", &config.action.joints);
    action.Read("joint_state_field", &config.action.joint_state_field);
    action.Read("inferred_joints", &config.action.inferred_joints);
    action.Read("position_rate_joints", &config.action.position_rate_joints);
    if (!Contains(kActionTypes, config.action.type)) {
      throw action.KeyError("type", "is '" + config.action.type +
                                        "', expected " + Joined(kActionTypes));
    }
    if (config.action.joints.empty()) {
      throw action.KeyError("joints", "must list at least one joint");
    }
    if (config.action.type == "kinova_msgs/JointVelocity" &&
        config.action.joints.size() > 7) {
      throw action.KeyError(
          "joints",
          "names joint1.. of kinova_msgs/JointVelocity in order: at "
          "most 7 (the fingers are not in it)");
    }
    if (!Contains(kJointStateFields, config.action.joint_state_field) &&
        config.action.joint_state_field != kInferredVelocityField) {
      throw action.KeyError("joint_state_field",
                            "expected " + Joined(kJointStateFields) + " or " +
                                kInferredVelocityField);
    }
    if (config.action.inferred() && !config.action.inferred_joints.empty()) {
      throw action.KeyError("inferred_joints",
                            "must be empty when the whole action is "
                            "inferred (joint_state_field: " +
                                std::string(kInferredVelocityField) + ")");
    }
    for (const std::string& joint : config.action.inferred_joints) {
      if (!Contains(config.proprio.joints, joint)) {
        throw action.KeyError("inferred_joints",
                              "names '" + joint +
                                  "', which observation.proprio.joints "
                                  "does not");
      }
      if (Contains(config.action.joints, joint)) {
        throw action.KeyError("inferred_joints",
                              "names '" + joint + "', also in action.joints");
      }
    }
    for (const std::string& joint : config.action.position_rate_joints) {
      const bool inferred =
          Contains(config.action.inferred_joints, joint) ||
          (config.action.inferred() && Contains(config.action.joints, joint));
      if (!inferred) {
        throw action.KeyError(
            "position_rate_joints",
            "names '" + joint + "', which is not an inferred joint");
      }
    }
    action.Finish();
  }
  top.Finish();

  if (config.demonstrations.bags.empty()) {
    throw std::invalid_argument(origin +
                                ": key 'demonstrations.bags' must list at "
                                "least one bag or glob");
  }
  if (config.unlabeled.bags.empty()) {
    throw std::invalid_argument(
        origin + ": key 'unlabeled.bags' must list at least one bag or glob");
  }
  if (!(config.alignment_tolerance >= 0.0)) {
    throw std::invalid_argument(origin +
                                ": key 'alignment_tolerance' must be >= 0 [s]");
  }
  return config;
}

std::string DatasetConfigToYaml(const DatasetConfig& c) {
  YAML::Emitter out;
  const auto selection = [&out](const char* key, const BagSelection& s) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "bags" << YAML::Value << YAML::Flow << s.bags;
    out << YAML::Key << "sources" << YAML::Value << YAML::Flow << s.sources;
    out << YAML::EndMap;
  };
  out << YAML::BeginMap;
  selection("demonstrations", c.demonstrations);
  selection("unlabeled", c.unlabeled);
  out << YAML::Key << "episode_topic" << YAML::Value << c.episode_topic;
  out << YAML::Key << "observation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "proprio" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "topic" << YAML::Value << c.proprio.topic;
  out << YAML::Key << "joints" << YAML::Value << YAML::Flow << c.proprio.joints;
  out << YAML::Key << "fields" << YAML::Value << YAML::Flow << c.proprio.fields;
  out << YAML::EndMap;
  out << YAML::Key << "vectors" << YAML::Value << YAML::BeginSeq;
  for (const VectorTopicConfig& v : c.vectors) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "key" << YAML::Value
        << v.key << YAML::Key << "topic" << YAML::Value << v.topic << YAML::Key
        << "type" << YAML::Value << v.type << YAML::Key << "size" << YAML::Value
        << v.size << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "transforms" << YAML::Value << YAML::BeginSeq;
  for (const TransformConfig& t : c.transforms) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "key" << YAML::Value
        << t.key << YAML::Key << "parent" << YAML::Value << t.parent
        << YAML::Key << "child" << YAML::Value << t.child << YAML::Key
        << "rotation" << YAML::Value << t.rotation << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "image" << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "topic" << YAML::Value << c.image.topic << YAML::Key
      << "width" << YAML::Value << c.image.width << YAML::Key << "height"
      << YAML::Value << c.image.height << YAML::Key << "max_age" << YAML::Value
      << c.image.max_age << YAML::EndMap;
  out << YAML::EndMap;
  out << YAML::Key << "action" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "topic" << YAML::Value << c.action.topic;
  out << YAML::Key << "type" << YAML::Value << c.action.type;
  out << YAML::Key << "joints" << YAML::Value << YAML::Flow << c.action.joints;
  out << YAML::Key << "inferred_joints" << YAML::Value << YAML::Flow
      << c.action.inferred_joints;
  out << YAML::Key << "position_rate_joints" << YAML::Value << YAML::Flow
      << c.action.position_rate_joints;
  out << YAML::Key << "joint_state_field" << YAML::Value
      << c.action.joint_state_field;
  out << YAML::EndMap;
  out << YAML::Key << "alignment_tolerance" << YAML::Value
      << c.alignment_tolerance;
  out << YAML::Key << "reward_topic" << YAML::Value << c.reward_topic;
  out << YAML::Key << "cache_dir" << YAML::Value << c.cache_dir;
  out << YAML::Key << "verify_cache" << YAML::Value << c.verify_cache;
  out << YAML::Key << "conversion_threads" << YAML::Value
      << c.conversion_threads;
  out << YAML::Key << "strict" << YAML::Value << c.strict;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

DatasetConfig LoadDatasetConfig(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw std::invalid_argument("cannot read dataset config '" + path + "'");
  }
  std::stringstream text;
  text << file.rdbuf();
  return ParseDatasetConfig(text.str(), path);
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
