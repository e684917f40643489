// What one rank of a data-parallel job trains on (oril_learning/doc/
// data_parallel.md): its share of the global batch, drawn from its own shard of
// the episodes of every sampling pool. ROS-free.
#ifndef ORIL_LEARNING_CORE_DATA_SHARDING_H_
#define ORIL_LEARNING_CORE_DATA_SHARDING_H_

#include <string>
#include <vector>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

// Each pool keeps the transitions of its k-th episodes (in dataset order)
// with k % world_size == rank. A pool with fewer episodes than ranks is not
// sharded (every rank samples all of it) and gets a line in `notes`; so
// does each sharded pool (episodes kept of how many). Empty pools stay
// empty. world_size 1 returns `pools`.
TransitionPools ShardPools(const Dataset& dataset, const TransitionPools& pools,
                           int rank, int world_size,
                           std::vector<std::string>* notes = nullptr);

// `config` with the batch sizes its agent uses (bc.batch_size for BC;
// batch.expert, batch.unlabeled_1, batch.unlabeled_2 for CRR agents, and
// batch.early for ORIL_T) divided by world_size: the global batch stays
// what the config says. Throws std::invalid_argument naming the key when
// one is not divisible.
AgentConfig PerRankBatch(const AgentConfig& config, int world_size);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_SHARDING_H_
