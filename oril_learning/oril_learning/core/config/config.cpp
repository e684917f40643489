#include "oril_learning/core/config/config.h"

#include <yaml-cpp/yaml.h>

#include <set>
#include <sstream>
#include <stdexcept>

#include "oril_learning/core/config/config_keys.h"
#include "oril_learning/core/config/yaml_map_reader.h"
#include "oril_learning/core/runtime/text_file.h"

namespace oril_learning {
namespace {

using MapReader = YamlMapReader;

const std::vector<std::string> kBaselineNames{"mean", "max"};
const std::vector<std::string> kWeightNames{"binary", "exp"};
const std::vector<std::string> kScheduleNames{"joint", "two_phase"};
const std::vector<std::string> kPuLossNames{"log", "sigmoid",
                                            "bounded_negative"};

void Require(bool ok, const std::string& key, const std::string& rule) {
  if (!ok) {
    throw std::invalid_argument("config key '" + key + "' must be " + rule);
  }
}

// The keys of an augmentation section (reward.augmentation,
// input_augmentation).
template <typename Augmentation, typename Keys>
void VisitAugmentationKeys(Augmentation& a, Keys& keys) {
  keys.Key("enabled", a.enabled);
  keys.Key("image_shift", a.image_shift);
  keys.Key("brightness", a.brightness);
  keys.Key("channel_shift", a.channel_shift);
  keys.Key("state_noise", a.state_noise);
}

void RequireAugmentation(const AugmentationConfig& a,
                         const std::string& section) {
  Require(a.image_shift >= 0, section + ".image_shift", ">= 0");
  Require(a.brightness >= 0.0, section + ".brightness", ">= 0");
  Require(a.channel_shift >= 0.0, section + ".channel_shift", ">= 0");
  Require(a.state_noise >= 0.0, section + ".state_noise", ">= 0");
}

// Every key of an agent config, each named once, in file order: the reader
// and the writer walk this table (config_keys.h). `Config` is AgentConfig
// for reading, const AgentConfig for writing.
template <typename Config, typename Keys>
void VisitAgentKeys(Config& config, Keys& keys, const std::string& source) {
  keys.Key("agent", config.agent);
  keys.Key("seed", config.seed);
  keys.Key("unlabeled_split_seed", config.unlabeled_split_seed);
  keys.Key("init_seed", config.init_seed);
  keys.Key("device", config.runtime.device);
  keys.Key("intra_op_threads", config.runtime.intra_op_threads);
  keys.Key("blas_threads", config.runtime.blas_threads);
  keys.Key("update_threads", config.update_threads);
  keys.Key("policy_average", config.policy_average);
  keys.Section("network", [&](auto& network) {
    network.Key("preset", config.network_preset);
    auto& n = config.network;
    if constexpr (Keys::kReads) {
      // The preset first; the keys below override its values.
      n = NetworkPreset(config.network_preset, source + ": network.preset");
    }
    ForEachNetworkField([&](const auto& field) {
      if constexpr (IsNetworkChoice<std::decay_t<decltype(field)>>::value) {
        network.Choice(field.name, *field.names, n.*field.member);
      } else {
        network.Key(field.name, n.*field.member);
      }
    });
  });
  keys.Section("batch", [&](auto& batch) {
    batch.Key("expert", config.batch.expert);
    batch.Key("unlabeled_1", config.batch.unlabeled_1);
    batch.Key("unlabeled_2", config.batch.unlabeled_2);
    batch.Key("early", config.batch.early);
  });
  keys.Section("reward", [&](auto& reward) {
    auto& r = config.reward;
    reward.Key("eta", r.eta);
    reward.Choice("pu_loss", kPuLossNames, r.pu_loss);
    reward.Key("non_negative", r.non_negative);
    reward.Key("learning_rate", r.learning_rate);
    reward.Key("gradient_clip", r.gradient_clip);
    reward.Key("split_unlabeled", r.split_unlabeled);
    reward.Key("early_steps", r.early_steps);
    reward.Key("observation_keys", r.observation_keys);
    reward.Key("average", r.average);
    reward.Section("augmentation", [&](auto& augmentation) {
      VisitAugmentationKeys(r.augmentation, augmentation);
    });
  });
  keys.Section("crr", [&](auto& crr) {
    auto& c = config.crr;
    crr.Key("discount", c.discount);
    crr.Key("target_update_period", c.target_update_period);
    crr.Key("n_step", c.n_step);
    crr.Key("action_samples", c.action_samples);
    crr.Choice("baseline", kBaselineNames, c.baseline);
    crr.Choice("weights", kWeightNames, c.weights);
    crr.Key("beta", c.beta);
    crr.Key("weight_clip", c.weight_clip);
    crr.Key("learning_rate", c.learning_rate);
    crr.Key("gradient_clip", c.gradient_clip);
    crr.Choice("schedule", kScheduleNames, c.schedule);
    crr.Key("reward_steps", c.reward_steps);
    crr.Key("reward_cache", c.reward_cache);
  });
  keys.Section("bc", [&](auto& bc) {
    bc.Key("learning_rate", config.bc.learning_rate);
    bc.Key("gradient_clip", config.bc.gradient_clip);
    bc.Key("batch_size", config.bc.batch_size);
  });
  keys.Section("input_augmentation", [&](auto& augmentation) {
    VisitAugmentationKeys(config.input_augmentation, augmentation);
  });
  keys.Section("auxiliary", [&](auto& auxiliary) {
    auxiliary.Key("final_state", config.auxiliary.final_state);
    auxiliary.Key("episode_contrast", config.auxiliary.episode_contrast);
    auxiliary.Key("contrast_pairs", config.auxiliary.contrast_pairs);
  });
}

// A seed of one part of training: its own, or the training seed at -1.
uint64_t SeedOr(int64_t seed, const AgentConfig& config) {
  return seed < 0 ? config.seed : static_cast<uint64_t>(seed);
}

}  // namespace

const std::vector<AgentKind>& AgentKinds() {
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
  return kKinds;
}

std::string AgentKindsYaml() {
  std::ostringstream out;
  out << std::boolalpha;
  for (const AgentKind& kind : AgentKinds()) {
    const char* learner = "crr";
    switch (kind.learner) {
      case AgentKind::Learner::kCrr:
        learner = "crr";
        break;
      case AgentKind::Learner::kBc:
        learner = "bc";
        break;
    }
    out << kind.name << ": {learner: " << learner
        << ", learns_reward: " << kind.learns_reward()
        << ", demonstrations_only: " << kind.demonstrations_only << "}\n";
  }
  return out.str();
}

AgentKind AgentKindOf(const std::string& name, const std::string& parameter) {
  const std::string canonical = name == "ORIL" ? "ORIL_P" : name;
  for (const AgentKind& kind : AgentKinds()) {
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
  KeyReader keys(MapReader(root, "", source));
  VisitAgentKeys(config, keys, source);
  keys.Finish();

  try {
    config.agent = CanonicalAgentName(config.agent, source + ": agent");
    ValidateAgentConfig(config);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(source + ": " + error.what());
  }
  return config;
}

AgentConfig LoadAgentConfig(const std::string& path) {
  const std::optional<std::string> text = TryReadTextFile(path);
  if (!text) {
    throw std::invalid_argument("cannot read config file '" + path + "'");
  }
  return AgentConfigFromYaml(*text, path);
}

std::string AgentConfigToYaml(const AgentConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  KeyWriter keys(&out);
  VisitAgentKeys(config, keys, "");
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

uint64_t UnlabeledSplitSeed(const AgentConfig& config) {
  return SeedOr(config.unlabeled_split_seed, config);
}

uint64_t InitSeed(const AgentConfig& config) {
  return SeedOr(config.init_seed, config);
}

void ValidateAgentConfig(const AgentConfig& config) {
  CanonicalAgentName(config.agent);
  Require(config.runtime.intra_op_threads >= 0, "intra_op_threads",
          ">= 0 (0 = by input)");
  Require(config.update_threads >= 0 && config.update_threads <= 2,
          "update_threads", "0 (auto), 1 or 2");
  Require(config.unlabeled_split_seed >= -1, "unlabeled_split_seed",
          ">= -1 (-1 = seed)");
  Require(config.init_seed >= -1, "init_seed", ">= -1 (-1 = seed)");
  Require(config.policy_average >= 0.0 && config.policy_average < 1.0,
          "policy_average", "in [0, 1) (0 = off)");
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
  Require(r.average >= 0.0 && r.average < 1.0, "reward.average",
          "in [0, 1) (0 = off)");
  RequireAugmentation(r.augmentation, "reward.augmentation");
  const CrrConfig& c = config.crr;
  Require(c.discount >= 0.0 && c.discount < 1.0, "crr.discount", "in [0, 1)");
  Require(c.target_update_period >= 1, "crr.target_update_period", ">= 1");
  Require(c.n_step >= 1, "crr.n_step", ">= 1");
  Require(c.action_samples >= 1, "crr.action_samples", ">= 1");
  Require(c.beta > 0.0, "crr.beta", "> 0");
  Require(c.weight_clip > 0.0, "crr.weight_clip", "> 0");
  Require(c.learning_rate > 0.0, "crr.learning_rate", "> 0");
  Require(c.gradient_clip > 0.0, "crr.gradient_clip", "> 0");
  Require(c.reward_steps >= 0, "crr.reward_steps", ">= 0");
  Require(config.bc.learning_rate > 0.0, "bc.learning_rate", "> 0");
  Require(config.bc.gradient_clip > 0.0, "bc.gradient_clip", "> 0");
  Require(config.bc.batch_size >= 1, "bc.batch_size", ">= 1");
  RequireAugmentation(config.input_augmentation, "input_augmentation");
  Require(config.auxiliary.final_state >= 0.0, "auxiliary.final_state", ">= 0");
  Require(config.auxiliary.episode_contrast >= 0.0,
          "auxiliary.episode_contrast", ">= 0");
  Require(config.auxiliary.contrast_pairs >= 2, "auxiliary.contrast_pairs",
          ">= 2");
}

}  // namespace oril_learning
