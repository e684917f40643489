// A CPU allocator for LibTorch that keeps freed large blocks for reuse.
//
// LibTorch's default CPU allocator is a malloc and a free per tensor. glibc
// hands a block back to the kernel when it is above the mmap threshold, and
// on any thread but the first when it is above 64 MB (a thread's own malloc
// arena grows in heaps of at most 64 MB, so larger blocks are always mapped).
// The next update page-faults the block in again. With 5-step targets a
// pixel update's blocks reach 100+ MB, and with the reward on a second
// thread the update spent most of its time in page faults (1.9M per 20
// updates, 0.36x the one-thread rate; oril_learning/README.md "Both cores").
// The cache keeps blocks of at least kMinCachedBytes, by size class, up to a
// bound, and hands them out again; smaller blocks go to malloc as before.
// Values are untouched: only where the memory comes from changes.
#ifndef ORIL_LEARNING_CORE_BLOCK_CACHE_H_
#define ORIL_LEARNING_CORE_BLOCK_CACHE_H_

#include <c10/core/Allocator.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace oril_learning {

struct BlockCacheStats {
  int64_t hits = 0;          // large allocations served from the cache
  int64_t misses = 0;        // large allocations taken from the system
  int64_t cached_bytes = 0;  // free blocks held now
  int64_t live_bytes = 0;    // large blocks in use now
  int64_t peak_bytes = 0;    // most of cached + live at any time
};

// One per process (Process()): a block's deleter is a plain function, so it
// cannot name the cache the block came from.
class BlockCache final : public c10::Allocator {
 public:
  // Blocks below this go to malloc uncached (glibc keeps them well).
  static constexpr size_t kMinCachedBytes = size_t{1} << 20;
  // Free blocks beyond this go back to the system. A pixel update with
  // 5-step targets holds about 1 GB at its peak.
  static constexpr size_t kMaxCachedBytes = size_t{2} << 30;

  // The process's cache (never destroyed: tensors may be freed at exit).
  static BlockCache& Process();

  BlockCache(const BlockCache&) = delete;
  BlockCache& operator=(const BlockCache&) = delete;

  c10::DataPtr allocate(size_t bytes) const override;
  // Frees blocks of this cache and, for the raw API, blocks of LibTorch's
  // default allocator (what it allocated before the cache was installed).
  c10::DeleterFnPtr raw_deleter() const override;

  BlockCacheStats stats() const;
  // Returns every free block to the system.
  void ReleaseCached();

  // The size class a request of `bytes` is rounded up to (>= bytes; at
  // most 1/8 above it, so one class serves requests that differ a little).
  static size_t SizeClass(size_t bytes);

 private:
  BlockCache() = default;
  void Free(void* block) const;
  static void FreeBlock(void* block);  // the deleter: Process().Free
  void TrackLiveLocked(void* block, size_t size) const;
  void TrimLocked() const;

  mutable std::mutex mutex_;
  mutable std::map<size_t, std::vector<void*>> free_;  // by size class
  mutable std::unordered_map<void*, size_t> live_;     // block -> class
  mutable BlockCacheStats stats_;
};

// Makes the process's cache LibTorch's CPU allocator (true) or LibTorch's
// default allocator again (false). Either way, every block is freed by the
// allocator that made it, so switching at any time is safe.
void UseBlockCache(bool enabled);
bool BlockCacheInUse();

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_BLOCK_CACHE_H_
