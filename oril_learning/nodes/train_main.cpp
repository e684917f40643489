// `rosrun oril_learning train --config train.yaml`: trains from bags with no
// master. Ctrl-C saves a checkpoint; the same command resumes. One rank of
// a data-parallel job with --world-size N --rank R (or RANK, WORLD_SIZE,
// MASTER_ADDR, MASTER_PORT in the environment; flags win).
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/training/distributed.h"
#include "oril_learning/ros/learner.h"

namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Train an ORIL agent (or a baseline) offline from episode bags."};
  std::string config_path, output_dir;
  int64_t steps = 0;
  std::vector<std::string> demonstrations, unlabeled;
  bool fresh = false;
  bool list_agents = false;
  CLI::Option* config = app.add_option("-c,--config", config_path,
                                       "training config YAML (required)");
  app.add_flag("--list-agents", list_agents,
               "print each agent's kind as YAML and exit")
      ->excludes(config);
  app.add_option("-o,--output", output_dir,
                 "output folder (overrides training.output_dir)");
  app.add_option("-s,--steps", steps,
                 "total updates (overrides training.steps)");
  app.add_option(
      "-d,--demonstrations", demonstrations,
      "demonstration bag globs (override dataset demonstrations.bags)");
  app.add_option("-u,--unlabeled", unlabeled,
                 "unlabeled bag globs (override dataset unlabeled.bags)");
  app.add_flag("--fresh", fresh,
               "ignore an existing checkpoint and start over");
  bool verify_cache = false;
  app.add_flag("--verify-cache", verify_cache,
               "key the dataset cache by every bag's content (a full check) "
               "instead of path, size, time and inode");
  oril_learning::DistributedOptions dist;
  CLI::Option* rank = app.add_option(
      "--rank", dist.rank, "data-parallel rank of this process (env RANK)");
  CLI::Option* world_size =
      app.add_option("--world-size", dist.world_size,
                     "data-parallel processes in the job (env WORLD_SIZE)");
  CLI::Option* master_addr =
      app.add_option("--master-addr", dist.master_addr,
                     "host of rank 0's rendezvous store (env MASTER_ADDR)");
  CLI::Option* master_port =
      app.add_option("--master-port", dist.master_port,
                     "port of rank 0's rendezvous store (env MASTER_PORT)");
  CLI::Option* backend = app.add_option("--backend", dist.backend,
                                        "auto | gloo | nccl (default auto)");
  CLI::Option* timeout = app.add_option(
      "--dist-timeout", dist.timeout,
      "[s] a rank that dies or hangs fails the others after this long");
  CLI11_PARSE(app, argc, argv);
  if (list_agents) {
    std::cout << oril_learning::AgentKindsYaml();
    return 0;
  }
  if (!config->count()) return app.exit(CLI::RequiredError("--config"));

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    oril_learning::TrainingJobConfig job =
        oril_learning::LoadTrainingJobConfig(config_path);
    if (!output_dir.empty()) job.training.output_dir = output_dir;
    if (steps > 0) job.training.steps = steps;
    if (fresh) job.training.resume = false;
    if (!demonstrations.empty())
      job.dataset.demonstrations.bags = demonstrations;
    if (!unlabeled.empty()) job.dataset.unlabeled.bags = unlabeled;
    if (verify_cache) job.dataset.verify_cache = true;
    // Config file < environment < flags.
    job.distributed =
        oril_learning::ApplyDistributedEnvironment(job.distributed);
    if (rank->count()) job.distributed.rank = dist.rank;
    if (world_size->count()) job.distributed.world_size = dist.world_size;
    if (master_addr->count()) job.distributed.master_addr = dist.master_addr;
    if (master_port->count()) job.distributed.master_port = dist.master_port;
    if (backend->count()) job.distributed.backend = dist.backend;
    if (timeout->count()) job.distributed.timeout = dist.timeout;
    oril_learning::LearnerHooks hooks;
    hooks.log = [](const std::string& line) { std::cout << line << std::endl; };
    hooks.on_progress = [](const oril_learning::TrainingProgress& progress) {
      std::cout << oril_learning::FormatProgress(progress) << std::endl;
    };
    return oril_learning::RunLearner(job, hooks, &g_stop) ? 0 : 130;
  } catch (const std::exception& error) {
    std::cerr << "train: " << error.what() << std::endl;
    return 1;
  }
}
