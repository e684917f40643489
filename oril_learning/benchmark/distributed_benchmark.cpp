// Prints what data-parallel training costs on this machine, per network
// preset and agent (40-d state input): gradient bytes all-reduced per
// update, the all-reduce time per update on 2 ranks over loopback (Gloo),
// and the update time of 1 rank vs 2 ranks on the same global batch
// (medians). The 2 ranks are threads of this process with one intra-op
// thread each (2 ranks x 1 thread on 2 cores), each with its own TCPStore
// client and Gloo group, as separate processes would have.
// Not a test: figures only. Usage: distributed_benchmark [--help].
#include <ATen/ATen.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/core/training/distributed.h"
#include "synthetic_dataset.h"

namespace oril_learning {
namespace {

constexpr int kRanks = 2;

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

struct Timing {
  std::vector<double> step_ms, allreduce_ms;
  double bytes_per_step = 0.0, allreduces_per_step = 0.0;
};

// `steps` timed updates after `warmup`; with a group, also the time and
// bytes of its gradient all-reduces per update.
Timing TimeSteps(Agent& agent, DataParallel* group, int warmup, int steps) {
  for (int i = 0; i < warmup; ++i) agent.Step();
  Timing timing;
  const DataParallel::Traffic before =
      group ? group->gradient_traffic() : DataParallel::Traffic{};
  for (int i = 0; i < steps; ++i) {
    const double in_allreduce = group ? group->gradient_traffic().seconds : 0;
    const auto start = Clock::now();
    agent.Step();
    timing.step_ms.push_back(
        1e3 * std::chrono::duration<double>(Clock::now() - start).count());
    if (group) {
      timing.allreduce_ms.push_back(
          1e3 * (group->gradient_traffic().seconds - in_allreduce));
    }
  }
  if (group) {
    const DataParallel::Traffic& after = group->gradient_traffic();
    timing.bytes_per_step =
        static_cast<double>(after.bytes - before.bytes) / steps;
    timing.allreduces_per_step =
        static_cast<double>(after.calls - before.calls) / steps;
  }
  return timing;
}

}  // namespace
}  // namespace oril_learning

int main(int argc, char** argv) {
  using namespace oril_learning;
  CLI::App app{
      "Data-parallel cost per update: bytes, all-reduce time, "
      "1 rank vs 2 ranks (same global batch)"};
  std::vector<std::string> presets{"cpu", "paper"};
  std::vector<std::string> agents{"BC_all", "ORIL_P"};
  int cpu_steps = 60, paper_steps = 12, warmup = 3, port = 29531;
  app.add_option("--presets", presets, "network presets (cpu | paper)");
  app.add_option("--agents", agents, "agents to run");
  app.add_option("--cpu-steps", cpu_steps, "timed updates, cpu preset");
  app.add_option("--paper-steps", paper_steps, "timed updates, paper preset");
  app.add_option("--warmup", warmup, "untimed updates first");
  app.add_option("--port", port, "loopback port of the rendezvous store");
  CLI11_PARSE(app, argc, argv);

  try {
    RuntimeOptions runtime;  // 1 intra-op thread, 1 BLAS thread per rank
    ConfigureRuntime(runtime);
    std::printf("OpenBLAS: %s; %d ranks x 1 thread over loopback (Gloo)\n",
                BlasIsOpenBlas() ? "yes" : "NO (reference BLAS)", kRanks);
    std::printf("%-6s %-7s %9s %8s %9s %11s %11s %11s %8s\n", "preset", "agent",
                "GFLOP/upd", "grad MB", "allreduce", "allreduce", "update 1r",
                "update 2r", "speedup");
    std::printf("%-6s %-7s %9s %8s %9s %11s %11s %11s %8s\n", "", "",
                "(global)", "/update", "s/update", "ms (med)", "ms (med)",
                "ms (med)", "");
    const auto dataset = BenchmarkDataset(/*pixels=*/false, 20, 50);
    for (const std::string& preset : presets) {
      const int steps = preset == "paper" ? paper_steps : cpu_steps;
      for (const std::string& agent_name : agents) {
        AgentConfig config;
        config.agent = agent_name;
        config.runtime = runtime;
        config.network_preset = preset;
        config.network = NetworkPreset(preset, "--presets");

        auto single = MakeAgent(config, dataset);
        const double gflop = single->FlopsPerStep() / 1e9;
        const Timing one = TimeSteps(*single, nullptr, warmup, steps);
        single.reset();

        std::vector<Timing> ranks(kRanks);
        std::vector<std::thread> threads;
        std::vector<std::string> errors(kRanks);
        for (int rank = 0; rank < kRanks; ++rank) {
          threads.emplace_back([&, rank] {
            try {
              DistributedOptions options;
              options.rank = rank;
              options.world_size = kRanks;
              options.master_port = port;
              options.timeout = 60.0;
              auto group = std::make_shared<DataParallel>(options);
              auto agent = MakeAgent(config, dataset, group);
              ranks[rank] = TimeSteps(*agent, group.get(), warmup, steps);
            } catch (const std::exception& error) {
              errors[rank] = error.what();
            }
          });
        }
        for (std::thread& thread : threads) thread.join();
        for (const std::string& error : errors) {
          if (!error.empty()) throw std::runtime_error(error);
        }
        ++port;  // the next group gets a fresh store
        const double one_ms = Median(one.step_ms);
        const double two_ms = Median(ranks[0].step_ms);
        std::printf("%-6s %-7s %9.3f %8.2f %9.1f %11.2f %11.2f %11.2f %7.2fx\n",
                    preset.c_str(), agent_name.c_str(), gflop,
                    ranks[0].bytes_per_step / 1e6, ranks[0].allreduces_per_step,
                    Median(ranks[0].allreduce_ms), one_ms, two_ms,
                    two_ms > 0 ? one_ms / two_ms : 0.0);
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "distributed_benchmark: %s\n", error.what());
    return 1;
  }
  return 0;
}
