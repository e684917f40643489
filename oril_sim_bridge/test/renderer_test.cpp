// EGL offscreen rendering: not blank, changes when the arm moves,
// deterministic, top-left row order.
#include "oril_sim_bridge/renderer.h"

#include <gtest/gtest.h>

#include <memory>

#include "oril_sim_bridge/simulator.h"

namespace oril_sim_bridge {
namespace {

int DistinctColours(const std::vector<std::uint8_t>& rgb) {
  std::vector<int> seen;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int c = rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2];
    if (std::find(seen.begin(), seen.end(), c) == seen.end()) seen.push_back(c);
    if (seen.size() > 50) break;
  }
  return static_cast<int>(seen.size());
}

TEST(Renderer, ImageIsNotBlankAndChangesWhenTheArmMoves) {
  Simulator sim;
  Renderer renderer(64, 64);
  std::printf("EGL platform: %s\n", renderer.platform().c_str());
  sim.Reset(Task::kLift, 0);
  std::vector<std::uint8_t> first, second;
  renderer.Render(sim.model(), sim.mujoco().data(), &first);
  ASSERT_EQ(first.size(), 64u * 64u * 3u);
  EXPECT_GT(DistinctColours(first), 10);
  JointVector v{};
  v[0] = 0.5;
  v[1] = 0.3;
  for (int i = 0; i < 10; ++i) sim.Step(v);
  renderer.Render(sim.model(), sim.mujoco().data(), &second);
  int changed = 0;
  for (std::size_t i = 0; i < first.size(); ++i)
    changed += first[i] != second[i];
  EXPECT_GT(changed, 100);
}

TEST(Renderer, OneRendererEndingLeavesTheOthersDisplay) {
  // Two cameras, one Renderer each, share the process's EGL display; the
  // first destroyed must not terminate it under the second.
  Simulator sim;
  sim.Reset(Task::kReach, 0);
  auto front = std::make_unique<Renderer>(64, 64, "front");
  Renderer other(64, 64, "front");
  std::vector<std::uint8_t> before, after, from_front;
  front->Render(sim.model(), sim.mujoco().data(), &from_front);
  other.Render(sim.model(), sim.mujoco().data(), &before);
  front.reset();
  other.Render(sim.model(), sim.mujoco().data(), &after);
  EXPECT_EQ(after, before);
  EXPECT_EQ(after, from_front);
  // The display still serves a Renderer made now.
  Renderer again(64, 64, "front");
  std::vector<std::uint8_t> fresh;
  again.Render(sim.model(), sim.mujoco().data(), &fresh);
  EXPECT_EQ(fresh, before);
}

TEST(Renderer, SameStateSameImage) {
  Simulator a, b;
  Renderer renderer(64, 64);
  a.Reset(Task::kStack, 4);
  b.Reset(Task::kStack, 4);
  std::vector<std::uint8_t> ia, ib;
  renderer.Render(a.model(), a.mujoco().data(), &ia);
  renderer.Render(b.model(), b.mujoco().data(), &ib);
  EXPECT_EQ(ia, ib);
}

TEST(Renderer, RowsRunTopDown) {
  // The dark arm comes into view from the top of the image, above the
  // basket; a bottom-up image would show it at the bottom.
  Simulator sim;
  Renderer renderer(64, 64);
  sim.Reset(Task::kReach, 0);
  std::vector<std::uint8_t> rgb;
  renderer.Render(sim.model(), sim.mujoco().data(), &rgb);
  auto dark_pixels = [&](int row_begin, int row_end) {
    int n = 0;
    for (int y = row_begin; y < row_end; ++y) {
      for (int x = 0; x < 64; ++x) {
        const std::uint8_t* p = &rgb[(y * 64 + x) * 3];
        n += p[0] < 70 && p[1] < 70 && p[2] < 70;
      }
    }
    return n;
  };
  const int top = dark_pixels(0, 16);
  const int bottom = dark_pixels(48, 64);
  EXPECT_GT(top, 20);
  EXPECT_LT(bottom, top / 4);
}

TEST(Renderer, OtherSizesAndTasksRender) {
  SimOptions options;
  options.scene.image_width = 96;
  options.scene.image_height = 80;
  Simulator sim(options);
  Renderer renderer(96, 80);
  std::vector<std::uint8_t> rgb;
  for (Task task : AllTasks()) {
    sim.Reset(task, 1);
    renderer.Render(sim.model(), sim.mujoco().data(), &rgb);
    EXPECT_EQ(rgb.size(), 96u * 80u * 3u);
    EXPECT_GT(DistinctColours(rgb), 10) << TaskName(task);
  }
}

}  // namespace
}  // namespace oril_sim_bridge
