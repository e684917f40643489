#include "oril_learning/core/data/sharding.h"

#include <ATen/ATen.h>

#include <stdexcept>
#include <utility>

namespace oril_learning {
namespace {

// Episode index of every step.
std::vector<int64_t> EpisodeOfStep(const Dataset& dataset) {
  std::vector<int64_t> episode(static_cast<size_t>(dataset.num_steps()));
  const auto& episodes = dataset.episodes();
  for (size_t e = 0; e < episodes.size(); ++e) {
    for (int64_t t = 0; t < episodes[e].length; ++t) {
      episode[static_cast<size_t>(episodes[e].begin + t)] =
          static_cast<int64_t>(e);
    }
  }
  return episode;
}

at::Tensor ShardPool(const at::Tensor& pool, const std::string& name,
                     const std::vector<int64_t>& episode_of, int rank,
                     int world_size, std::vector<std::string>* notes) {
  if (!pool.defined() || pool.numel() == 0) return pool;
  const at::Tensor steps = pool.to(at::kCPU).contiguous();
  const int64_t* data = steps.data_ptr<int64_t>();
  // Pools hold steps in dataset order, so an episode's steps are adjacent.
  std::vector<int64_t> ordinal(static_cast<size_t>(steps.numel()));
  int64_t episodes = 0;
  for (int64_t i = 0; i < steps.numel(); ++i) {
    if (i == 0 || episode_of[data[i]] != episode_of[data[i - 1]]) ++episodes;
    ordinal[i] = episodes - 1;
  }
  if (episodes < world_size) {
    if (notes) {
      notes->push_back(name + ": " + std::to_string(episodes) +
                       " episode(s) for " + std::to_string(world_size) +
                       " ranks, not sharded (every rank samples all of it)");
    }
    return pool;
  }
  std::vector<int64_t> kept;
  for (int64_t i = 0; i < steps.numel(); ++i) {
    if (ordinal[i] % world_size == rank) kept.push_back(data[i]);
  }
  if (notes) {
    notes->push_back(name + ": episodes k % " + std::to_string(world_size) +
                     " == " + std::to_string(rank) + " of " +
                     std::to_string(episodes) + " (" +
                     std::to_string(kept.size()) + " of " +
                     std::to_string(steps.numel()) + " steps)");
  }
  return at::tensor(kept, at::kLong);
}

void DivideBatch(int64_t* size, const std::string& key, int world_size) {
  if (*size % world_size != 0) {
    throw std::invalid_argument(
        key + " (" + std::to_string(*size) +
        ", the global batch) must be divisible by world_size (" +
        std::to_string(world_size) + ")");
  }
  *size /= world_size;
}

}  // namespace

TransitionPools ShardPools(const Dataset& dataset, const TransitionPools& pools,
                           int rank, int world_size,
                           std::vector<std::string>* notes) {
  if (world_size == 1) return pools;
  const std::vector<int64_t> episode_of = EpisodeOfStep(dataset);
  const auto shard = [&](const at::Tensor& pool, const std::string& name) {
    return ShardPool(pool, name, episode_of, rank, world_size, notes);
  };
  TransitionPools sharded;
  sharded.expert = shard(pools.expert, "D_E");
  sharded.unlabeled = shard(pools.unlabeled, "D_U");
  sharded.unlabeled_1 = shard(pools.unlabeled_1, "D_U^1");
  sharded.unlabeled_2 = shard(pools.unlabeled_2, "D_U^2");
  sharded.all = shard(pools.all, "D_E + D_U");
  sharded.early_expert = shard(pools.early_expert, "early D_E'");
  sharded.early_unlabeled_1 = shard(pools.early_unlabeled_1, "early D_U'");
  return sharded;
}

AgentConfig PerRankBatch(const AgentConfig& config, int world_size) {
  if (world_size < 1) {
    throw std::invalid_argument("world_size must be >= 1");
  }
  AgentConfig per_rank = config;
  if (world_size == 1) return per_rank;
  const AgentKind kind = AgentKindOf(config.agent);
  if (kind.learner == AgentKind::Learner::kBc) {
    DivideBatch(&per_rank.bc.batch_size, "bc.batch_size", world_size);
    return per_rank;
  }
  DivideBatch(&per_rank.batch.expert, "batch.expert", world_size);
  DivideBatch(&per_rank.batch.unlabeled_1, "batch.unlabeled_1", world_size);
  DivideBatch(&per_rank.batch.unlabeled_2, "batch.unlabeled_2", world_size);
  if (kind.reward == AgentKind::Reward::kTrail) {
    DivideBatch(&per_rank.batch.early, "batch.early", world_size);
  }
  return per_rank;
}

}  // namespace oril_learning
