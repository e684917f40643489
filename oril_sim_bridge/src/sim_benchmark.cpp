// Prints throughput figures of the core (not a timed test):
//   physics steps/s (mj_step), control steps/s (Simulator::Step with its
//   substeps, expert acting), rendered frames/s (64x64 by default),
//   control steps/s with rendering.
// Usage: sim_benchmark [image size = 64] [steps = 2000]
//        sim_benchmark --snapshots DIR [size = 64] [expert steps = 0]
// Lockstep steps/s through ROS: `roslaunch oril_sim_bridge
// benchmark_lockstep.launch`.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "oril_sim_bridge/renderer.h"
#include "oril_sim_bridge/scripted_agents.h"

using oril_sim_bridge::AllTasks;
using Clock = std::chrono::steady_clock;

namespace {
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}
}  // namespace

// Seed of the README's camera pictures.
constexpr std::uint32_t kSnapshotSeed = 2;

// Writes what the camera sees after `steps` expert steps of each task, as
// binary PPM files <dir>/<task>_<steps>.ppm.
int Snapshots(const std::string& dir, int size, int steps) {
  oril_sim_bridge::SimOptions options;
  options.scene.image_width = options.scene.image_height = size;
  oril_sim_bridge::Simulator sim(options);
  oril_sim_bridge::Renderer renderer(size, size);
  std::vector<std::uint8_t> rgb;
  for (auto task : AllTasks()) {
    oril_sim_bridge::ExpertAgent expert;
    sim.Reset(task, kSnapshotSeed);
    expert.Reset(task, kSnapshotSeed);
    for (int i = 0; i < steps && !sim.Done(); ++i)
      sim.Step(expert.Act(sim.Observe()));
    renderer.Render(sim.model(), sim.mujoco().data(), &rgb);
    const std::string path = dir + "/" + oril_sim_bridge::TaskName(task) + "_" +
                             std::to_string(steps) + ".ppm";
    FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return 1;
    std::fprintf(f, "P6\n%d %d\n255\n", size, size);
    std::fwrite(rgb.data(), 1, rgb.size(), f);
    std::fclose(f);
    std::printf("%s (reward %.0f)\n", path.c_str(), sim.Reward());
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--snapshots") {
    return Snapshots(argc > 2 ? argv[2] : ".",
                     argc > 3 ? std::atoi(argv[3]) : 64,
                     argc > 4 ? std::atoi(argv[4]) : 0);
  }
  const int size = argc > 1 ? std::atoi(argv[1]) : 64;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  oril_sim_bridge::SimOptions options;
  options.scene.image_width = options.scene.image_height = size;
  oril_sim_bridge::Simulator sim(options);
  oril_sim_bridge::Renderer renderer(size, size);
  std::vector<std::uint8_t> rgb;
  std::printf("EGL platform: %s; %d substeps of %g s per control step\n",
              renderer.platform().c_str(), sim.substeps(),
              options.scene.timestep);
  std::printf("%-10s %14s %16s %14s %18s\n", "task", "physics st/s",
              "control st/s", "frames/s", "ctrl+render st/s");
  for (auto task : AllTasks()) {
    oril_sim_bridge::ExpertAgent expert;
    sim.Reset(task, 1);
    expert.Reset(task, 1);
    auto t0 = Clock::now();
    int done = 0;
    for (; done < steps; ++done) {
      if (sim.Done()) sim.Reset(task, done);
      sim.Step(expert.Act(sim.Observe()));
    }
    const double control = done / Seconds(t0);
    // Raw physics.
    sim.Reset(task, 2);
    t0 = Clock::now();
    for (int i = 0; i < steps * 5; ++i)
      mj_step(sim.model(), sim.mujoco().data());
    const double physics = steps * 5 / Seconds(t0);
    // Rendering alone.
    sim.Reset(task, 3);
    t0 = Clock::now();
    for (int i = 0; i < steps; ++i)
      renderer.Render(sim.model(), sim.mujoco().data(), &rgb);
    const double frames = steps / Seconds(t0);
    // Control step + render, as the bridge does per step.
    sim.Reset(task, 4);
    expert.Reset(task, 4);
    t0 = Clock::now();
    for (int i = 0; i < steps; ++i) {
      if (sim.Done()) sim.Reset(task, i);
      sim.Step(expert.Act(sim.Observe()));
      renderer.Render(sim.model(), sim.mujoco().data(), &rgb);
    }
    const double both = steps / Seconds(t0);
    std::printf("%-10s %14.0f %16.0f %14.0f %18.0f\n",
                oril_sim_bridge::TaskName(task).c_str(), physics, control,
                frames, both);
  }
  return 0;
}
