#pragma once
// AlignedAllocator — a std::vector allocator that starts the storage on a
// cache-line boundary, so fixed-size records laid out in 64-byte blocks (a
// disk's neighbour-list block, 32-byte neighbour boxes) each sit in one cache
// line.
// Blocks of 512 KiB and more are rounded up to whole 2 MiB pages, start on a
// 2 MiB boundary and ask the kernel for transparent huge pages (madvise:
// Debian's default THP mode): a large system's events touch disks, lists and
// heap entries all over tens of MB, and with 4 KiB pages many of those
// accesses also miss the TLB (docs/performance.md).
//
//   std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>> v(16);
//   reinterpret_cast<std::uintptr_t>(v.data()) % 64 == 0;   // true
#include <sys/mman.h>

#include <cstddef>
#include <new>

namespace hopperflow::engine {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kHugeFrom = std::size_t{512} << 10;

template <class T, std::size_t Alignment = 64>
struct AlignedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, Alignment>;
  };
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Alignment>&) noexcept {}
  T* allocate(std::size_t n) {
    std::size_t bytes = n * sizeof(T);
    if (bytes < kHugeFrom) return static_cast<T*>(::operator new(bytes, std::align_val_t(Alignment)));
    bytes = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = ::operator new(bytes, std::align_val_t(kHugePage));
    ::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without THP the block still works, on 4 KiB pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugeFrom) ::operator delete(p, std::align_val_t(Alignment));
    else ::operator delete(p, std::align_val_t(kHugePage));
  }
  template <class U>
  bool operator==(const AlignedAllocator<U, Alignment>&) const noexcept { return true; }
};

}  // namespace hopperflow::engine
