#pragma once
// An allocator for the offline smoother's per-sample arrays (offline_smoother.cpp): hundreds of
// megabytes for an hour at 1 kHz, written once each, front to back or back to front.
//
// Two costs of std::vector<T>(n) that dominate at that size, both avoided here:
//  - value-initialisation: every element is zeroed before the pass writes it (a memset of the
//    whole array, and the first touch of every page happens there). construct() default-initialises
//    instead, which for the plain structs stored here leaves the bytes as the pass will write them.
//  - a page fault per 4 KiB page on first touch (on a virtual machine each costs microseconds). A
//    block of at least kBulkBytes is mapped on its own and asked for transparent huge pages
//    (madvise(MADV_HUGEPAGE): the kernel's default policy on Debian is "madvise", so without
//    asking every block gets 4 KiB pages), 512 times fewer faults. Where the kernel has no huge
//    pages the advice is ignored and the block is an ordinary mapping.
// Smaller blocks come from operator new as usual.

#include <sys/mman.h>

#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace imud::fusion {

/// Blocks this large or larger are mapped with huge-page advice [bytes].
inline constexpr std::size_t kBulkBytes = std::size_t{4} << 20;

template <typename T>
struct BulkAllocator {
  using value_type = T;
  BulkAllocator() = default;
  template <typename U>
  BulkAllocator(const BulkAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kBulkBytes) return static_cast<T*>(::operator new(bytes));
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    ::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: a kernel without huge pages ignores it
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kBulkBytes) {
      ::operator delete(p);
      return;
    }
    ::munmap(p, bytes);
  }
  /// Default-initialises (no zeroing); construction with arguments is as usual.
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  friend bool operator==(const BulkAllocator&, const BulkAllocator&) noexcept { return true; }
};

/// A vector of per-sample points: huge pages for large blocks, elements not zeroed on resize.
template <typename T>
using BulkVector = std::vector<T, BulkAllocator<T>>;

}  // namespace imud::fusion
