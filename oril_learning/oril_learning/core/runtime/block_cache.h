// A CPU allocator for LibTorch that keeps freed large blocks for reuse.
//
// LibTorch's default CPU allocator is a malloc and a free per tensor. glibc
// hands a block back to the kernel when it is above the mmap threshold, and
// on any thread but the first when it is above 64 MB (a thread's own malloc
// arena grows in heaps of at most 64 MB, so larger blocks are always mapped).
// The next update page-faults the block in again. With 5-step targets a
// pixel update's blocks reach 100+ MB, and with the reward on a second
// thread the update spent most of its time in page faults (1.9M per 20
// updates, 0.36x the one-thread rate; doc/benchmarks.md "Both cores").
// The cache keeps blocks of at least kMinCachedBytes, by size class, up to a
// bound, and hands them out again; smaller blocks go to malloc as before.
// Values are untouched: only where the memory comes from changes.
#ifndef ORIL_LEARNING_CORE_RUNTIME_BLOCK_CACHE_H_
#define ORIL_LEARNING_CORE_RUNTIME_BLOCK_CACHE_H_

#include <c10/core/Allocator.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace oril_learning {

struct BlockCacheStats {
  int64_t hits = 0;           // large allocations served from the cache
  int64_t misses = 0;         // large allocations taken from the system
  int64_t foreign_frees = 0;  // raw frees of blocks the cache did not make
  int64_t cached_bytes = 0;   // free blocks held now
  int64_t live_bytes = 0;     // large blocks in use now
};

// One per process (Process()): a block's deleter is a plain function, so it
// cannot name the cache the block came from. Installed as LibTorch's CPU
// allocator once and never removed; "off" makes it pass every request to
// malloc (bypass), so that no block is ever freed by an allocator other than
// the one that made it. (oneDNN frees through whichever allocator is
// installed when it frees.)
class BlockCache final : public c10::Allocator {
 public:
  // Blocks below this go to malloc uncached (glibc keeps them well).
  static constexpr size_t kMinCachedBytes = size_t{1} << 20;
  // Default bound of the free blocks kept. A pixel update with 5-step
  // targets holds about 1 GB at its peak.
  static constexpr size_t kDefaultMaxCachedBytes = size_t{2} << 30;

  // The process's cache (never destroyed: tensors may be freed at exit).
  static BlockCache& Process();

  BlockCache(const BlockCache&) = delete;
  BlockCache& operator=(const BlockCache&) = delete;

  // Blocks below kMinCachedBytes (and every block while bypassed) carry
  // c10::free_cpu as their deleter, not raw_deleter(): the lookup a shared
  // deleter needs would put a lock on every small free. No CPU code in
  // LibTorch 1.13 compares the two, and raw_deleter() frees both kinds.
  c10::DataPtr allocate(size_t bytes) const override;
  // Frees blocks of this cache and, for the raw API, any other block of
  // c10::alloc_cpu (LibTorch's default allocator, the bypass).
  c10::DeleterFnPtr raw_deleter() const override;

  BlockCacheStats stats() const;
  // Returns every free block to the system (const like allocate(), which
  // calls it when the system refuses a block).
  void ReleaseCached() const;
  // Free blocks beyond `bytes` go back to the system (trimmed at once).
  void set_max_cached_bytes(size_t bytes);
  // true: every new block from malloc, uncached (freed blocks of the cache
  // go back to the system); false: cache as usual.
  void set_bypass(bool bypass);
  bool bypassed() const { return bypass_; }

  // The size class a request of `bytes` is rounded up to (>= bytes; at
  // most 1/8 above it, so one class serves requests that differ a little).
  static size_t SizeClass(size_t bytes);

 private:
  BlockCache() = default;
  void Free(void* block) const;
  static void FreeBlock(void* block);  // the deleter: Process().Free
  void TrackLive(void* block, size_t size) const;  // under mutex_
  // Takes free blocks beyond the bound out of the cache (under mutex_);
  // the caller frees them after unlocking.
  std::vector<void*> TakeExcess() const;

  std::atomic<bool> bypass_{false};
  std::atomic<size_t> max_cached_bytes_{kDefaultMaxCachedBytes};
  mutable std::mutex mutex_;
  mutable std::map<size_t, std::vector<void*>> free_;  // by size class
  mutable std::unordered_map<void*, size_t> live_;     // block -> class
  mutable BlockCacheStats stats_;
};

// Installs the process's cache as LibTorch's CPU allocator (the first call)
// and turns caching on (true) or off (false, the bypass). Safe at any time.
void UseBlockCache(bool enabled);
// True when the cache is LibTorch's CPU allocator and not bypassed.
bool BlockCacheInUse();

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_RUNTIME_BLOCK_CACHE_H_
