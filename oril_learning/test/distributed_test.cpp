// Data-parallel training over c10d: options, sharding, the collectives and
// whole agents, with every rank a thread of this process (each with its own
// TCPStore client and Gloo process group, over loopback).
#include "oril_learning/core/training/distributed.h"

#include <ATen/ATen.h>
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <torch/serialize/input-archive.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/config/training_config.h"
#include "oril_learning/core/data/sharding.h"
#include "oril_learning/core/networks/networks.h"
#include "oril_learning/core/training/training_run.h"
#include "test_data.h"

namespace oril_learning {
namespace {

using Clock = std::chrono::steady_clock;

// Collectives of healthy ranks finish in milliseconds; this only bounds a
// broken test.
constexpr double kTimeout = 30.0;  // [s]
// The dead-peer tests wait this long for the missing rank.
constexpr double kShortTimeout = 2.0;  // [s]
// Updates before parameters are compared.
constexpr int kSteps = 20;
// Ranks vs one process on the same global batch: the float sums of the
// gradients run in another order, nothing else differs.
constexpr double kOneProcessTolerance = 1e-4;  // max abs difference

bool Mentions(const std::exception& error, const std::string& what) {
  return std::string(error.what()).find(what) != std::string::npos;
}

// A TCP port nothing listens on right now (the kernel's pick).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t size = sizeof(address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size);
  ::close(fd);
  return ntohs(address.sin_port);
}

DistributedOptions Options(int rank, int world_size, int port,
                           double timeout = kTimeout) {
  DistributedOptions options;
  options.rank = rank;
  options.world_size = world_size;
  options.master_port = port;
  options.timeout = timeout;
  return options;
}

// Runs body(rank, group) on `world_size` threads, one group each; rethrows
// the first rank's exception.
void RunRanks(
    int world_size,
    const std::function<void(int, std::shared_ptr<DataParallel>)>& body) {
  const int port = FreePort();
  std::vector<std::exception_ptr> errors(world_size);
  std::vector<std::thread> threads;
  for (int rank = 0; rank < world_size; ++rank) {
    threads.emplace_back([&, rank] {
      try {
        body(rank,
             std::make_shared<DataParallel>(Options(rank, world_size, port)));
      } catch (...) {
        errors[rank] = std::current_exception();
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

TEST(DistributedOptions, EnvironmentOverridesTheFileAndBadValuesAreNamed) {
  ::setenv("RANK", "1", 1);
  ::setenv("WORLD_SIZE", "4", 1);
  ::setenv("MASTER_ADDR", "10.0.0.2", 1);
  ::setenv("MASTER_PORT", "29511", 1);
  const DistributedOptions options = ApplyDistributedEnvironment({});
  EXPECT_EQ(options.rank, 1);
  EXPECT_EQ(options.world_size, 4);
  EXPECT_EQ(options.master_addr, "10.0.0.2");
  EXPECT_EQ(options.master_port, 29511);
  ::setenv("WORLD_SIZE", "two", 1);
  try {
    ApplyDistributedEnvironment({});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "WORLD_SIZE='two'")) << error.what();
  }
  for (const char* name : {"RANK", "WORLD_SIZE", "MASTER_ADDR", "MASTER_PORT"})
    ::unsetenv(name);
  EXPECT_EQ(ApplyDistributedEnvironment({}).world_size, 1);
}

TEST(DistributedOptions, ValidationAndBackendsNameTheProblem) {
  DistributedOptions options = Options(2, 2, 29500);
  EXPECT_THROW(ValidateDistributedOptions(options), std::invalid_argument);
  try {
    ValidateDistributedOptions(options, "--");
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "--rank must be in [0, world_size)"));
  }
  options = Options(0, 2, 70000);
  EXPECT_THROW(ValidateDistributedOptions(options), std::invalid_argument);
  EXPECT_EQ(ResolveBackend("auto", "cpu"), "gloo");
  EXPECT_EQ(ResolveBackend("gloo", "cpu"), "gloo");
  try {
    ResolveBackend("nccl", "cuda");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "'nccl' is not available")) << error.what();
  }
}

TEST(DistributedOptions, TrainingConfigKeysAreReadAndCheckedByName) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("oril_distributed_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& distributed) {
    std::ofstream(dir / "train.yaml")
        << "dataset:\n"
           "  demonstrations: {bags: [d/*.bag]}\n"
           "  unlabeled: {bags: [u/*.bag]}\n"
           "  observation: {proprio: {joints: [a]}}\n"
           "  action: {joints: [a]}\n"
        << distributed;
    return (dir / "train.yaml").string();
  };
  const TrainingJobConfig job = LoadTrainingJobConfig(
      write("distributed: {world_size: 4, master_addr: node1, master_port: "
            "29999, backend: gloo, timeout: 60}\n"));
  EXPECT_EQ(job.distributed.world_size, 4);
  EXPECT_EQ(job.distributed.rank, 0);
  EXPECT_EQ(job.distributed.master_addr, "node1");
  EXPECT_EQ(job.distributed.master_port, 29999);
  EXPECT_EQ(job.distributed.timeout, 60.0);
  EXPECT_EQ(LoadTrainingJobConfig(write("")).distributed.world_size, 1);
  for (const char* bad :
       {"distributed: {world_size: 0}\n", "distributed: {ranks: 2}\n",
        "distributed: {backend: mpi}\n"}) {
    try {
      LoadTrainingJobConfig(write(bad));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& error) {
      EXPECT_TRUE(Mentions(error, "train.yaml")) << error.what();
      EXPECT_TRUE(Mentions(error, "distributed.")) << error.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(DataParallel, WorldSizeOneIsANoOpWithoutStoreOrGroup) {
  // Port 1 has no store: nothing may try to reach it.
  DataParallel single(Options(0, 1, 1));
  at::Tensor p = at::ones({3}).requires_grad_();
  p.mutable_grad() = at::full({3}, 2.0);
  single.AverageGradients({p});
  single.Broadcast({p});
  single.Barrier();
  EXPECT_TRUE(at::equal(p.grad(), at::full({3}, 2.0)));
  EXPECT_EQ(single.Max(7), 7);
  EXPECT_EQ(single.Mean({1.5}), std::vector<double>{1.5});
}

TEST(DataParallel, AverageGradientsIsTheMeanOverRanksOnEveryRank) {
  constexpr int kRanks = 2;
  std::vector<std::vector<at::Tensor>> grads(kRanks);
  std::vector<double> means(kRanks);
  std::vector<int64_t> maxima(kRanks);
  RunRanks(kRanks, [&](int rank, std::shared_ptr<DataParallel> group) {
    // Two shapes, and one parameter without a gradient (skipped).
    at::Tensor a = at::zeros({2, 3}).requires_grad_();
    at::Tensor b = at::zeros({4}).requires_grad_();
    at::Tensor unused = at::zeros({5}).requires_grad_();
    a.mutable_grad() = at::arange(6, at::kFloat).view({2, 3}) * (rank + 1);
    b.mutable_grad() = at::full({4}, 0.1f * (rank + 1));
    group->AverageGradients({a, unused, b});
    EXPECT_FALSE(unused.grad().defined());
    grads[rank] = {a.grad().clone(), b.grad().clone()};
    means[rank] = group->Mean({static_cast<double>(rank)})[0];
    maxima[rank] = group->Max(rank * 10);
    group->Barrier();
  });
  // Mean of (r + 1) * x over r = 0, 1 is 1.5 x.
  EXPECT_TRUE(
      at::allclose(grads[0][0], at::arange(6, at::kFloat).view({2, 3}) * 1.5));
  EXPECT_TRUE(at::allclose(grads[0][1], at::full({4}, 0.15f)));
  for (int r = 1; r < kRanks; ++r) {
    EXPECT_TRUE(at::equal(grads[r][0], grads[0][0]));  // bit for bit
    EXPECT_TRUE(at::equal(grads[r][1], grads[0][1]));
  }
  EXPECT_EQ(means, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(maxima, (std::vector<int64_t>{10, 10}));
}

TEST(DataParallel, BroadcastGivesEveryRankRankZerosValues) {
  std::vector<at::Tensor> seen(2);
  RunRanks(2, [&](int rank, std::shared_ptr<DataParallel> group) {
    at::Tensor weights = at::full({3}, 1.0f + rank).requires_grad_();
    at::Tensor counts = at::full({2}, int64_t{rank + 5});
    group->Broadcast({weights, counts});
    EXPECT_TRUE(at::equal(counts, at::full({2}, int64_t{5})));
    seen[rank] = weights.detach().clone();
  });
  EXPECT_TRUE(at::equal(seen[0], at::full({3}, 1.0f)));
  EXPECT_TRUE(at::equal(seen[1], at::full({3}, 1.0f)));
}

TEST(DataParallel, MissingPeerFailsWithinTheTimeoutNamingTheRank) {
  for (int rank :
       {0, 1}) {  // the store's server waits; a client cannot connect
    const auto start = Clock::now();
    try {
      DataParallel alone(Options(rank, 2, FreePort(), kShortTimeout));
      ADD_FAILURE() << "rank " << rank << " formed a group alone";
    } catch (const std::runtime_error& error) {
      EXPECT_TRUE(Mentions(error, "rank " + std::to_string(rank) + " of 2"))
          << error.what();
      EXPECT_TRUE(Mentions(error, "timeout")) << error.what();
      std::cout << "rank " << rank << " alone: " << error.what() << "\n";
    }
    const double seconds =
        std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_LT(seconds, 4 * kShortTimeout) << "rank " << rank;
  }
}

TEST(DataParallel, PeerThatLeavesFailsTheNextCollective) {
  // The group forms with the long timeout (on a loaded machine forming can
  // take seconds); the failure must come from the closed connection, not
  // from waiting out the timeout. Every rank's exception is caught in its
  // own thread: one escaping a std::thread would end the whole binary.
  const int port = FreePort();
  std::exception_ptr rank_0_error, setup_error;
  double seconds = 0.0;
  std::thread rank_0([&] {
    try {
      DataParallel group(Options(0, 2, port));
      at::Tensor p = at::zeros({8}).requires_grad_();
      p.mutable_grad() = at::ones({8});
      group.AverageGradients({p});  // both alive
      const auto start = Clock::now();
      try {
        group.AverageGradients({p});  // rank 1 has gone
      } catch (...) {
        rank_0_error = std::current_exception();
      }
      seconds = std::chrono::duration<double>(Clock::now() - start).count();
    } catch (...) {
      setup_error = std::current_exception();
    }
  });
  std::exception_ptr rank_1_error;
  try {
    DataParallel group(Options(1, 2, port));
    at::Tensor p = at::zeros({8}).requires_grad_();
    p.mutable_grad() = at::ones({8});
    group.AverageGradients({p});
  } catch (...) {  // rank 1 leaves either way: its connections close
    rank_1_error = std::current_exception();
  }
  rank_0.join();
  for (const std::exception_ptr& error : {setup_error, rank_1_error}) {
    if (!error) continue;
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      FAIL() << "the group did not form or its first collective failed: "
             << e.what();
    }
  }
  ASSERT_TRUE(rank_0_error);
  try {
    std::rethrow_exception(rank_0_error);
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, "rank 0 of 2: all-reduce of gradients failed"))
        << error.what();
    std::cout << "rank 1 gone: " << error.what() << " (after " << seconds
              << " s)\n";
  }
  // Detected, not waited out: far below the 30 s timeout.
  EXPECT_LT(seconds, kTimeout / 2);
}

TEST(Sharding, RanksSplitEachPoolByEpisodeAndSmallPoolsAreShared) {
  // 3 demonstrations, 5 unlabeled episodes of 6 steps.
  const Dataset dataset = testing::CountingDataset(3, 5, 6);
  const TransitionPools pools =
      MakePools(dataset, SplitUnlabeled(dataset, 1), 10);
  constexpr int kRanks = 2;
  std::vector<int64_t> expert, unlabeled;
  for (int rank = 0; rank < kRanks; ++rank) {
    std::vector<std::string> notes;
    const TransitionPools shard =
        ShardPools(dataset, pools, rank, kRanks, &notes);
    EXPECT_EQ(notes.size(), 7u);
    for (int64_t step : std::vector<int64_t>(
             shard.expert.data_ptr<int64_t>(),
             shard.expert.data_ptr<int64_t>() + shard.expert.numel())) {
      expert.push_back(step);
    }
    for (int64_t i = 0; i < shard.unlabeled.numel(); ++i) {
      unlabeled.push_back(shard.unlabeled[i].item<int64_t>());
    }
    // Whole episodes: a rank never holds part of one.
    std::set<float> ids;
    for (int64_t i = 0; i < shard.all.numel(); ++i) {
      ids.insert(
          dataset.state()[shard.all[i].item<int64_t>()][0].item<float>());
    }
    EXPECT_EQ(ids.size(), 4u);  // of 8 episodes
  }
  // Disjoint, and together the whole pool.
  std::sort(expert.begin(), expert.end());
  std::sort(unlabeled.begin(), unlabeled.end());
  EXPECT_EQ(at::tensor(expert, at::kLong).equal(pools.expert), true);
  EXPECT_EQ(at::tensor(unlabeled, at::kLong).equal(pools.unlabeled), true);

  // One demonstration for 2 ranks: both sample all of it, and say so.
  const Dataset one_demo = testing::CountingDataset(1, 4, 6);
  const TransitionPools few =
      MakePools(one_demo, SplitUnlabeled(one_demo, 1), 10);
  std::vector<std::string> notes;
  const TransitionPools shard = ShardPools(one_demo, few, 1, 2, &notes);
  EXPECT_TRUE(shard.expert.equal(few.expert));
  EXPECT_NE(notes[0].find("not sharded"), std::string::npos) << notes[0];
}

TEST(Sharding, PerRankBatchDividesTheGlobalBatchOrNamesTheKey) {
  AgentConfig config = testing::TinyConfig("ORIL_P");  // 16 + 16 + 16
  const AgentConfig half = PerRankBatch(config, 2);
  EXPECT_EQ(half.batch.expert, 8);
  EXPECT_EQ(half.batch.unlabeled_2, 8);
  try {
    PerRankBatch(config, 3);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "batch.expert (16")) << error.what();
    EXPECT_TRUE(Mentions(error, "world_size (3)")) << error.what();
  }
  config = testing::TinyConfig("BC_all");
  config.bc.batch_size = 33;
  EXPECT_THROW(PerRankBatch(config, 2), std::invalid_argument);
}

// Exported policy (encoder + GMM head) parameters, by name.
std::map<std::string, at::Tensor> PolicyParameters(const Agent& agent,
                                                   const std::string& tag) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("oril_distributed_test_" + std::to_string(::getpid()) + "_" + tag);
  agent.ExportPolicy(dir.string());
  std::ifstream in(dir / kPolicySpecFile);
  std::stringstream text;
  text << in.rdbuf();
  const PolicySpec spec = PolicySpecFromJson(text.str(), tag);
  ObservationEncoder encoder(spec.observation, spec.network);
  PolicyNet policy(encoder->output_size(), spec.action_names.size(),
                   spec.network);
  torch::serialize::InputArchive archive, encoder_archive, policy_archive;
  archive.load_from((dir / kPolicyWeightsFile).string());
  archive.read("encoder", encoder_archive);
  archive.read("policy", policy_archive);
  encoder->load(encoder_archive);
  policy->load(policy_archive);
  std::map<std::string, at::Tensor> parameters;
  for (const auto& item : encoder->named_parameters()) {
    parameters["encoder." + item.key()] = item.value().detach().clone();
  }
  for (const auto& item : policy->named_parameters()) {
    parameters["policy." + item.key()] = item.value().detach().clone();
  }
  std::filesystem::remove_all(dir);
  return parameters;
}

// What a trained agent's networks compute, for comparing runs: exported
// policy parameters and, for reward agents, R(s) on probe states (the
// target reward network, which equals the online one after a copy).
struct Trained {
  std::map<std::string, at::Tensor> policy;
  at::Tensor reward;
};

Trained Collect(Agent& agent, const std::string& tag) {
  Trained trained;
  trained.policy = PolicyParameters(agent, tag);
  if (agent.has_reward_model()) {
    ObservationBatch probe;
    probe.state = at::linspace(-1.0, 1.0, 7).view({7, 1});
    trained.reward = agent.RewardOf(probe);
  }
  return trained;
}

Trained Train(Agent& agent, const std::string& tag) {
  for (int i = 0; i < kSteps; ++i) agent.Step();
  return Collect(agent, tag);
}

double MaxAbsDifference(const std::map<std::string, at::Tensor>& a,
                        const std::map<std::string, at::Tensor>& b) {
  double most = 0.0;
  for (const auto& [key, value] : a) {
    most = std::max(most, (value - b.at(key)).abs().max().item<double>());
  }
  return most;
}

std::vector<Trained> TrainOnRanks(const AgentConfig& config,
                                  std::shared_ptr<const Dataset> dataset) {
  std::vector<Trained> trained(2);
  RunRanks(2, [&](int rank, std::shared_ptr<DataParallel> group) {
    auto agent = MakeAgent(config, dataset, group);
    EXPECT_FALSE(agent->ShardNotes().empty());
    trained[rank] = Train(*agent, "rank" + std::to_string(rank));
  });
  return trained;
}

class DataParallelAgent : public ::testing::TestWithParam<std::string> {};

// Each rank samples other transitions, yet after every update all ranks
// hold the same networks: the averaged gradients are identical bits.
TEST_P(DataParallelAgent, RanksHoldBitIdenticalNetworksAfterTraining) {
  AgentConfig config = testing::TinyConfig(GetParam());
  config.crr.target_update_period = kSteps / 2;  // target = online at the end
  const auto dataset =
      std::make_shared<Dataset>(testing::PointDataset(4, 2, 6, 15, 4));
  const std::vector<Trained> ranks = TrainOnRanks(config, dataset);
  ASSERT_EQ(ranks[0].policy.size(), ranks[1].policy.size());
  for (const auto& [key, value] : ranks[0].policy) {
    EXPECT_TRUE(at::equal(value, ranks[1].policy.at(key))) << key;
  }
  if (ranks[0].reward.defined()) {
    EXPECT_TRUE(at::equal(ranks[0].reward, ranks[1].reward));
  }
  // And they trained: rank 0 moved away from the initial parameters.
  auto untrained = MakeAgent(config, dataset);
  EXPECT_GT(
      MaxAbsDifference(ranks[0].policy, PolicyParameters(*untrained, "init")),
      1e-3);
}

// Every transition of a class the same state and action: which indices a
// rank samples cannot matter, so two ranks with half the batch each must
// compute the update of one process with the whole batch, up to the order
// of float sums. (The policy/critic of CRR also draw actions at random per
// rank, so for ORIL_P the reward network is compared; BC_pos compares the
// whole policy.)
TEST_P(DataParallelAgent, MatchesOneProcessOnTheSameGlobalBatch) {
  AgentConfig config = testing::TinyConfig(GetParam());
  config.crr.target_update_period = kSteps / 2;
  config.reward.augmentation.enabled = false;  // per-rank noise otherwise
  ObservationSpec spec;
  spec.vector_keys = {{"position", 1}};
  DatasetBuilder builder(spec, testing::ActionNames(1));
  for (int e = 0; e < 6; ++e) {
    const bool demo = e < 2;
    builder.BeginEpisode(
        "e" + std::to_string(e),
        demo ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < 8; ++t) {
      builder.AddStep({{{"position", {demo ? 0.5f : -0.5f}}}, {}},
                      {demo ? 0.3f : -0.3f}, 0.0f);
    }
    builder.EndEpisode();
  }
  const auto dataset = std::make_shared<Dataset>(builder.Build());
  auto single = MakeAgent(config, dataset);
  const Trained one_process = Train(*single, "single");
  const std::vector<Trained> ranks = TrainOnRanks(config, dataset);
  if (GetParam() == "BC_pos") {
    const double difference =
        MaxAbsDifference(one_process.policy, ranks[0].policy);
    EXPECT_LT(difference, kOneProcessTolerance);
    std::cout << "policy parameters, max abs difference: " << difference
              << "\n";
  } else {
    const double reward_difference =
        (one_process.reward - ranks[0].reward).abs().max().item<double>();
    EXPECT_LT(reward_difference, kOneProcessTolerance);
    std::cout << "R(s), max abs difference: " << reward_difference << "\n";
    // It learned something to compare: experts rate higher.
    EXPECT_GT(ranks[0].reward[6].item<double>(),
              ranks[0].reward[0].item<double>());
  }
}

INSTANTIATE_TEST_SUITE_P(Agents, DataParallelAgent,
                         ::testing::Values("BC_pos", "ORIL_P"));

// With ranks the reward model's and the critic's all-reduces must not run
// at once: auto (the default) takes one update thread, an explicit 2 is
// refused by name.
TEST(DataParallelAgent, TwoUpdateThreadsWithRanksIsRefusedNamingTheKey) {
  AgentConfig config = testing::TinyConfig("ORIL_P");
  config.update_threads = 2;
  const auto dataset =
      std::make_shared<Dataset>(testing::PointDataset(4, 2, 6, 15, 4));
  RunRanks(2, [&](int, std::shared_ptr<DataParallel> group) {
    try {
      MakeAgent(config, dataset, group);
      ADD_FAILURE() << "update_threads 2 accepted with 2 ranks";
    } catch (const std::invalid_argument& error) {
      EXPECT_TRUE(Mentions(error, "update_threads 2")) << error.what();
    }
  });
}

// Stop, save, load, continue on 2 ranks = the uninterrupted 2-rank run, on
// every rank: the checkpoint holds rank 1's random stream too.
TEST(DataParallelResume, EveryRankContinuesExactly) {
  AgentConfig config = testing::TinyConfig("ORIL_P");
  config.crr.target_update_period = 4;
  constexpr int kTotal = 14;
  constexpr int kStop = 9;
  const auto dataset =
      std::make_shared<Dataset>(testing::PointDataset(4, 2, 6, 15, 4));
  const std::string dir =
      (std::filesystem::temp_directory_path() /
       ("oril_distributed_resume_" + std::to_string(::getpid())))
          .string();
  std::vector<Metrics> uninterrupted(2), resumed(2);
  std::vector<Trained> uninterrupted_nets(2), resumed_nets(2);
  RunRanks(2, [&](int rank, std::shared_ptr<DataParallel> group) {
    const std::string tag = std::to_string(rank);
    auto whole = MakeAgent(config, dataset, group);
    for (int i = 0; i < kTotal; ++i) whole->Step();
    uninterrupted[rank] = whole->Step();
    uninterrupted_nets[rank] = Collect(*whole, "whole" + tag);

    auto first = MakeAgent(config, dataset, group);
    for (int i = 0; i < kStop; ++i) first->Step();
    first->GatherRankStates();
    if (rank == 0) first->SaveCheckpoint(dir);
    first->Step();  // must not leak into the resumed run
    group->Barrier();
    auto second = MakeAgent(config, dataset, group);
    second->LoadCheckpoint(dir);
    EXPECT_EQ(second->step(), kStop);
    for (int i = kStop; i < kTotal; ++i) second->Step();
    resumed[rank] = second->Step();
    resumed_nets[rank] = Collect(*second, "resumed" + tag);
  });
  for (int rank = 0; rank < 2; ++rank) {
    // This rank's own losses: its samples were the same.
    EXPECT_EQ(resumed[rank], uninterrupted[rank]) << "rank " << rank;
    for (const auto& [key, value] : uninterrupted_nets[rank].policy) {
      EXPECT_TRUE(at::equal(value, resumed_nets[rank].policy.at(key))) << key;
    }
    EXPECT_TRUE(
        at::equal(uninterrupted_nets[rank].reward, resumed_nets[rank].reward));
  }
  std::filesystem::remove_all(dir);
}

std::shared_ptr<const CachedDataset> PointCache() {
  Dataset dataset = testing::PointDataset(4, 2, 6, 10, 4);
  std::vector<EpisodeRecord> records;
  for (const EpisodeInfo& e : dataset.episodes()) {
    EpisodeRecord record;
    record.id = e.id;
    record.label = e.label;
    record.begin = e.begin;
    record.length = e.length;
    records.push_back(record);
  }
  const at::Tensor stamps = at::arange(dataset.num_steps(), at::kLong);
  return std::make_shared<CachedDataset>(
      CachedDataset{std::move(dataset), records, {}, stamps, "<memory>", ""});
}

// One TrainingRun per rank (rank r in dirs[r], asked to stop when
// stop[r]): how each ended.
struct RankOutcome {
  bool finished = false;
  int64_t step = -1;
  std::string error;
};

std::vector<RankOutcome> RunTraining(const std::vector<std::string>& dirs,
                                     int64_t steps,
                                     const std::vector<bool>& stop) {
  std::vector<RankOutcome> outcomes(2);
  const auto data = PointCache();
  RunRanks(2, [&](int rank, std::shared_ptr<DataParallel> group) {
    try {
      TrainingOptions options;
      options.output_dir = dirs[rank];
      options.steps = steps;
      options.log_every = 2;
      options.checkpoint_every = 100;
      TrainingRun run(options, testing::TinyConfig("ORIL_P"), data, group);
      std::atomic<bool> stop_flag{stop[rank]};
      outcomes[rank].finished = run.Run({}, {}, &stop_flag);
      outcomes[rank].step = run.agent().step();
    } catch (const std::runtime_error& error) {
      outcomes[rank].error = error.what();
    }
  });
  return outcomes;
}

TEST(DataParallelRun, RankZeroAloneWritesAndAnyRanksStopStopsEveryRank) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("oril_distributed_run_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string shared = (dir / "run").string();
  const std::string elsewhere = (dir / "not_shared").string();

  // Rank 1 alone is asked to stop: both stop before the first update.
  std::vector<RankOutcome> ranks =
      RunTraining({shared, shared}, 4, {false, true});
  for (const RankOutcome& rank : ranks) {
    EXPECT_EQ(rank.error, "");
    EXPECT_FALSE(rank.finished);
    EXPECT_EQ(rank.step, 0);
  }
  EXPECT_TRUE(fs::exists(fs::path(shared) / "checkpoint"));

  // Resumed to the end: rank 0 writes the artifact and the metrics rows.
  ranks = RunTraining({shared, shared}, 4, {false, false});
  for (const RankOutcome& rank : ranks) {
    EXPECT_EQ(rank.error, "");
    EXPECT_TRUE(rank.finished);
    EXPECT_EQ(rank.step, 4);
  }
  EXPECT_TRUE(fs::exists(fs::path(shared) / "policy" / kPolicySpecFile));
  std::ifstream metrics(fs::path(shared) / "metrics.csv");
  const std::string csv((std::istreambuf_iterator<char>(metrics)), {});
  EXPECT_NE(csv.find("\n4,critic_loss,"), std::string::npos) << csv;

  // A rank that cannot see rank 0's checkpoint refuses to train, and as a
  // rank > 0 it has written nothing.
  ranks = RunTraining({shared, elsewhere}, 8, {false, false});
  for (const RankOutcome& rank : ranks) {
    EXPECT_NE(rank.error.find("every rank must see rank 0's checkpoint"),
              std::string::npos)
        << rank.error;
  }
  EXPECT_FALSE(fs::exists(elsewhere));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace oril_learning
