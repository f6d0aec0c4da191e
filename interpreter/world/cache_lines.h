// Memory in whole cache lines, for what the simulator's threads write: a buffer that one
// thread writes shares no line with another's, so that neither thread's writes take the
// line from the other (false sharing).
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace spbd::world {

constexpr size_t kCacheLine = 64;  // bytes, on the x86-64 and ARM64 CPUs spbd runs on

template <class T>
struct LineAllocator {
  using value_type = T;
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) {}  // NOLINT: converting, as allocators are
  T* allocate(size_t n) {
    size_t bytes = (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine;
    return static_cast<T*>(::operator new(bytes, std::align_val_t{kCacheLine}));
  }
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t{kCacheLine}); }
  template <class U>
  bool operator==(const LineAllocator<U>&) const {
    return true;
  }
};

template <class T>
using LineVector = std::vector<T, LineAllocator<T>>;

}  // namespace spbd::world
