// Policy node latency benchmark (not a test): inference latency p50/p99 of
// a state policy and a 64x64-pixel policy on one intra-op thread, and the
// timing jitter of a 20 Hz control loop that runs the whole per-step path
// (assembly from messages, inference, safety) on a steady-clock schedule,
// as the node's SteadyTimer does. Untrained networks of the real
// architecture (same FLOPs as trained ones); --policy adds a real artifact.
//   rosrun oril_learning policy_latency_benchmark [--iterations N] ...
#include <c10/core/GradMode.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/networks/network_config.h"
#include "oril_learning/core/networks/networks.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/ros/msg_conversion.h"
#include "oril_learning/safety/command_safety.h"
#include "oril_learning/safety/latency_stats.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kJoints = 9;       // Jaco: 6 arm joints + 3 fingers
constexpr int kProprio = 18;     // positions + velocities
constexpr int kPose = 7;         // x y z qx qy qz qw
constexpr int kImageSize = 64;   // [px]
constexpr int kCameraSize = 64;  // incoming camera frame [px]
constexpr double kMs = 1e3;

std::string WriteUntrained(const std::string& dir, ObservationSpec spec,
                           const NetworkConfig& network) {
  PolicySpec p;
  p.agent = "untrained";
  p.observation = spec;
  for (int j = 0; j < kJoints; ++j) {
    p.action_names.push_back("joint_" + std::to_string(j));
  }
  p.action_low.assign(kJoints, -1.0f);
  p.action_high.assign(kJoints, 1.0f);
  p.state_mean.assign(spec.state_size(), 0.0f);
  p.state_std.assign(spec.state_size(), 1.0f);
  p.action_mean.assign(kJoints, 0.0f);
  p.action_std.assign(kJoints, 1.0f);
  p.network = network;
  ObservationEncoder encoder(spec, network);
  PolicyNet policy(encoder->output_size(), kJoints, network);
  WritePolicyArtifact(dir, p, encoder, policy);
  return dir;
}

// A fixed observation of the spec's shape (values in a plausible range).
StepObservation ObservationFor(const ObservationSpec& spec) {
  StepObservation o;
  for (const auto& [key, size] : spec.vector_keys) {
    o.vectors[key].assign(size, 0.1f);
  }
  if (spec.has_image()) {
    o.image.assign(spec.image_height * spec.image_width * 3, 128);
  }
  return o;
}

void Latency(const std::string& name, const std::string& dir, int iterations,
             bool deterministic) {
  Policy policy(dir, "cpu", 0);
  const StepObservation observation = ObservationFor(policy.spec().observation);
  c10::NoGradGuard no_grad;
  for (int i = 0; i < iterations / 10 + 1; ++i) {
    policy.Act(observation, deterministic);  // warm up
  }
  std::vector<double> ms;
  for (int i = 0; i < iterations; ++i) {
    const auto start = Clock::now();
    policy.Act(observation, deterministic);
    ms.push_back(std::chrono::duration<double>(Clock::now() - start).count() *
                 kMs);
  }
  double sum = 0;
  for (const double v : ms) sum += v;
  std::printf("%-28s %-13s %8.3f %8.3f %8.3f %8.3f\n", name.c_str(),
              deterministic ? "deterministic" : "sampled", Percentile(ms, 0.5),
              Percentile(ms, 0.99), sum / ms.size(), Percentile(ms, 1.0));
}

// 20 Hz loop, steady schedule; each tick converts a camera frame and a
// joint state, runs the pixel policy and the safety filter.
void Jitter(const std::string& dir, double rate, double seconds) {
  Policy policy(dir, "cpu", 0);
  const ObservationSpec& spec = policy.spec().observation;
  sensor_msgs::JointState joints;
  for (int j = 0; j < kJoints; ++j) {
    joints.name.push_back("joint_" + std::to_string(j));
  }
  joints.position.assign(kJoints, 0.1);
  joints.velocity.assign(kJoints, 0.0);
  sensor_msgs::Image camera;
  camera.encoding = "rgb8";
  camera.width = camera.height = kCameraSize;
  camera.step = kCameraSize * 3;
  camera.data.assign(camera.step * camera.height, 100);
  SafetyOptions safety_options;
  CommandSafety safety(safety_options, kJoints);
  c10::NoGradGuard no_grad;

  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / rate));
  const int ticks = static_cast<int>(seconds * rate);
  std::vector<double> lateness, intervals, work;
  auto next = Clock::now() + period;
  auto previous = Clock::time_point();
  for (int i = 0; i < ticks; ++i) {
    std::this_thread::sleep_until(next);
    const auto woke = Clock::now();
    lateness.push_back(std::chrono::duration<double>(woke - next).count() *
                       kMs);
    if (previous != Clock::time_point()) {
      intervals.push_back(
          std::chrono::duration<double>(woke - previous).count() * kMs);
    }
    previous = woke;
    StepObservation o;
    o.vectors["proprio"] =
        JointStateToVector(joints, joints.name, {"position", "velocity"});
    o.image = ImageToRgb(camera, static_cast<int>(spec.image_width),
                         static_cast<int>(spec.image_height));
    safety.Filter(policy.Act(o, true), ZeroReason::kNone, 0.0, true);
    work.push_back(std::chrono::duration<double>(Clock::now() - woke).count() *
                   kMs);
    next += period;
  }
  std::printf(
      "\ncontrol loop at %.0f Hz for %.0f s (%d ticks; pixel policy + "
      "conversion + safety per tick)\n",
      rate, seconds, ticks);
  std::printf("  period   [ms]: p50 %.3f  p1 %.3f  p99 %.3f  (ideal %.3f)\n",
              Percentile(intervals, 0.5), Percentile(intervals, 0.01),
              Percentile(intervals, 0.99), kMs / rate);
  std::printf("  lateness [ms]: p50 %.3f  p99 %.3f  max %.3f\n",
              Percentile(lateness, 0.5), Percentile(lateness, 0.99),
              Percentile(lateness, 1.0));
  std::printf("  work     [ms]: p50 %.3f  p99 %.3f\n", Percentile(work, 0.5),
              Percentile(work, 0.99));
}

}  // namespace
}  // namespace oril_learning

int main(int argc, char** argv) {
  using namespace oril_learning;
  CLI::App app{"Policy node latency: inference p50/p99 and 20 Hz jitter"};
  int iterations = 2000, threads = 1;
  double rate = 20.0, seconds = 10.0;
  std::string preset = "cpu", extra;
  app.add_option("--iterations", iterations, "inferences per policy");
  app.add_option("--threads", threads, "intra-op threads");
  app.add_option("--preset", preset, "network preset: cpu | paper");
  app.add_option("--rate", rate, "control loop rate [Hz]");
  app.add_option("--seconds", seconds, "control loop duration [s] (0 = skip)");
  app.add_option("--policy", extra, "also time this artifact directory");
  CLI11_PARSE(app, argc, argv);

  ConfigureRuntime({"cpu", threads, 1});
  const NetworkConfig network = NetworkPreset(preset);
  const fs::path dir = fs::temp_directory_path() /
                       ("oril_policy_bench_" + std::to_string(getpid()));
  ObservationSpec state;
  state.vector_keys = {
      {"proprio", kProprio}, {"object_poses", kPose}, {"tool_pose", kPose}};
  ObservationSpec pixels;
  pixels.vector_keys = {{"proprio", kProprio}};
  pixels.image_key = "image";
  pixels.image_height = pixels.image_width = kImageSize;
  const std::string state_dir =
      WriteUntrained((dir / "state").string(), state, network);
  const std::string pixel_dir =
      WriteUntrained((dir / "pixels").string(), pixels, network);

  std::printf(
      "preset %s, %d intra-op thread(s), 1 BLAS thread, %d "
      "inferences each (batch 1)\n",
      preset.c_str(), threads, iterations);
  std::printf("%-28s %-13s %8s %8s %8s %8s\n", "policy", "mode", "p50 ms",
              "p99 ms", "mean ms", "max ms");
  for (const bool deterministic : {true, false}) {
    Latency("state 32-d", state_dir, iterations, deterministic);
    Latency("pixels 64x64 + proprio 18", pixel_dir, iterations, deterministic);
    if (!extra.empty()) Latency(extra, extra, iterations, deterministic);
  }
  if (seconds > 0) Jitter(pixel_dir, rate, seconds);
  fs::remove_all(dir);
  return 0;
}
