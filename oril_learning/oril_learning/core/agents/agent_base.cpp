#include "oril_learning/core/agents/agent_base.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/data/sharding.h"
#include "oril_learning/core/runtime/artifact_manifest.h"
#include "oril_learning/core/runtime/text_file.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/core/training/distributed.h"

namespace oril_learning {
namespace {

using nlohmann::json;
constexpr int kCheckpointFormatVersion = 1;
// auxiliary.episode_contrast: the projection's width and the softmax
// temperature of the cosine similarities (SimCLR's 0.1).
constexpr int64_t kContrastProjection = 32;
constexpr double kContrastTemperature = 0.1;

std::vector<float> ToVector(const at::Tensor& tensor) {
  const at::Tensor host = tensor.to(at::kCPU).to(at::kFloat).contiguous();
  return std::vector<float>(host.data_ptr<float>(),
                            host.data_ptr<float>() + host.numel());
}

// splitmix64: a well-mixed seed from a few integers.
uint64_t MixSeed(uint64_t seed, uint64_t rank, uint64_t step) {
  uint64_t z = seed ^ (rank * 0x9e3779b97f4a7c15ULL) ^ (step << 32);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// intra_op_threads 0 (opt-in; the default is 1) picks by input: 2 threads
// (at most the machine's cores) with an image, else 1. Measured on 2 cores
// (README "Benchmark", threads): on an idle machine the CNN's oneDNN
// convolutions train 1.7-1.8x faster on 2 threads, the state MLPs 10-15%
// slower; beside other load every parallel region waits for a descheduled
// thread and pixels train 5x slower.
RuntimeOptions ResolveThreads(RuntimeOptions runtime,
                              const std::shared_ptr<const Dataset>& dataset) {
  if (runtime.intra_op_threads != 0 || !dataset) return runtime;
  constexpr int kPixelThreads = 2;
  runtime.intra_op_threads =
      dataset->spec().has_image() ? std::min(kPixelThreads, UsableCores()) : 1;
  return runtime;
}

}  // namespace

AgentBase::AgentBase(const AgentConfig& config,
                     std::shared_ptr<const Dataset> dataset,
                     std::shared_ptr<DataParallel> parallel)
    : kind_(AgentKindOf(config.agent)),
      name_(kind_.name),
      parallel_(std::move(parallel)),
      rank_(parallel_ ? parallel_->rank() : 0),
      world_size_(parallel_ ? parallel_->world_size() : 1),
      config_(PerRankBatch(config, world_size_)),
      dataset_(std::move(dataset)),
      device_(ConfigureRuntime(ResolveThreads(config.runtime, dataset_))) {
  if (!dataset_) throw std::invalid_argument("agent: no dataset");
  if (world_size_ > 1 && !device_.is_cpu()) {
    throw std::invalid_argument(
        "agent " + name_ +
        ": data-parallel training runs on device cpu only "
        "(Gloo; this build has no NCCL), not '" +
        config.runtime.device + "'");
  }
  const Normalization stats = Normalization::Compute(*dataset_);
  normalization_.state_mean = stats.state_mean.to(device_);
  normalization_.state_std = stats.state_std.to(device_);
  normalization_.action_mean = stats.action_mean.to(device_);
  normalization_.action_std = stats.action_std.to(device_);
  // Same split on every rank; each rank samples its own shard with its own
  // stream (seed + rank; rank 0 = a single-process run).
  split_ = SplitUnlabeled(*dataset_, UnlabeledSplitSeed(config));
  pools_ = ShardPools(*dataset_,
                      MakePools(*dataset_, split_, config.reward.early_steps),
                      rank_, world_size_, &shard_notes_);
  if (config.policy_average > 0.0) {
    // Built before the global generator is seeded below, so that every
    // network starts as it would with the average off; they start as copies.
    average_encoder_ = ObservationEncoder(dataset_->spec(), config.network);
    average_policy_ = PolicyNet(average_encoder_->output_size(),
                                dataset_->action_size(), config.network);
  }
  // Parameter initialisation draws from the global generator (and nothing
  // after it does: sampling and augmentation draw from generator_ and
  // host_generator_): seed it.
  torch::manual_seed(InitSeed(config));
  // After manual_seed, which seeds the CUDA default generator too.
  host_generator_ = at::detail::createCPUGenerator(config.seed + rank_);
  if (device_.is_cpu()) {
    generator_ = host_generator_;
  } else {
    generator_ = at::globalContext().defaultGenerator(device_);
    generator_.set_current_seed(config.seed + rank_);
  }
  encoder_ = ObservationEncoder(dataset_->spec(), config.network);
  policy_ = PolicyNet(encoder_->output_size(), dataset_->action_size(),
                      config.network);
  encoder_->to(device_);
  policy_->to(device_);
  if (average_policy_) {
    average_encoder_->to(device_);
    average_policy_->to(device_);
    CopyParameters(*encoder_, *average_encoder_);
    CopyParameters(*policy_, *average_policy_);
    average_updates_ =
        at::zeros({}, at::TensorOptions(at::kLong).device(device_));
    RegisterModule("average_encoder", average_encoder_.get());
    RegisterModule("average_policy", average_policy_.get());
    RegisterTensor("average_updates", &average_updates_);
  }
  if (config.auxiliary.final_state > 0.0) {
    if (!dataset_->spec().has_image()) {
      throw std::invalid_argument(
          "auxiliary.final_state predicts from the image, and the dataset "
          "has none (set it to 0)");
    }
    final_state_head_ = torch::nn::Linear(config.network.image_embedding,
                                          dataset_->spec().state_size());
    final_state_head_->to(device_);
    RegisterModule("final_state_head", final_state_head_.get());
  }
  if (config.auxiliary.episode_contrast > 0.0) {
    if (!dataset_->spec().has_image()) {
      throw std::invalid_argument(
          "auxiliary.episode_contrast compares images, and the dataset has "
          "none (set it to 0)");
    }
    std::vector<int64_t> episodes;
    for (const EpisodeInfo& e : dataset_->episodes()) {
      if (e.length < 2) continue;
      episodes.push_back(e.begin);
      episodes.push_back(e.length);
    }
    if (episodes.size() < 4) {
      throw std::invalid_argument(
          "auxiliary.episode_contrast needs at least 2 episodes of 2 or more "
          "steps");
    }
    contrast_episodes_ =
        at::tensor(episodes, at::kLong)
            .view({static_cast<int64_t>(episodes.size() / 2), 2});
    contrast_head_ =
        torch::nn::Linear(config.network.image_embedding, kContrastProjection);
    contrast_head_->to(device_);
    RegisterModule("episode_contrast_head", contrast_head_.get());
  }
}

at::Tensor AgentBase::EpisodeContrastLoss() {
  if (!contrast_head_) return {};
  const int64_t pairs =
      std::min(config_.auxiliary.contrast_pairs, contrast_episodes_.size(0));
  const at::Tensor picked = contrast_episodes_.index_select(
      0, at::randperm(contrast_episodes_.size(0), host_generator_, at::kLong)
             .narrow(0, 0, pairs));
  const at::Tensor begin = picked.select(1, 0), length = picked.select(1, 1);
  // Two steps of each episode, drawn apart (uniform over the episode).
  const auto draw = [&] {
    return begin + (at::rand({pairs}, host_generator_, at::kDouble) *
                    length.to(at::kDouble))
                       .floor()
                       .to(at::kLong)
                       .clamp_max(length - 1);
  };
  const at::Tensor steps = at::cat({draw(), draw()});
  const NetworkInput input =
      AugmentInput(Prepare(dataset_->Observations(steps)));
  const at::Tensor projected =
      contrast_head_->forward(encoder_->ImageFeatures(input.image));
  const at::Tensor z =
      projected / projected.norm(2, {1}, /*keepdim=*/true).clamp_min(1e-8);
  const at::Tensor logits =
      at::matmul(z.narrow(0, 0, pairs), z.narrow(0, pairs, pairs).t()) /
      kContrastTemperature;
  const at::Tensor labels =
      at::arange(pairs, logits.options().dtype(at::kLong));
  return (at::cross_entropy_loss(logits, labels) +
          at::cross_entropy_loss(logits.t(), labels)) *
         (0.5 * config_.auxiliary.episode_contrast);
}

at::Tensor AgentBase::FinalStateLoss(const at::Tensor& features,
                                     const TransitionBatch& batch) {
  if (!final_state_head_) return {};
  // The encoder's output ends with the image embedding.
  const int64_t width = config_.network.image_embedding;
  const at::Tensor image_features =
      features.narrow(1, features.size(1) - width, width);
  const at::Tensor target = normalization_.NormalizeState(
      dataset_->FinalStates(batch.step).to(device_));
  const at::Tensor expert = batch.is_expert.to(device_);
  const at::Tensor error =
      (final_state_head_->forward(image_features) - target).pow(2).mean(1);
  return (error * expert).sum() / expert.sum().clamp_min(1.0) *
         config_.auxiliary.final_state;
}

std::vector<at::Tensor> AgentBase::AuxiliaryParameters() const {
  std::vector<at::Tensor> parameters;
  for (const auto* head : {&final_state_head_, &contrast_head_}) {
    if (!*head) continue;
    for (const at::Tensor& p : (*head)->parameters()) parameters.push_back(p);
  }
  return parameters;
}

double AgentBase::AuxiliaryFlopsPerStep() const {
  if (!contrast_head_) return 0.0;
  const double images =
      2.0 * static_cast<double>(std::min(config_.auxiliary.contrast_pairs,
                                         contrast_episodes_.size(0)));
  return 3.0 * images * encoder_->ImageFlops();
}

void AgentBase::UpdatePolicyAverage() {
  if (!average_policy_) return;
  const double decay =
      AverageDecay(config_.policy_average, average_updates_.item<int64_t>());
  MoveAverage(*encoder_, *average_encoder_, decay);
  MoveAverage(*policy_, *average_policy_, decay);
  average_updates_ += 1;
}

void AgentBase::BroadcastInitialState() {
  if (!parallel_) return;
  std::vector<at::Tensor> state;
  for (const auto& [key, module] : modules_) {
    for (const at::Tensor& p : module->parameters()) state.push_back(p);
    for (const at::Tensor& b : module->buffers()) state.push_back(b);
  }
  parallel_->Broadcast(state);
}

void AgentBase::GatherRankStates() {
  if (!parallel_) return;
  std::vector<at::Tensor> states =
      parallel_->AllGather(host_generator_.get_state());
  if (rank_ == 0) {
    rank_rng_states_ = std::move(states);
    gathered_step_ = step_;
  }
}

void AgentBase::SyncGradients(const std::vector<at::Tensor>& parameters) {
  if (parallel_) parallel_->AverageGradients(parameters);
}

std::function<void(const std::vector<at::Tensor>&)> AgentBase::GradientHook() {
  if (!parallel_) return {};
  return [parallel = parallel_](const std::vector<at::Tensor>& parameters) {
    parallel->AverageGradients(parameters);
  };
}

void AgentBase::RegisterModule(const std::string& key,
                               torch::nn::Module* module) {
  modules_.emplace_back(key, module);
}

void AgentBase::RegisterOptimizer(const std::string& key,
                                  torch::optim::Optimizer* optimizer) {
  optimizers_.emplace_back(key, optimizer);
}

void AgentBase::RegisterTensor(const std::string& key, at::Tensor* tensor) {
  tensors_.emplace_back(key, tensor);
}

std::string AgentBase::Signature() const {
  const ObservationSpec& spec = dataset_->spec();
  json vectors = json::array();
  for (const auto& key : spec.vector_keys) {
    vectors.push_back({key.first, key.second});
  }
  const NetworkConfig& n = config_.network;
  // Every size the weights depend on, in the table's order (choices apart).
  json network = json::array();
  ForEachNetworkField([&](const auto& field) {
    if constexpr (!IsNetworkChoice<std::decay_t<decltype(field)>>::value) {
      network.push_back(n.*field.member);
    }
  });
  json signature =
      json({{"agent", name_},
            {"vectors", vectors},
            {"image", {spec.image_key, spec.image_height, spec.image_width}},
            {"actions", dataset_->action_names()},
            {"network", network},
            {"schedule", static_cast<int>(config_.crr.schedule)},
            {"reward_keys", config_.reward.observation_keys}});
  // A critic trained on n-step targets is not resumed under another n. Only
  // n != 1 is named, so checkpoints from before crr.n_step (one-step) load
  // under n = 1; BC has no critic.
  if (kind_.learner == AgentKind::Learner::kCrr && config_.crr.n_step != 1) {
    signature["n_step"] = config_.crr.n_step;
  }
  // An averaged export is resumed only with its average; off is not named.
  if (config_.policy_average > 0.0) {
    signature["policy_average"] = config_.policy_average;
  }
  if (kind_.learns_reward() && config_.reward.average > 0.0) {
    signature["reward_average"] = config_.reward.average;
  }
  // Likewise only a spatial-softmax image head is named.
  if (n.image_head == ImageHead::kSpatialSoftmax) {
    signature["image_head"] = "spatial_softmax";
  }
  return signature.dump();
}

void AgentBase::SaveCheckpoint(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  const std::filesystem::path base(dir);
  torch::serialize::OutputArchive archive;
  for (const auto& [key, module] : modules_) {
    torch::serialize::OutputArchive part;
    module->save(part);
    archive.write("module/" + key, part);
  }
  for (const auto& [key, optimizer] : optimizers_) {
    torch::serialize::OutputArchive part;
    optimizer->save(part);
    archive.write("optimizer/" + key, part);
  }
  for (const auto& [key, tensor] : tensors_) {
    archive.write("tensor_defined/" + key,
                  at::tensor(static_cast<int64_t>(tensor->defined())));
    if (tensor->defined()) archive.write("tensor/" + key, *tensor);
  }
  archive.write("step", at::tensor(step_));
  archive.write("rng/host", host_generator_.get_state());
  if (gathered_step_ == step_) {
    for (size_t r = 1; r < rank_rng_states_.size(); ++r) {
      archive.write("rng/host/rank" + std::to_string(r), rank_rng_states_[r]);
    }
  }
  if (!device_.is_cpu()) archive.write("rng/device", generator_.get_state());
  // Write to temporary names, then rename: a crash mid-write never leaves a
  // half-written checkpoint under the real name.
  const std::filesystem::path weights = base / kCheckpointFile;
  const std::filesystem::path meta = base / kCheckpointMetaFile;
  RemoveManifest(dir);
  archive.save_to(weights.string() + ".tmp");
  {
    std::ofstream out(meta.string() + ".tmp");
    out << json({{"format_version", kCheckpointFormatVersion},
                 {"step", step_},
                 {"signature", Signature()}})
               .dump(2)
        << "\n";
    if (!out) throw std::runtime_error("cannot write '" + meta.string() + "'");
  }
  std::filesystem::rename(weights.string() + ".tmp", weights);
  std::filesystem::rename(meta.string() + ".tmp", meta);
  WriteManifest(dir, {kCheckpointFile, kCheckpointMetaFile});
}

void AgentBase::LoadCheckpoint(const std::string& dir) {
  const std::filesystem::path base(dir);
  const std::string weights = (base / kCheckpointFile).string();
  const std::string meta = (base / kCheckpointMetaFile).string();
  VerifyManifest(dir, {kCheckpointFile, kCheckpointMetaFile}, "checkpoint");
  const std::optional<std::string> text = TryReadTextFile(meta);
  if (!text) throw std::runtime_error("cannot read checkpoint '" + meta + "'");
  std::string signature;
  try {
    const json j = json::parse(*text);
    if (j.at("format_version").get<int>() != kCheckpointFormatVersion) {
      throw std::runtime_error("unsupported format_version");
    }
    signature = j.at("signature").get<std::string>();
  } catch (const std::exception& error) {
    throw std::runtime_error("checkpoint '" + meta + "' is corrupt (" +
                             error.what() + ")");
  }
  if (signature != Signature()) {
    throw std::runtime_error(
        "checkpoint '" + meta +
        "' was made by another agent, dataset spec, network config, "
        "crr.n_step, policy_average or reward.average: it holds " +
        signature + ", this agent is " + Signature());
  }
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(weights);
    for (const auto& [key, module] : modules_) {
      torch::serialize::InputArchive part;
      archive.read("module/" + key, part);
      LoadModuleChecked(*module, part, weights + " module " + key);
    }
    for (const auto& [key, optimizer] : optimizers_) {
      torch::serialize::InputArchive part;
      archive.read("optimizer/" + key, part);
      optimizer->load(part);
    }
    for (const auto& [key, tensor] : tensors_) {
      at::Tensor defined;
      archive.read("tensor_defined/" + key, defined);
      if (defined.item<int64_t>() != 0) {
        at::Tensor value;
        archive.read("tensor/" + key, value);
        *tensor = value.to(device_);
      } else {
        *tensor = at::Tensor();
      }
    }
    at::Tensor step, host_state;
    archive.read("step", step);
    archive.read("rng/host", host_state);
    host_generator_.set_state(host_state);
    if (!device_.is_cpu()) {
      at::Tensor device_state;
      archive.read("rng/device", device_state);
      generator_.set_state(device_state);
    }
    step_ = step.item<int64_t>();
    if (rank_ > 0) {
      at::Tensor rank_state;
      if (archive.try_read("rng/host/rank" + std::to_string(rank_),
                           rank_state)) {
        host_generator_.set_state(rank_state);
      } else {
        // A checkpoint of fewer ranks (or without gathered states): this
        // rank continues on a stream fixed by seed, rank and step.
        const uint64_t seed = MixSeed(config_.seed, rank_, step_);
        host_generator_.set_current_seed(seed);
        if (!device_.is_cpu()) generator_.set_current_seed(seed);
      }
    }
  } catch (const c10::Error& error) {
    throw std::runtime_error("checkpoint '" + weights +
                             "' is corrupt or does not fit this agent (" +
                             error.what_without_backtrace() + ")");
  }
}

void AgentBase::ExportPolicy(const std::string& dir,
                             const std::string& dataset_yaml) const {
  PolicySpec spec;
  spec.agent = name_;
  spec.step = step_;
  spec.observation = dataset_->spec();
  spec.action_names = dataset_->action_names();
  // The policy never commands beyond what the data did.
  spec.action_low = ToVector(std::get<0>(dataset_->actions().min(0)));
  spec.action_high = ToVector(std::get<0>(dataset_->actions().max(0)));
  spec.state_mean = ToVector(normalization_.state_mean);
  spec.state_std = ToVector(normalization_.state_std);
  spec.action_mean = ToVector(normalization_.action_mean);
  spec.action_std = ToVector(normalization_.action_std);
  spec.network = config_.network;
  if (average_policy_) {
    WritePolicyArtifact(dir, spec, average_encoder_, average_policy_,
                        dataset_yaml);
  } else {
    WritePolicyArtifact(dir, spec, encoder_, policy_, dataset_yaml);
  }
}

at::Tensor AgentBase::RewardOf(const ObservationBatch&) {
  throw std::logic_error("agent " + name_ +
                         " has no learned reward model (RewardOf is for "
                         "ORIL_R, ORIL_P, ORIL_T)");
}

void AgentBase::CheckObservations(const ObservationBatch& observations) const {
  const ObservationSpec& spec = dataset_->spec();
  if (!observations.state.defined() || observations.state.dim() != 2 ||
      observations.state.size(1) != spec.state_size()) {
    throw std::invalid_argument(
        "agent " + name_ + ": observation state must be [B, " +
        std::to_string(spec.state_size()) + "] as in the dataset");
  }
  if (spec.has_image() &&
      (!observations.image.defined() || observations.image.dim() != 4 ||
       observations.image.size(1) != spec.image_height ||
       observations.image.size(2) != spec.image_width ||
       observations.image.size(3) != 3)) {
    throw std::invalid_argument("agent " + name_ + ": image '" +
                                spec.image_key + "' must be [B, " +
                                std::to_string(spec.image_height) + ", " +
                                std::to_string(spec.image_width) + ", 3]");
  }
}

void AgentBase::CheckFinite(double value, const std::string& what) const {
  if (!std::isfinite(value)) {
    throw std::runtime_error("agent " + name_ + ": non-finite " + what +
                             " at step " + std::to_string(step_));
  }
}

at::Tensor AnnotateEpisode(Agent& agent, const Dataset& dataset,
                           size_t episode) {
  constexpr int64_t kAnnotationBatch = 256;  // states per forward pass
  const EpisodeInfo& info = dataset.episodes().at(episode);
  if (info.length < 2) return at::zeros({0});
  const at::Tensor held =
      agent.HeldRewards(dataset, info.begin, info.begin + info.length - 1);
  if (held.defined() && held.numel() == info.length - 1) return held;
  std::vector<at::Tensor> parts;
  for (int64_t t = 1; t < info.length; t += kAnnotationBatch) {
    const int64_t end = std::min(info.length, t + kAnnotationBatch);
    parts.push_back(agent.RewardOf(dataset.Observations(
        at::arange(info.begin + t, info.begin + end, at::kLong))));
  }
  return at::cat(parts).to(at::kCPU);
}

std::unique_ptr<Agent> MakeAgent(const AgentConfig& config,
                                 std::shared_ptr<const Dataset> dataset,
                                 std::shared_ptr<DataParallel> parallel) {
  ValidateAgentConfig(config);
  if (parallel && parallel->world_size() == 1) parallel.reset();
  const AgentKind kind = AgentKindOf(config.agent);
  std::unique_ptr<AgentBase> agent;
  {
    // Initialisation seeds LibTorch's global generator and draws from it:
    // agents built at once (e.g. ranks as threads) must not interleave.
    static std::mutex init_mutex;
    std::lock_guard<std::mutex> lock(init_mutex);
    agent = kind.learner == AgentKind::Learner::kBc
                ? MakeBcAgent(config, std::move(dataset), parallel)
                : MakeCrrAgent(config, std::move(dataset), parallel);
  }
  agent->BroadcastInitialState();
  return agent;
}

}  // namespace oril_learning
