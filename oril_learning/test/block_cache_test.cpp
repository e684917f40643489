// The block cache (block_cache.h): it reuses large blocks, leaves small ones
// to malloc, stays within its bound, frees what LibTorch's own allocator
// made, and does not change a single number of an update.
#include "oril_learning/core/block_cache.h"

#include <ATen/ATen.h>
#include <c10/core/CPUAllocator.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "oril_learning/core/agent.h"
#include "oril_learning/core/torch_runtime.h"
#include "test_data.h"

namespace oril_learning {
namespace {

constexpr size_t kMiB = size_t{1} << 20;

// Installs the cache for one test and restores LibTorch's default after.
class BlockCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    UseBlockCache(true);
    BlockCache::Process().ReleaseCached();
  }
  void TearDown() override {
    BlockCache::Process().ReleaseCached();
    UseBlockCache(false);
  }
  static BlockCacheStats Stats() { return BlockCache::Process().stats(); }
};

TEST(BlockCacheSizeClass, RoundsUpByAtMostAnEighth) {
  for (size_t bytes :
       {kMiB, kMiB + 1, 3 * kMiB + 17, 100 * kMiB + 5, size_t{1} << 31}) {
    const size_t size = BlockCache::SizeClass(bytes);
    EXPECT_GE(size, bytes);
    EXPECT_LE(size, bytes + bytes / 8 + 4096) << bytes;
    EXPECT_EQ(size % 4096, 0u) << bytes;
    EXPECT_EQ(BlockCache::SizeClass(size), size) << "a class is its own class";
  }
}

TEST_F(BlockCacheTest, TensorsFreedAreReusedForTheSameSize) {
  const BlockCacheStats before = Stats();
  void* first = nullptr;
  {
    at::Tensor tensor = at::empty({int64_t{4} << 20}, at::kFloat);  // 16 MiB
    first = tensor.data_ptr();
    EXPECT_EQ(Stats().misses, before.misses + 1);
  }
  EXPECT_GE(Stats().cached_bytes, static_cast<int64_t>(16 * kMiB));
  // A little smaller: the same size class.
  at::Tensor again = at::empty({(int64_t{4} << 20) - 100}, at::kFloat);
  EXPECT_EQ(again.data_ptr(), first);
  EXPECT_EQ(Stats().hits, before.hits + 1);
  EXPECT_EQ(Stats().cached_bytes, 0);
}

TEST_F(BlockCacheTest, SmallBlocksGoToMallocUncached) {
  const BlockCacheStats before = Stats();
  { at::Tensor small = at::ones({1000}, at::kFloat); }
  const BlockCacheStats after = Stats();
  EXPECT_EQ(after.hits, before.hits);
  EXPECT_EQ(after.misses, before.misses);
  EXPECT_EQ(after.cached_bytes, 0);
}

TEST_F(BlockCacheTest, KeepsNoMoreThanItsBound) {
  // Blocks are never touched, so they cost address space, not memory.
  const size_t gib = size_t{1} << 30;
  std::vector<c10::DataPtr> blocks;
  for (int i = 0; i < 3; ++i) {
    blocks.push_back(BlockCache::Process().allocate(gib));
  }
  blocks.clear();
  EXPECT_LE(Stats().cached_bytes,
            static_cast<int64_t>(BlockCache::kMaxCachedBytes));
  EXPECT_GT(Stats().cached_bytes, 0);
  EXPECT_EQ(Stats().live_bytes, 0);
}

TEST_F(BlockCacheTest, FreesBlocksOfTheDefaultAllocatorThroughTheRawApi) {
  // oneDNN allocates and frees through the raw API: a block made before
  // the cache was installed may be freed after.
  c10::Allocator* fallback = c10::GetDefaultCPUAllocator();
  void* small = fallback->raw_allocate(100);
  void* large = fallback->raw_allocate(8 * kMiB);
  const BlockCacheStats before = Stats();
  BlockCache::Process().raw_deallocate(small);
  BlockCache::Process().raw_deallocate(large);
  EXPECT_EQ(Stats().cached_bytes, before.cached_bytes) << "not ours to keep";
  // And a block of the cache freed through the raw API is kept.
  void* ours = BlockCache::Process().raw_allocate(8 * kMiB);
  BlockCache::Process().raw_deallocate(ours);
  EXPECT_GE(Stats().cached_bytes, static_cast<int64_t>(8 * kMiB));
}

TEST(BlockCacheSwitch, ConfigureRuntimeInstallsAndRemovesIt) {
  RuntimeOptions options;
  options.block_cache = false;
  ConfigureRuntime(options);
  EXPECT_FALSE(BlockCacheInUse());
  EXPECT_EQ(c10::GetCPUAllocator(), c10::GetDefaultCPUAllocator());
  at::Tensor made_without = at::empty({int64_t{2} << 20}, at::kFloat);
  options.block_cache = true;
  ConfigureRuntime(options);
  EXPECT_TRUE(BlockCacheInUse());
  EXPECT_EQ(c10::GetCPUAllocator(), &BlockCache::Process());
  made_without = at::Tensor();  // freed by the allocator that made it
  UseBlockCache(false);
}

// 64x64 images, so that an update's blocks (images over a 5-step window,
// activations) are above the cache's threshold.
std::shared_ptr<const Dataset> CameraData() {
  ObservationSpec spec;
  spec.vector_keys = {{"proprio", 4}};
  spec.image_key = "camera";
  spec.image_height = 64;
  spec.image_width = 64;
  DatasetBuilder builder(spec, testing::ActionNames(2));
  for (int e = 0; e < 4; ++e) {
    builder.BeginEpisode(
        "camera_" + std::to_string(e),
        e < 2 ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < 10; ++t) {
      StepObservation observation;
      observation.vectors["proprio"] = {0.1f * t, 0.2f * e, -0.1f * t, 1.0f};
      observation.image.resize(64 * 64 * 3);
      for (size_t i = 0; i < observation.image.size(); ++i) {
        observation.image[i] = static_cast<uint8_t>((i * 7 + t * 13 + e) % 256);
      }
      builder.AddStep(observation, {0.1f * e, -0.05f * t}, 0.1f * t);
    }
    builder.EndEpisode();
  }
  return std::make_shared<Dataset>(builder.Build());
}

TEST(BlockCacheNumbers, AnUpdateGivesTheSameNumbersWithAndWithoutIt) {
  const auto dataset = CameraData();
  AgentConfig config = testing::TinyConfig("ORIL_P");
  config.network.cnn_channels = {16, 16};
  config.crr.n_step = 5;
  config.update_threads = 2;  // the side task's blocks too
  config.reward.augmentation.enabled = true;
  std::vector<Metrics> expected;
  config.runtime.block_cache = false;
  {
    auto agent = MakeAgent(config, dataset);
    for (int i = 0; i < 4; ++i) expected.push_back(agent->Step());
  }
  config.runtime.block_cache = true;
  const int64_t hits_before = BlockCache::Process().stats().hits;
  {
    auto agent = MakeAgent(config, dataset);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(agent->Step(), expected[i]) << "step " << i + 1;
    }
  }
  EXPECT_GT(BlockCache::Process().stats().hits, hits_before)
      << "the update never reused a block: the test does not exercise it";
  BlockCache::Process().ReleaseCached();
  UseBlockCache(false);
}

}  // namespace
}  // namespace oril_learning
