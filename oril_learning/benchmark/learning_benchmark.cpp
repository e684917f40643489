// Prints update steps/s of every agent on synthetic data, for a 40-d state
// and for 64x64-pixel observations, with peak RSS and the achieved GFLOP/s
// as a fraction of this machine's sgemm rate measured in the same run (and,
// for pixels, of the image encoder's own forward + backward rate at the
// update's batch and shapes: what the convolutions can do here).
// With --config train.yaml: the real dataset of that training config instead,
// each agent's update-only rate beside the rate of the real training loop
// (training_loop_mode.h). Not a test: figures only.
// Usage: oril_learning_benchmark [--help].
#include <ATen/ATen.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../benchmark/synthetic_dataset.h"
#include "../benchmark/training_loop_mode.h"
#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/networks/networks.h"
#include "oril_learning/core/runtime/torch_runtime.h"

namespace oril_learning {
namespace {

constexpr int64_t kSgemmSize = 1024;
constexpr int kSgemmRepeats = 20;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

double PeakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

// Page faults of the process so far (the kernel's minor faults: a page
// handed back and touched again).
long PageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// --block-cache: the settings to measure, in order.
std::vector<bool> BlockCacheSettings(const std::string& choice) {
  if (choice == "on") return {true};
  if (choice == "off") return {false};
  if (choice == "both") return {false, true};
  throw std::invalid_argument("--block-cache must be on, off or both, got '" +
                              choice + "'");
}

// GFLOP/s of a square float matrix product on the current thread setting.
double SgemmGflops() {
  const at::Tensor a = at::randn({kSgemmSize, kSgemmSize});
  const at::Tensor b = at::randn({kSgemmSize, kSgemmSize});
  at::Tensor c = at::empty({kSgemmSize, kSgemmSize});
  at::mm_out(c, a, b);  // warm up
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kSgemmRepeats; ++i) at::mm_out(c, a, b);
  const double flops =
      2.0 * kSgemmSize * kSgemmSize * kSgemmSize * kSgemmRepeats;
  return flops / Seconds(start) / 1e9;
}

// GFLOP/s of the image encoder alone, forward + backward on a batch of
// `batch` 64x64 images in the layout training feeds it (ImageToFloat's
// channels-last view of uint8 HxWx3): the rate its convolutions reach at
// the shapes of an update, on the current thread setting.
double EncoderGflops(const NetworkConfig& network, int64_t batch) {
  constexpr int64_t kSide = 64;
  constexpr int kRepeats = 5;
  ImpalaCnn cnn(network.cnn_channels, kSide, kSide, network.image_embedding,
                network.image_head);
  const at::Tensor image =
      ImageToFloat(at::randint(0, 256, {batch, kSide, kSide, 3}, at::kByte));
  const auto pass = [&] {
    cnn->zero_grad();
    cnn->forward(image).sum().backward();
  };
  pass();  // warm up
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kRepeats; ++i) pass();
  return 3.0 * cnn->ForwardFlops() * static_cast<double>(batch) * kRepeats /
         Seconds(start) / 1e9;
}

}  // namespace
}  // namespace oril_learning

int main(int argc, char** argv) {
  using namespace oril_learning;
  CLI::App app{"Update steps/s of the oril_learning agents (cpu preset)"};
  int state_steps = 50;
  int pixel_steps = 6;
  int warmup = 3;
  std::string preset = "cpu";
  std::vector<std::string> agents{"BC_pos", "BC_all", "FR",    "CRR_GT",
                                  "ORIL_R", "ORIL_P", "ORIL_T"};
  std::vector<std::string> inputs{"state", "pixels"};
  RuntimeOptions runtime;
  app.add_option("--state-steps", state_steps, "timed updates, state input");
  app.add_option("--pixel-steps", pixel_steps, "timed updates, 64x64 pixels");
  app.add_option("--warmup", warmup, "untimed updates first");
  app.add_option("--preset", preset, "network preset (cpu | paper)");
  app.add_option("--agents", agents, "agents to run");
  app.add_option("--inputs", inputs, "state and/or pixels");
  app.add_option("--intra-op-threads", runtime.intra_op_threads,
                 "ATen threads");
  app.add_option("--blas-threads", runtime.blas_threads, "OpenBLAS threads");
  // The update the eager-PyTorch baseline (scripts/eager_update_benchmark)
  // writes: one-step TD targets. The learner's default is 5.
  int n_step = 1;
  app.add_option("--n-step", n_step,
                 "CRR TD target steps (1 = the eager baseline's update)");
  int update_threads = 1;
  CLI::Option* update_threads_option = app.add_option(
      "--update-threads", update_threads,
      "CRR update threads (1 | 2; 2: %sgemm of a 2-thread sgemm); with "
      "--config: overrides the config's");
  std::string block_cache = "on";
  app.add_option(
      "--block-cache", block_cache,
      "keep freed blocks >= 1 MB (on | off | both: off, then on, "
      "and the ratio, where the RSS column is the peak of both; --config: "
      "on | off)");
  TrainingLoopModeOptions loop;
  app.add_option("--config", loop.config,
                 "training config: time the real loop on its dataset");
  app.add_option("--update-steps", loop.update_steps,
                 "with --config: timed update-only steps");
  app.add_option("--loop-steps", loop.loop_steps,
                 "with --config: steps of the real training loop");
  CLI::Option* agents_option = app.get_option("--agents");
  CLI11_PARSE(app, argc, argv);

  if (update_threads < 1 || update_threads > 2) {
    std::fprintf(stderr, "--update-threads must be 1 or 2\n");
    return 2;
  }
  try {
    if (!loop.config.empty()) {
      // The config's agent section (threads, preset) holds; --agents
      // replaces only the agent.
      if (agents_option->count()) loop.agents = agents;
      if (update_threads_option->count()) loop.update_threads = update_threads;
      const std::vector<bool> cache = BlockCacheSettings(block_cache);
      if (cache.size() != 1) {
        std::fprintf(stderr, "--block-cache both: synthetic mode only\n");
        return 2;
      }
      loop.block_cache = cache.front();
      loop.warmup = warmup;
      return RunTrainingLoopMode(loop);
    }
    // Two update threads are measured against what two cores can do: the
    // sgemm on as many BLAS threads (then the runtime as asked again).
    RuntimeOptions sgemm_runtime = runtime;
    sgemm_runtime.blas_threads = runtime.blas_threads * update_threads;
    ConfigureRuntime(sgemm_runtime);
    const double sgemm = SgemmGflops();
    ConfigureRuntime(runtime);
    std::printf(
        "OpenBLAS: %s, intra-op threads %d, BLAS threads %d, update threads "
        "%d\n",
        BlasIsOpenBlas() ? "yes" : "NO (reference BLAS, ~10x slower)",
        runtime.intra_op_threads, runtime.blas_threads, update_threads);
    std::printf("sgemm %ldx%ldx%ld on %d BLAS thread(s): %.1f GFLOP/s\n",
                kSgemmSize, kSgemmSize, kSgemmSize, sgemm_runtime.blas_threads,
                sgemm);
    double encoder = 0.0;
    for (const std::string& input : inputs) {
      if (input != "pixels") continue;
      encoder = EncoderGflops(NetworkPreset(preset, "--preset"), 96);
      std::printf(
          "image encoder forward + backward, batch 96 at 64x64: %.1f GFLOP/s "
          "(%%conv below)\n",
          encoder);
    }
    const std::vector<bool> cache_settings = BlockCacheSettings(block_cache);
    std::printf("%-7s %-7s %5s %9s %10s %8s %8s %7s %12s %9s\n", "input",
                "agent", "cache", "steps/s", "GFLOP/step", "GFLOP/s", "%sgemm",
                "%conv", "faults/step", "RSS MiB");
    for (const std::string& input : inputs) {
      const bool pixels = input == "pixels";
      if (!pixels && input != "state") {
        std::fprintf(stderr, "--inputs: unknown input '%s'\n", input.c_str());
        return 2;
      }
      const auto dataset = BenchmarkDataset(pixels, 20, 50);
      const int steps = pixels ? pixel_steps : state_steps;
      for (const std::string& agent_name : agents) {
        double rate_without_cache = 0.0;
        for (const bool cache : cache_settings) {
          AgentConfig config;
          config.agent = agent_name;
          config.runtime = runtime;
          config.runtime.block_cache = cache;
          config.update_threads = update_threads;
          config.crr.n_step = n_step;
          config.network_preset = preset;
          config.network = NetworkPreset(preset, "--preset");
          auto agent = MakeAgent(config, dataset);
          for (int i = 0; i < warmup; ++i) agent->Step();
          const long faults_before = PageFaults();
          const auto start = std::chrono::steady_clock::now();
          for (int i = 0; i < steps; ++i) agent->Step();
          const double rate = steps / Seconds(start);
          const double faults =
              static_cast<double>(PageFaults() - faults_before) / steps;
          const double gflop = agent->FlopsPerStep() / 1e9;
          const std::string conv =
              pixels ? std::to_string(static_cast<int>(
                           100.0 * gflop * rate / encoder + 0.5)) +
                           "%"
                     : "-";
          std::printf(
              "%-7s %-7s %5s %9.2f %10.3f %8.2f %7.1f%% %7s %12.0f %9.0f\n",
              input.c_str(), agent->name().c_str(), cache ? "on" : "off", rate,
              gflop, gflop * rate, 100.0 * gflop * rate / sgemm, conv.c_str(),
              faults, PeakRssMiB());
          if (!cache) rate_without_cache = rate;
          if (cache && rate_without_cache > 0.0) {
            std::printf("%-7s %-7s block cache on / off: %.2fx\n",
                        input.c_str(), agent->name().c_str(),
                        rate / rate_without_cache);
          }
          std::fflush(stdout);
        }
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "oril_learning_benchmark: %s\n", error.what());
    return 1;
  }
  return 0;
}
