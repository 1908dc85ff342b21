// Big arrays: 64-byte aligned, and backed by transparent huge pages when they
// are large enough to gain from them.
//
// A page fault is slow on a virtual machine, and a commit of a million
// spheres touches tens of MiB of fresh memory, so big arrays fault in 2 MiB
// pages instead of 4 KiB ones. Blocks of kHugePage bytes or more are aligned to and
// rounded up to kHugePage and advised as huge pages; smaller ones are only
// 64-byte aligned (a cache line, one zmm).
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace raypack::detail {

inline constexpr std::size_t kHugePage = std::size_t(2) << 20;

/// Throws std::bad_alloc when memory runs out; `bytes` may be 0.
void* allocate_big(std::size_t bytes);
void free_big(void* p) noexcept;

template <class T>
struct BigAllocator {
  using value_type = T;
  BigAllocator() = default;
  template <class U>
  BigAllocator(const BigAllocator<U>&) {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T) / 2) throw std::bad_alloc();
    return static_cast<T*>(allocate_big(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) noexcept { free_big(p); }
  /// Elements made without a value (vector(n), resize(n), emplace_back()) are
  /// default-initialised, not zeroed: big arrays are written in full right
  /// after they are sized, and zeroing them first would be one more pass over
  /// memory. Give a value (assign(n, 0)) where zeros are wanted.
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const BigAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const BigAllocator<U>&) const { return false; }
};

/// A vector for arrays that can be large: scene rows, tree nodes, grids.
template <class T>
using BigVector = std::vector<T, BigAllocator<T>>;
using FloatArray = BigVector<float>;

}  // namespace raypack::detail
