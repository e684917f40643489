#include "oril_learning/core/config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "oril_learning/core/yaml_map_reader.h"

namespace oril_learning {
namespace {

using MapReader = YamlMapReader;

const std::vector<std::string> kBaselineNames{"mean", "max"};
const std::vector<std::string> kWeightNames{"binary", "exp"};
const std::vector<std::string> kDeterministicActionNames{"mode", "mean"};
const std::vector<std::string> kScheduleNames{"joint", "two_phase"};

void Require(bool ok, const std::string& key, const std::string& rule) {
  if (!ok) {
    throw std::invalid_argument("config key '" + key + "' must be " + rule);
  }
}

}  // namespace

AgentKind AgentKindOf(const std::string& name, const std::string& parameter) {
  using Learner = AgentKind::Learner;
  using Reward = AgentKind::Reward;
  static const std::vector<AgentKind> kKinds = {
      {"FR", Learner::kCrr, Reward::kFlat, false},
      {"ORIL_R", Learner::kCrr, Reward::kClassifier, false},
      {"ORIL_P", Learner::kCrr, Reward::kPositiveUnlabeled, false},
      {"ORIL_T", Learner::kCrr, Reward::kTrail, false},
      {"CRR_GT", Learner::kCrr, Reward::kGroundTruth, false},
      {"BC_pos", Learner::kBc, Reward::kNone, true},
      {"BC_all", Learner::kBc, Reward::kNone, false},
  };
  const std::string canonical = name == "ORIL" ? "ORIL_P" : name;
  for (const AgentKind& kind : kKinds) {
    if (kind.name == canonical) return kind;
  }
  throw std::invalid_argument(
      "parameter '" + parameter + "': unknown agent '" + name +
      "' (expected FR, ORIL_R, ORIL_P, ORIL, ORIL_T, CRR_GT, BC_pos, BC_all)");
}

std::string CanonicalAgentName(const std::string& name,
                               const std::string& parameter) {
  return AgentKindOf(name, parameter).name;
}

AgentConfig AgentConfigFromYaml(const std::string& yaml,
                                const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(source + ": not valid YAML (" + error.what() +
                                ")");
  }
  AgentConfig config;
  MapReader top(root, "", source);
  top.Read("agent", &config.agent);
  top.Read("seed", &config.seed);
  top.Read("device", &config.runtime.device);
  top.Read("intra_op_threads", &config.runtime.intra_op_threads);
  top.Read("blas_threads", &config.runtime.blas_threads);

  MapReader network = top.Child("network");
  network.Read("preset", &config.network_preset);
  NetworkConfig& n = config.network;
  n = NetworkPreset(config.network_preset, source + ": network.preset");
  network.Read("state_embedding", &n.state_embedding);
  network.Read("cnn_channels", &n.cnn_channels);
  network.Read("image_embedding", &n.image_embedding);
  network.Read("torso_width", &n.torso_width);
  network.Read("torso_blocks", &n.torso_blocks);
  network.Read("mixture_components", &n.mixture_components);
  network.Read("min_scale", &n.min_scale);
  network.Read("nll_beta", &n.nll_beta);
  network.ReadChoice("deterministic_action", kDeterministicActionNames,
                     &n.deterministic_action);
  network.Read("atoms", &n.atoms);
  network.Read("v_min", &n.v_min);
  network.Read("v_max", &n.v_max);
  network.Finish();

  MapReader batch = top.Child("batch");
  batch.Read("expert", &config.batch.expert);
  batch.Read("unlabeled_1", &config.batch.unlabeled_1);
  batch.Read("unlabeled_2", &config.batch.unlabeled_2);
  batch.Read("early", &config.batch.early);
  batch.Finish();

  MapReader reward = top.Child("reward");
  RewardConfig& r = config.reward;
  reward.Read("eta", &r.eta);
  reward.Read("non_negative", &r.non_negative);
  reward.Read("learning_rate", &r.learning_rate);
  reward.Read("gradient_clip", &r.gradient_clip);
  reward.Read("split_unlabeled", &r.split_unlabeled);
  reward.Read("early_steps", &r.early_steps);
  reward.Read("observation_keys", &r.observation_keys);
  MapReader augmentation = reward.Child("augmentation");
  augmentation.Read("enabled", &r.augmentation.enabled);
  augmentation.Read("image_shift", &r.augmentation.image_shift);
  augmentation.Read("brightness", &r.augmentation.brightness);
  augmentation.Read("channel_shift", &r.augmentation.channel_shift);
  augmentation.Read("state_noise", &r.augmentation.state_noise);
  augmentation.Finish();
  reward.Finish();

  MapReader crr = top.Child("crr");
  CrrConfig& c = config.crr;
  crr.Read("discount", &c.discount);
  crr.Read("target_update_period", &c.target_update_period);
  crr.Read("action_samples", &c.action_samples);
  crr.ReadChoice("baseline", kBaselineNames, &c.baseline);
  crr.ReadChoice("weights", kWeightNames, &c.weights);
  crr.Read("beta", &c.beta);
  crr.Read("weight_clip", &c.weight_clip);
  crr.Read("learning_rate", &c.learning_rate);
  crr.Read("gradient_clip", &c.gradient_clip);
  crr.ReadChoice("schedule", kScheduleNames, &c.schedule);
  crr.Read("reward_steps", &c.reward_steps);
  crr.Finish();

  MapReader bc = top.Child("bc");
  bc.Read("learning_rate", &config.bc.learning_rate);
  bc.Read("gradient_clip", &config.bc.gradient_clip);
  bc.Read("batch_size", &config.bc.batch_size);
  bc.Finish();
  top.Finish();

  try {
    config.agent = CanonicalAgentName(config.agent, source + ": agent");
    ValidateAgentConfig(config);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(source + ": " + error.what());
  }
  return config;
}

AgentConfig LoadAgentConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument("cannot read config file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return AgentConfigFromYaml(text.str(), path);
}

std::string AgentConfigToYaml(const AgentConfig& config) {
  YAML::Emitter out;
  const NetworkConfig& n = config.network;
  const RewardConfig& r = config.reward;
  const CrrConfig& c = config.crr;
  out << YAML::BeginMap;
  out << YAML::Key << "agent" << YAML::Value << config.agent;
  out << YAML::Key << "seed" << YAML::Value << config.seed;
  out << YAML::Key << "device" << YAML::Value << config.runtime.device;
  out << YAML::Key << "intra_op_threads" << YAML::Value
      << config.runtime.intra_op_threads;
  out << YAML::Key << "blas_threads" << YAML::Value
      << config.runtime.blas_threads;
  out << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "preset" << YAML::Value << config.network_preset;
  out << YAML::Key << "state_embedding" << YAML::Value << n.state_embedding;
  out << YAML::Key << "cnn_channels" << YAML::Value << YAML::Flow
      << n.cnn_channels;
  out << YAML::Key << "image_embedding" << YAML::Value << n.image_embedding;
  out << YAML::Key << "torso_width" << YAML::Value << n.torso_width;
  out << YAML::Key << "torso_blocks" << YAML::Value << n.torso_blocks;
  out << YAML::Key << "mixture_components" << YAML::Value
      << n.mixture_components;
  out << YAML::Key << "min_scale" << YAML::Value << n.min_scale;
  out << YAML::Key << "nll_beta" << YAML::Value << n.nll_beta;
  out << YAML::Key << "deterministic_action" << YAML::Value
      << kDeterministicActionNames[static_cast<size_t>(n.deterministic_action)];
  out << YAML::Key << "atoms" << YAML::Value << n.atoms;
  out << YAML::Key << "v_min" << YAML::Value << n.v_min;
  out << YAML::Key << "v_max" << YAML::Value << n.v_max;
  out << YAML::EndMap;
  out << YAML::Key << "batch" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "expert" << YAML::Value << config.batch.expert;
  out << YAML::Key << "unlabeled_1" << YAML::Value << config.batch.unlabeled_1;
  out << YAML::Key << "unlabeled_2" << YAML::Value << config.batch.unlabeled_2;
  out << YAML::Key << "early" << YAML::Value << config.batch.early;
  out << YAML::EndMap;
  out << YAML::Key << "reward" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "eta" << YAML::Value << r.eta;
  out << YAML::Key << "non_negative" << YAML::Value << r.non_negative;
  out << YAML::Key << "learning_rate" << YAML::Value << r.learning_rate;
  out << YAML::Key << "gradient_clip" << YAML::Value << r.gradient_clip;
  out << YAML::Key << "split_unlabeled" << YAML::Value << r.split_unlabeled;
  out << YAML::Key << "early_steps" << YAML::Value << r.early_steps;
  out << YAML::Key << "observation_keys" << YAML::Value << YAML::Flow
      << r.observation_keys;
  out << YAML::Key << "augmentation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "enabled" << YAML::Value << r.augmentation.enabled;
  out << YAML::Key << "image_shift" << YAML::Value
      << r.augmentation.image_shift;
  out << YAML::Key << "brightness" << YAML::Value << r.augmentation.brightness;
  out << YAML::Key << "channel_shift" << YAML::Value
      << r.augmentation.channel_shift;
  out << YAML::Key << "state_noise" << YAML::Value
      << r.augmentation.state_noise;
  out << YAML::EndMap << YAML::EndMap;
  out << YAML::Key << "crr" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "discount" << YAML::Value << c.discount;
  out << YAML::Key << "target_update_period" << YAML::Value
      << c.target_update_period;
  out << YAML::Key << "action_samples" << YAML::Value << c.action_samples;
  out << YAML::Key << "baseline" << YAML::Value
      << kBaselineNames[static_cast<size_t>(c.baseline)];
  out << YAML::Key << "weights" << YAML::Value
      << kWeightNames[static_cast<size_t>(c.weights)];
  out << YAML::Key << "beta" << YAML::Value << c.beta;
  out << YAML::Key << "weight_clip" << YAML::Value << c.weight_clip;
  out << YAML::Key << "learning_rate" << YAML::Value << c.learning_rate;
  out << YAML::Key << "gradient_clip" << YAML::Value << c.gradient_clip;
  out << YAML::Key << "schedule" << YAML::Value
      << kScheduleNames[static_cast<size_t>(c.schedule)];
  out << YAML::Key << "reward_steps" << YAML::Value << c.reward_steps;
  out << YAML::EndMap;
  out << YAML::Key << "bc" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "learning_rate" << YAML::Value << config.bc.learning_rate;
  out << YAML::Key << "gradient_clip" << YAML::Value << config.bc.gradient_clip;
  out << YAML::Key << "batch_size" << YAML::Value << config.bc.batch_size;
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void ValidateAgentConfig(const AgentConfig& config) {
  CanonicalAgentName(config.agent);
  const NetworkConfig& n = config.network;
  Require(n.state_embedding >= 1, "network.state_embedding", ">= 1");
  Require(!n.cnn_channels.empty(), "network.cnn_channels", "non-empty");
  for (int64_t channels : n.cnn_channels) {
    Require(channels >= 1, "network.cnn_channels", "all >= 1");
  }
  Require(n.image_embedding >= 1, "network.image_embedding", ">= 1");
  Require(n.torso_width >= 1, "network.torso_width", ">= 1");
  Require(n.torso_blocks >= 0, "network.torso_blocks", ">= 0");
  Require(n.mixture_components >= 1, "network.mixture_components", ">= 1");
  Require(n.min_scale > 0.0, "network.min_scale", "> 0");
  Require(n.nll_beta >= 0.0 && n.nll_beta <= 1.0, "network.nll_beta",
          "in [0, 1]");
  Require(n.atoms >= 2, "network.atoms", ">= 2");
  Require(n.v_max > n.v_min, "network.v_max", "> network.v_min");
  Require(config.batch.expert >= 1, "batch.expert", ">= 1");
  Require(config.batch.unlabeled_1 >= 1, "batch.unlabeled_1", ">= 1");
  Require(config.batch.unlabeled_2 >= 1, "batch.unlabeled_2", ">= 1");
  Require(config.batch.early >= 1, "batch.early", ">= 1");
  const RewardConfig& r = config.reward;
  Require(r.eta > 0.0 && r.eta < 1.0, "reward.eta", "in (0, 1)");
  Require(r.learning_rate > 0.0, "reward.learning_rate", "> 0");
  Require(r.gradient_clip > 0.0, "reward.gradient_clip", "> 0");
  Require(r.early_steps >= 1, "reward.early_steps", ">= 1");
  Require(r.augmentation.image_shift >= 0, "reward.augmentation.image_shift",
          ">= 0");
  Require(r.augmentation.brightness >= 0.0, "reward.augmentation.brightness",
          ">= 0");
  Require(r.augmentation.channel_shift >= 0.0,
          "reward.augmentation.channel_shift", ">= 0");
  Require(r.augmentation.state_noise >= 0.0, "reward.augmentation.state_noise",
          ">= 0");
  const CrrConfig& c = config.crr;
  Require(c.discount >= 0.0 && c.discount < 1.0, "crr.discount", "in [0, 1)");
  Require(c.target_update_period >= 1, "crr.target_update_period", ">= 1");
  Require(c.action_samples >= 1, "crr.action_samples", ">= 1");
  Require(c.beta > 0.0, "crr.beta", "> 0");
  Require(c.weight_clip > 0.0, "crr.weight_clip", "> 0");
  Require(c.learning_rate > 0.0, "crr.learning_rate", "> 0");
  Require(c.gradient_clip > 0.0, "crr.gradient_clip", "> 0");
  Require(c.reward_steps >= 0, "crr.reward_steps", ">= 0");
  Require(config.bc.learning_rate > 0.0, "bc.learning_rate", "> 0");
  Require(config.bc.gradient_clip > 0.0, "bc.gradient_clip", "> 0");
  Require(config.bc.batch_size >= 1, "bc.batch_size", ">= 1");
}

}  // namespace oril_learning
