#include "oril_learning/core/runtime/block_cache.h"

#include <c10/core/CPUAllocator.h>
#include <c10/core/impl/alloc_cpu.h>
#include <c10/util/Exception.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace oril_learning {
namespace {

constexpr size_t kPageBytes = 4096;

size_t HighestPowerOfTwoAtMost(size_t value) {
  size_t power = 1;
  while (power <= value / 2) power *= 2;
  return power;
}

// Larger requests skip the cache: their size class could overflow, and
// c10::alloc_cpu refuses them with its own error.
constexpr size_t kMaxCachedRequest =
    static_cast<size_t>(std::numeric_limits<std::ptrdiff_t>::max() / 2);

c10::DataPtr Uncached(size_t bytes) {
  void* block = c10::alloc_cpu(bytes);
  return {block, block, &c10::free_cpu, c10::Device(c10::DeviceType::CPU)};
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
  if (bytes < kMinCachedBytes || bytes > kMaxCachedRequest || bypass_) {
    return Uncached(bytes);
  }
  const c10::Device cpu(c10::DeviceType::CPU);
  const size_t size = SizeClass(bytes);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = free_.find(size);
    if (it != free_.end() && !it->second.empty()) {
      void* block = it->second.back();
      it->second.pop_back();
      stats_.cached_bytes -= static_cast<int64_t>(size);
      ++stats_.hits;
      TrackLive(block, size);
      return {block, block, &BlockCache::FreeBlock, cpu};
    }
  }
  void* block = nullptr;
  try {
    block = c10::alloc_cpu(size);
  } catch (const c10::Error&) {
    // The free blocks of other sizes may be what the system is missing.
    ReleaseCached();
    block = c10::alloc_cpu(size);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.misses;
  TrackLive(block, size);
  return {block, block, &BlockCache::FreeBlock, cpu};
}

void BlockCache::TrackLive(void* block, size_t size) const {
  bool inserted = false;
  try {
    inserted = live_.emplace(block, size).second;
  } catch (...) {
    c10::free_cpu(block);
    throw;
  }
  if (!inserted) {
    // A block handed out twice: its first free went around the cache.
    throw std::logic_error(
        "BlockCache: a block in use was allocated again (freed by another "
        "allocator)");
  }
  stats_.live_bytes += static_cast<int64_t>(size);
}

c10::DeleterFnPtr BlockCache::raw_deleter() const {
  return &BlockCache::FreeBlock;
}

void BlockCache::FreeBlock(void* block) { Process().Free(block); }

void BlockCache::Free(void* block) const {
  if (block == nullptr) return;
  std::vector<void*> excess;
  bool ours = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = live_.find(block);
    if (it != live_.end()) {
      ours = true;
      const size_t size = it->second;
      live_.erase(it);
      stats_.live_bytes -= static_cast<int64_t>(size);
      bool kept = false;
      if (!bypass_) {
        try {
          free_[size].push_back(block);
          kept = true;
        } catch (...) {  // out of memory for the list: free the block
        }
      }
      if (kept) {
        stats_.cached_bytes += static_cast<int64_t>(size);
        excess = TakeExcess();
      } else {
        excess.push_back(block);
      }
    } else {
      ++stats_.foreign_frees;
    }
  }
  // Not ours: a small block, or one of c10::alloc_cpu's (the default
  // allocator, the bypass) freed through the raw API.
  if (!ours) c10::free_cpu(block);
  for (void* extra : excess) c10::free_cpu(extra);
}

std::vector<void*> BlockCache::TakeExcess() const {
  std::vector<void*> taken;
  const auto bound = static_cast<int64_t>(max_cached_bytes_.load());
  // Largest first: fewest blocks for the bytes, and the rarest sizes.
  for (auto it = free_.rbegin();
       it != free_.rend() && stats_.cached_bytes > bound; ++it) {
    while (!it->second.empty() && stats_.cached_bytes > bound) {
      taken.push_back(it->second.back());
      it->second.pop_back();
      stats_.cached_bytes -= static_cast<int64_t>(it->first);
    }
  }
  return taken;
}

BlockCacheStats BlockCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void BlockCache::ReleaseCached() const {
  std::map<size_t, std::vector<void*>> blocks;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    blocks.swap(free_);
    stats_.cached_bytes = 0;
  }
  for (auto& [size, list] : blocks) {
    for (void* block : list) c10::free_cpu(block);
  }
}

void BlockCache::set_max_cached_bytes(size_t bytes) {
  max_cached_bytes_ = bytes;
  std::vector<void*> excess;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    excess = TakeExcess();
  }
  for (void* block : excess) c10::free_cpu(block);
}

void BlockCache::set_bypass(bool bypass) {
  bypass_ = bypass;
  if (bypass) ReleaseCached();
}

void UseBlockCache(bool enabled) {
  // Installed once, before any switch, and never removed: a block freed
  // through the raw API goes to the allocator installed at that moment.
  static const bool installed = [] {
    c10::SetCPUAllocator(&BlockCache::Process(), /*priority=*/0);
    return true;
  }();
  (void)installed;
  BlockCache::Process().set_bypass(!enabled);
}

bool BlockCacheInUse() {
  return c10::GetCPUAllocator() == &BlockCache::Process() &&
         !BlockCache::Process().bypassed();
}

}  // namespace oril_learning
