#include "oril_learning/core/block_cache.h"

#include <c10/core/CPUAllocator.h>
#include <c10/core/impl/alloc_cpu.h>

#include <algorithm>
#include <atomic>

namespace oril_learning {
namespace {

constexpr size_t kPageBytes = 4096;

std::atomic<bool> g_in_use{false};

size_t HighestPowerOfTwoAtMost(size_t value) {
  size_t power = 1;
  while (power <= value / 2) power *= 2;
  return power;
}

}  // namespace

BlockCache& BlockCache::Process() {
  static BlockCache* const cache = new BlockCache();
  return *cache;
}

size_t BlockCache::SizeClass(size_t bytes) {
  const size_t step = std::max(
      kPageBytes, HighestPowerOfTwoAtMost(std::max<size_t>(bytes, 1)) / 8);
  return (bytes + step - 1) / step * step;
}

c10::DataPtr BlockCache::allocate(size_t bytes) const {
  const c10::Device cpu(c10::DeviceType::CPU);
  if (bytes < kMinCachedBytes) {
    void* block = c10::alloc_cpu(bytes);
    return {block, block, &c10::free_cpu, cpu};
  }
  const size_t size = SizeClass(bytes);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = free_.find(size);
    if (it != free_.end() && !it->second.empty()) {
      void* block = it->second.back();
      it->second.pop_back();
      stats_.cached_bytes -= static_cast<int64_t>(size);
      ++stats_.hits;
      TrackLiveLocked(block, size);
      return {block, block, &BlockCache::FreeBlock, cpu};
    }
  }
  // Outside the lock: the system's allocation.
  void* block = c10::alloc_cpu(size);  // throws when out of memory
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.misses;
  TrackLiveLocked(block, size);
  return {block, block, &BlockCache::FreeBlock, cpu};
}

void BlockCache::TrackLiveLocked(void* block, size_t size) const {
  live_.emplace(block, size);
  stats_.live_bytes += static_cast<int64_t>(size);
  stats_.peak_bytes =
      std::max(stats_.peak_bytes, stats_.live_bytes + stats_.cached_bytes);
}

c10::DeleterFnPtr BlockCache::raw_deleter() const {
  return &BlockCache::FreeBlock;
}

void BlockCache::FreeBlock(void* block) { Process().Free(block); }

void BlockCache::Free(void* block) const {
  if (block == nullptr) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = live_.find(block);
    if (it != live_.end()) {
      const size_t size = it->second;
      live_.erase(it);
      stats_.live_bytes -= static_cast<int64_t>(size);
      free_[size].push_back(block);
      stats_.cached_bytes += static_cast<int64_t>(size);
      TrimLocked();
      return;
    }
  }
  // Not ours: a small block, or one of the default allocator's.
  c10::free_cpu(block);
}

void BlockCache::TrimLocked() const {
  // Largest first: fewest blocks for the bytes, and the rarest sizes.
  for (auto it = free_.rbegin();
       it != free_.rend() &&
       stats_.cached_bytes > static_cast<int64_t>(kMaxCachedBytes);
       ++it) {
    while (!it->second.empty() &&
           stats_.cached_bytes > static_cast<int64_t>(kMaxCachedBytes)) {
      c10::free_cpu(it->second.back());
      it->second.pop_back();
      stats_.cached_bytes -= static_cast<int64_t>(it->first);
    }
  }
}

BlockCacheStats BlockCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void BlockCache::ReleaseCached() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [size, blocks] : free_) {
    for (void* block : blocks) c10::free_cpu(block);
    blocks.clear();
  }
  free_.clear();
  stats_.cached_bytes = 0;
}

void UseBlockCache(bool enabled) {
  // Priority 0, LibTorch's own: the later call wins, either way.
  c10::SetCPUAllocator(
      enabled ? static_cast<c10::Allocator*>(&BlockCache::Process())
              : c10::GetDefaultCPUAllocator(),
      0);
  g_in_use = enabled;
}

bool BlockCacheInUse() { return g_in_use; }

}  // namespace oril_learning
