// The learner's agents behind one small interface: what the learner node
// (next issue) calls. Construct with MakeAgent(config, dataset), call
// Step() until done, save/resume with checkpoints, export the policy.
//
//   agent   reward of (s, a, s')        updates
//   FR      1 on D_E, 0 on D_U          CRR
//   ORIL_R  R_target(s'), classifier    reward + CRR (joint or two-phase)
//   ORIL_P  R_target(s'), PU, eta       reward + CRR
//   ORIL_T  R_target(s'), TRAIL         reward + CRR
//   CRR_GT  recorded ground truth       CRR
//   BC_pos  -                           GMM max-likelihood on D_E
//   BC_all  -                           GMM max-likelihood on D_E + D_U
#ifndef ORIL_LEARNING_CORE_AGENTS_AGENT_H_
#define ORIL_LEARNING_CORE_AGENTS_AGENT_H_

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

class DataParallel;

using Metrics = std::map<std::string, double>;

// Files of a checkpoint directory.
constexpr char kCheckpointFile[] = "checkpoint.pt";
constexpr char kCheckpointMetaFile[] = "checkpoint.json";

class Agent {
 public:
  virtual ~Agent() = default;

  // One update; returns its metrics (always "step"; CRR agents report
  // "target_update" = 1 on the updates after which the target networks were
  // copied, else 0; losses by agent:
  // critic_loss, policy_loss, q_mean, advantage_mean, weight_mean,
  // reward_loss, reward_expert, reward_unlabeled, bc_loss; "phase" 1 or 2
  // for the two-phase schedule). Throws std::runtime_error on a non-finite
  // loss, naming the step.
  virtual Metrics Step() = 0;
  // Updates done so far.
  virtual int64_t step() const = 0;
  virtual const std::string& name() const = 0;

  // Writes/reads <dir>/checkpoint.pt (networks, target networks, the
  // policy average, optimisers, RNG states, step, annotations) and
  // <dir>/checkpoint.json (what made it) and <dir>/manifest.json (their sizes
  // and SHA-256, artifact_manifest.h). Loading a checkpoint of another agent,
  // dataset spec or network config, or a corrupt, truncated or missing file,
  // throws std::runtime_error naming the file; the agent is then unchanged or
  // must be discarded.
  virtual void SaveCheckpoint(const std::string& dir) const = 0;
  virtual void LoadCheckpoint(const std::string& dir) = 0;
  // Data-parallel: a collective every rank calls right before rank 0
  // saves a checkpoint; rank 0 then saves every rank's random streams too,
  // so the checkpoint resumes every rank exactly. No-op in one process.
  virtual void GatherRankStates() = 0;

  // Writes the policy artifact (policy.h) into `dir`, with `dataset_yaml`
  // as its dataset.yaml when not empty: the last weights, or their moving
  // average when the config's policy_average is on.
  virtual void ExportPolicy(const std::string& dir,
                            const std::string& dataset_yaml = "") const = 0;

  // True for ORIL_R, ORIL_P, ORIL_T.
  virtual bool has_reward_model() const = 0;
  // Learned reward R(s) in (0, 1) from the target reward network (the one
  // CRR's rewards come from) of raw observations (e.g. s_{t+1} of an
  // episode, for annotation), [B]. Throws std::logic_error without a reward
  // model, std::invalid_argument on sizes that do not match the dataset.
  virtual at::Tensor RewardOf(const ObservationBatch& observations) = 0;
  // RewardOf(s_{t+1}) of transitions t in [begin, end) of `dataset` when
  // it is the agent's own and the agent holds them already, as RewardOf
  // would give them now (the two-phase schedule annotates every transition
  // once its reward model is final): a CPU copy, [end - begin]. Else an
  // undefined tensor.
  virtual at::Tensor HeldRewards(const Dataset& dataset, int64_t begin,
                                 int64_t end) const = 0;

  // Estimated floating-point operations of one Step() (Linear and Conv
  // layers; backward = 2x forward), for the benchmark.
  virtual double FlopsPerStep() const = 0;

  // Data-parallel runs: how this rank's sampling pools were sharded, one
  // line per pool; empty in a single-process run.
  virtual std::vector<std::string> ShardNotes() const = 0;

  // Threads one Step() runs on (update_threads, with 0 resolved): 1 or 2.
  virtual int update_threads() const { return 1; }

  // The halves of D_U that B_U^1 and B_U^2 (or TRAIL's early negatives) are
  // drawn from (Algorithm 1), or null when the agent draws from D_U whole.
  virtual const UnlabeledSplit* unlabeled_split() const { return nullptr; }
};

// The learned reward R_target(s_{t+1}) of every transition t of one episode
// of `dataset` ([length - 1], in (0, 1)): the annotation the learner writes
// per episode. The agent's held rewards when it has them (HeldRewards),
// else computed in batches. Throws like RewardOf, and
// std::out_of_range for an unknown episode index.
at::Tensor AnnotateEpisode(Agent& agent, const Dataset& dataset,
                           size_t episode);

// Applies config.runtime (device, threads), checks the config against the
// dataset (e.g. an empty D_E for an agent that needs it) and builds the
// agent. Throws std::invalid_argument with the reason.
//
// With `parallel` (world_size > 1; distributed.h) the agent is one rank of
// a data-parallel job: it samples config's batch / world_size from its own
// shard of the episodes (sharding.h) with seed + rank, starts from rank 0's
// parameters (broadcast here: every rank must call MakeAgent), and
// averages every network's gradients over the ranks before clipping and
// each optimiser step. Every rank must then call Step() equally often.
std::unique_ptr<Agent> MakeAgent(
    const AgentConfig& config, std::shared_ptr<const Dataset> dataset,
    std::shared_ptr<DataParallel> parallel = nullptr);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_AGENTS_AGENT_H_
