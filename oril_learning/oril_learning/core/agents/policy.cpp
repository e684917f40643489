#include "oril_learning/core/agents/policy.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <c10/core/InferenceMode.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/core/networks/network_input.h"
#include "oril_learning/core/runtime/artifact_manifest.h"
#include "oril_learning/core/runtime/text_file.h"
#include "oril_learning/core/runtime/torch_runtime.h"

namespace oril_learning {
namespace {

using nlohmann::json;

// "[B, H, W, 3]" as ATen prints sizes, "(none)" for an undefined tensor.
std::string ShapeText(const at::Tensor& tensor) {
  return tensor.defined() ? c10::str(tensor.sizes()) : "(none)";
}

json NetworkToJson(const NetworkConfig& network) {
  json j = json::object();
  ForEachNetworkField([&](const auto& field) {
    const auto& value = network.*field.member;
    if constexpr (IsNetworkChoice<std::decay_t<decltype(field)>>::value) {
      j[field.name] = (*field.names)[static_cast<size_t>(value)];
    } else if (field.in_policy) {
      j[field.name] = value;
    }
  });
  return j;
}

// The enum value whose name `j[key]` holds; the first name when the key is
// absent (an artifact written before the choice existed).
template <typename Enum>
Enum ChoiceFromJson(const json& j, const char* key,
                    const std::vector<std::string>& names) {
  const std::string name = j.value(key, names.front());
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  std::string expected;
  for (const std::string& n : names) expected += " " + n;
  throw std::runtime_error(std::string("network.") + key + " is '" + name +
                           "', expected one of:" + expected);
}

NetworkConfig NetworkFromJson(const json& j) {
  NetworkConfig network;
  ForEachNetworkField([&](const auto& field) {
    auto& value = network.*field.member;
    using Value = std::decay_t<decltype(value)>;
    if constexpr (IsNetworkChoice<std::decay_t<decltype(field)>>::value) {
      // Artifacts written before a choice existed take its first name.
      value = ChoiceFromJson<Value>(j, field.name, *field.names);
    } else if (field.in_policy) {
      value = j.at(field.name).template get<Value>();
    }
  });
  return network;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

at::Tensor FloatTensor(const std::vector<float>& values) {
  return at::tensor(values, at::kFloat);
}

// A list of numbers; a null (how JSON writers store NaN) or another
// non-number names the field.
std::vector<float> Numbers(const json& parent, const char* key,
                           const std::string& field) {
  std::vector<float> out;
  for (const json& value : parent.at(key)) {
    if (!value.is_number()) {
      throw std::runtime_error("field '" + field + "' entry " +
                               std::to_string(out.size()) + " is " +
                               value.dump() + ", expected a finite number");
    }
    out.push_back(value.get<float>());
  }
  return out;
}

// `size` finite entries (> 0 with `positive`): a NaN in the normalisation
// would turn every action into NaN, a zero std into inf.
void CheckValues(const std::vector<float>& values, size_t size,
                 const std::string& field, const std::string& source,
                 bool positive = false) {
  if (values.size() != size) {
    throw std::runtime_error(source + ": field '" + field + "' has " +
                             std::to_string(values.size()) +
                             " entries, expected " + std::to_string(size));
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || (positive && !(values[i] > 0.0f))) {
      throw std::runtime_error(source + ": field '" + field + "' entry " +
                               std::to_string(i) + " is " +
                               std::to_string(values[i]) + ", expected a " +
                               (positive ? "positive" : "finite") + " value");
    }
  }
}

}  // namespace

std::string Describe(const ObservationSpec& spec) {
  std::string out;
  for (const auto& [key, size] : spec.vector_keys) {
    out += (out.empty() ? "" : " + ") + key + " " + std::to_string(size);
  }
  if (spec.has_image()) {
    out += " + image " + std::to_string(spec.image_width) + "x" +
           std::to_string(spec.image_height);
  }
  return out;
}

std::string PolicySpecToJson(const PolicySpec& spec) {
  json vectors = json::array();
  for (const auto& key : spec.observation.vector_keys) {
    vectors.push_back({{"name", key.first}, {"size", key.second}});
  }
  json image = nullptr;
  if (spec.observation.has_image()) {
    image = {{"name", spec.observation.image_key},
             {"height", spec.observation.image_height},
             {"width", spec.observation.image_width},
             {"encoding", "rgb8"}};
  }
  const json j = {
      {"format_version", kPolicyFormatVersion},
      {"architecture", "oril_learning/ObservationEncoder+PolicyNet(GMM)"},
      {"agent", spec.agent},
      {"step", spec.step},
      {"observation", {{"vectors", vectors}, {"image", image}}},
      {"action",
       {{"names", spec.action_names},
        {"low", spec.action_low},
        {"high", spec.action_high}}},
      {"normalization",
       {{"state_mean", spec.state_mean},
        {"state_std", spec.state_std},
        {"action_mean", spec.action_mean},
        {"action_std", spec.action_std}}},
      {"network", NetworkToJson(spec.network)}};
  return j.dump(2) + "\n";
}

PolicySpec PolicySpecFromJson(const std::string& text,
                              const std::string& source) {
  PolicySpec spec;
  try {
    const json j = json::parse(text);
    if (j.at("format_version").get<int>() != kPolicyFormatVersion) {
      throw std::runtime_error("unsupported format_version " +
                               j.at("format_version").dump());
    }
    spec.agent = j.at("agent").get<std::string>();
    spec.step = j.at("step").get<int64_t>();
    for (const json& entry : j.at("observation").at("vectors")) {
      spec.observation.vector_keys.emplace_back(
          entry.at("name").get<std::string>(), entry.at("size").get<int64_t>());
    }
    const json& image = j.at("observation").at("image");
    if (!image.is_null()) {
      spec.observation.image_key = image.at("name").get<std::string>();
      spec.observation.image_height = image.at("height").get<int64_t>();
      spec.observation.image_width = image.at("width").get<int64_t>();
    }
    const json& action = j.at("action");
    spec.action_names = action.at("names").get<std::vector<std::string>>();
    spec.action_low = Numbers(action, "low", "action.low");
    spec.action_high = Numbers(action, "high", "action.high");
    const json& normalization = j.at("normalization");
    spec.state_mean =
        Numbers(normalization, "state_mean", "normalization.state_mean");
    spec.state_std =
        Numbers(normalization, "state_std", "normalization.state_std");
    spec.action_mean =
        Numbers(normalization, "action_mean", "normalization.action_mean");
    spec.action_std =
        Numbers(normalization, "action_std", "normalization.action_std");
    spec.network = NetworkFromJson(j.at("network"));
  } catch (const json::exception& error) {
    throw std::runtime_error(source + ": not a valid policy spec (" +
                             error.what() + ")");
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(source + ": " + error.what());
  }
  const size_t state_size = static_cast<size_t>(spec.observation.state_size());
  const size_t action_size = spec.action_names.size();
  if (action_size == 0) throw std::runtime_error(source + ": no actions");
  CheckValues(spec.state_mean, state_size, "normalization.state_mean", source);
  CheckValues(spec.state_std, state_size, "normalization.state_std", source,
              true);
  CheckValues(spec.action_mean, action_size, "normalization.action_mean",
              source);
  CheckValues(spec.action_std, action_size, "normalization.action_std", source,
              true);
  CheckValues(spec.action_low, action_size, "action.low", source);
  CheckValues(spec.action_high, action_size, "action.high", source);
  return spec;
}

void WritePolicyArtifact(const std::string& dir, const PolicySpec& spec,
                         const ObservationEncoder& encoder,
                         const PolicyNet& policy,
                         const std::string& dataset_yaml) {
  std::filesystem::create_directories(dir);
  // An export cut short leaves no manifest: it is refused, never trusted.
  RemoveManifest(dir);
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive encoder_archive, policy_archive;
  encoder->save(encoder_archive);
  policy->save(policy_archive);
  archive.write("encoder", encoder_archive);
  archive.write("policy", policy_archive);
  const std::filesystem::path base(dir);
  archive.save_to((base / kPolicyWeightsFile).string());
  std::vector<std::string> files = {kPolicyWeightsFile, kPolicySpecFile};
  WriteFile((base / kPolicySpecFile).string(), PolicySpecToJson(spec));
  if (!dataset_yaml.empty()) {
    WriteFile((base / kPolicyDatasetFile).string(), dataset_yaml);
    files.push_back(kPolicyDatasetFile);
  } else {
    std::filesystem::remove(base / kPolicyDatasetFile);
  }
  WriteManifest(dir, files);
}

void VerifyPolicyArtifact(const std::string& dir) {
  std::vector<std::string> required = {kPolicyWeightsFile, kPolicySpecFile};
  if (std::filesystem::exists(std::filesystem::path(dir) /
                              kPolicyDatasetFile)) {
    required.push_back(kPolicyDatasetFile);
  }
  VerifyManifest(dir, required, "policy artifact");
}

Policy::Policy(const std::string& dir, const std::string& device, uint64_t seed)
    : device_(ParseDevice(device, "policy device")) {
  VerifyPolicyArtifact(dir);
  const std::filesystem::path base(dir);
  const std::string spec_path = (base / kPolicySpecFile).string();
  const std::string weights_path = (base / kPolicyWeightsFile).string();
  spec_ = PolicySpecFromJson(ReadTextFile(spec_path), spec_path);
  const int64_t action_size = static_cast<int64_t>(spec_.action_names.size());
  try {
    encoder_ = ObservationEncoder(spec_.observation, spec_.network);
    policy_ = PolicyNet(encoder_->output_size(), action_size, spec_.network);
    torch::serialize::InputArchive archive;
    archive.load_from(weights_path);
    torch::serialize::InputArchive encoder_archive, policy_archive;
    archive.read("encoder", encoder_archive);
    archive.read("policy", policy_archive);
    LoadModuleChecked(*encoder_, encoder_archive, weights_path + " encoder");
    LoadModuleChecked(*policy_, policy_archive, weights_path + " policy");
  } catch (const c10::Error& error) {
    throw std::runtime_error(weights_path +
                             ": weights do not load into the architecture "
                             "the spec describes (" +
                             error.what_without_backtrace() + ")");
  }
  encoder_->to(device_);
  policy_->to(device_);
  encoder_->eval();
  policy_->eval();
  normalization_.state_mean = FloatTensor(spec_.state_mean).to(device_);
  normalization_.state_std = FloatTensor(spec_.state_std).to(device_);
  normalization_.action_mean = FloatTensor(spec_.action_mean).to(device_);
  normalization_.action_std = FloatTensor(spec_.action_std).to(device_);
  low_ = FloatTensor(spec_.action_low).to(device_);
  high_ = FloatTensor(spec_.action_high).to(device_);
  generator_ = device_.is_cpu() ? at::detail::createCPUGenerator(seed)
                                : at::globalContext().defaultGenerator(device_);
  if (!device_.is_cpu()) generator_.set_current_seed(seed);
}

std::vector<float> Policy::Act(const StepObservation& observation,
                               bool deterministic) {
  const ObservationSpec& spec = spec_.observation;
  std::vector<float> state;
  state.reserve(spec.state_size());
  for (const auto& key : spec.vector_keys) {
    const auto found = observation.vectors.find(key.first);
    if (found == observation.vectors.end()) {
      throw std::invalid_argument("policy: observation entry '" + key.first +
                                  "' missing");
    }
    if (static_cast<int64_t>(found->second.size()) != key.second) {
      throw std::invalid_argument(
          "policy: observation entry '" + key.first + "' has " +
          std::to_string(found->second.size()) + " values, expected " +
          std::to_string(key.second));
    }
    state.insert(state.end(), found->second.begin(), found->second.end());
  }
  ObservationBatch batch;
  batch.state = at::tensor(state, at::kFloat).view({1, spec.state_size()});
  if (spec.has_image()) {
    const size_t bytes =
        static_cast<size_t>(spec.image_height * spec.image_width * 3);
    if (observation.image.size() != bytes) {
      throw std::invalid_argument("policy: image '" + spec.image_key +
                                  "' has " +
                                  std::to_string(observation.image.size()) +
                                  " bytes, expected " + std::to_string(bytes));
    }
    batch.image =
        at::tensor(at::ArrayRef<uint8_t>(observation.image), at::kByte)
            .view({1, spec.image_height, spec.image_width, 3});
  }
  const at::Tensor action = ActBatch(batch, deterministic);
  return std::vector<float>(action.data_ptr<float>(),
                            action.data_ptr<float>() + action.numel());
}

at::Tensor Policy::ActBatch(const ObservationBatch& batch, bool deterministic) {
  const ObservationSpec& spec = spec_.observation;
  if (batch.state.dim() != 2 || batch.state.size(1) != spec.state_size()) {
    throw std::invalid_argument("policy: state batch has shape " +
                                ShapeText(batch.state) + ", expected [B, " +
                                std::to_string(spec.state_size()) + "]");
  }
  if (spec.has_image() &&
      (!batch.image.defined() || batch.image.dim() != 4 ||
       batch.image.size(0) != batch.state.size(0) ||
       batch.image.size(1) != spec.image_height ||
       batch.image.size(2) != spec.image_width || batch.image.size(3) != 3)) {
    throw std::invalid_argument("policy: image batch '" + spec.image_key +
                                "' has shape " + ShapeText(batch.image) +
                                ", expected [B, " +
                                std::to_string(spec.image_height) + ", " +
                                std::to_string(spec.image_width) + ", 3]");
  }
  if (!batch.state.isfinite().all().item<bool>()) {
    throw std::invalid_argument("policy: observation has NaN or inf");
  }
  // No autograd state at all (cheaper than NoGradGuard per op).
  c10::InferenceMode inference;
  const NetworkInput input = PrepareInput(batch, normalization_, device_);
  const GaussianMixture mixture =
      policy_->forward(encoder_->forward(input.state, input.image));
  const at::Tensor normalised =
      !deterministic ? GmmSample(mixture, 1, generator_)[0]
      : spec_.network.deterministic_action == DeterministicAction::kMean
          ? GmmMean(mixture)
          : GmmMode(mixture);
  const at::Tensor action = at::max(
      at::min(normalization_.DenormalizeAction(normalised), high_), low_);
  return action.to(at::kCPU).contiguous();
}

}  // namespace oril_learning
