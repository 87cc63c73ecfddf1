#pragma once
// AlignedAllocator — a std::vector allocator that starts the storage on a
// cache-line boundary, so fixed-size records laid out in 64-byte blocks (the
// event heap's groups of four children, a disk's neighbour-list block) each
// sit in one cache line.
//
//   std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>> v(16);
//   reinterpret_cast<std::uintptr_t>(v.data()) % 64 == 0;   // true
#include <cstddef>
#include <new>

namespace hopperflow::engine {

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
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Alignment))); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(Alignment)); }
  template <class U>
  bool operator==(const AlignedAllocator<U, Alignment>&) const noexcept { return true; }
};

}  // namespace hopperflow::engine
