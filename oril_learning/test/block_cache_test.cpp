// The block cache (block_cache.h): it reuses large blocks, leaves small ones
// to malloc, stays within its bound, frees what LibTorch's own allocator
// made, and does not change a single number of an update.
#include "oril_learning/core/runtime/block_cache.h"

#include <ATen/ATen.h>
#include <c10/core/CPUAllocator.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "test_data.h"

namespace oril_learning {
namespace {

constexpr size_t kMiB = size_t{1} << 20;

// Turns the cache on for one test, empty, and restores its setting after.
class BlockCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    was_in_use_ = BlockCacheInUse();
    UseBlockCache(true);
    BlockCache::Process().ReleaseCached();
  }
  void TearDown() override {
    BlockCache::Process().ReleaseCached();
    BlockCache::Process().set_max_cached_bytes(
        BlockCache::kDefaultMaxCachedBytes);
    UseBlockCache(was_in_use_);
  }
  static BlockCacheStats Stats() { return BlockCache::Process().stats(); }

 private:
  bool was_in_use_ = false;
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
  BlockCache::Process().set_max_cached_bytes(5 * kMiB);
  std::vector<c10::DataPtr> blocks;
  for (int i = 0; i < 3; ++i) {
    blocks.push_back(BlockCache::Process().allocate(2 * kMiB));
  }
  blocks.clear();  // 6 MiB freed: one block goes back to the system
  EXPECT_EQ(Stats().cached_bytes, static_cast<int64_t>(4 * kMiB));
  EXPECT_EQ(Stats().live_bytes, 0);
  BlockCache::Process().set_max_cached_bytes(kMiB);  // trims at once
  EXPECT_EQ(Stats().cached_bytes, 0);
}

TEST_F(BlockCacheTest, FreesBlocksOfTheDefaultAllocatorThroughTheRawApi) {
  // oneDNN allocates and frees through the raw API of whichever allocator
  // is installed at the time.
  c10::Allocator* fallback = c10::GetDefaultCPUAllocator();
  void* small = fallback->raw_allocate(100);
  void* large = fallback->raw_allocate(8 * kMiB);
  const BlockCacheStats before = Stats();
  BlockCache::Process().raw_deallocate(small);
  BlockCache::Process().raw_deallocate(large);
  EXPECT_EQ(Stats().foreign_frees, before.foreign_frees + 2);
  EXPECT_EQ(Stats().cached_bytes, before.cached_bytes) << "not ours to keep";
  // A block of the cache freed through the raw API is kept.
  void* ours = BlockCache::Process().raw_allocate(8 * kMiB);
  BlockCache::Process().raw_deallocate(ours);
  EXPECT_EQ(Stats().foreign_frees, before.foreign_frees + 2);
  EXPECT_GE(Stats().cached_bytes, static_cast<int64_t>(8 * kMiB));
}

TEST_F(BlockCacheTest, TurningItOffBypassesItAndStillFreesItsBlocks) {
  // A raw block of the cache, alive while caching is turned off.
  void* block = c10::GetCPUAllocator()->raw_allocate(8 * kMiB);
  UseBlockCache(false);
  EXPECT_FALSE(BlockCacheInUse());
  EXPECT_EQ(c10::GetCPUAllocator(), &BlockCache::Process()) << "stays";
  const BlockCacheStats before = Stats();
  c10::GetCPUAllocator()->raw_deallocate(block);
  EXPECT_EQ(Stats().live_bytes, before.live_bytes - int64_t{8 << 20});
  EXPECT_EQ(Stats().cached_bytes, 0) << "off: back to the system";
  // New blocks come from malloc, untracked.
  { at::Tensor tensor = at::empty({int64_t{4} << 20}, at::kFloat); }
  EXPECT_EQ(Stats().misses, before.misses);
  EXPECT_EQ(Stats().cached_bytes, 0);
  UseBlockCache(true);
  EXPECT_TRUE(BlockCacheInUse());
}

TEST_F(BlockCacheTest, ConfigureRuntimeTurnsItOnAndOff) {
  RuntimeOptions options;
  options.block_cache = false;
  ConfigureRuntime(options);
  EXPECT_FALSE(BlockCacheInUse());
  options.block_cache = true;
  ConfigureRuntime(options);
  EXPECT_TRUE(BlockCacheInUse());
  EXPECT_EQ(c10::GetCPUAllocator(), &BlockCache::Process());
}

// 64x64 images, so that an update's blocks (images over a 5-step window,
// activations) are above the cache's threshold.
std::shared_ptr<const Dataset> CameraData() {
  return std::make_shared<Dataset>(testing::CameraDataset(64, 4, 10));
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
}

}  // namespace
}  // namespace oril_learning
