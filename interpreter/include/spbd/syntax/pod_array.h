// PodArray: the syntax tree's growable arrays; large ones are mapped in huge pages.
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <type_traits>
#include <utility>

namespace spbd::syntax {

namespace detail {

// Raw storage of a PodArray. From kMappedBytes up it is a mapping of its own, aligned to
// 2 MiB and advised for transparent huge pages: on a machine where a first touch of a
// 4 KiB page costs microseconds, page faults were the largest cost of parsing
// (bench/README.md). A mapping also grows (mremap) and shrinks (munmap of its tail)
// without copying, so reserving far more than is used costs only address space.
struct RawBlock {
  void* data = nullptr;
  size_t bytes = 0;
  bool mapped = false;
};
// From here on, zeroing a 2 MiB page costs less than the faults of the 4 KiB pages used
// (parsing 0.5 MB of text took 5.0 ms instead of 8.0 with 2 MiB here).
inline constexpr size_t kMappedBytes = size_t{1} << 20;
// Makes the block hold `bytes` (0 frees it), keeping its first `keep` bytes. A mapped
// block shrinks to whole 4 KiB pages; one that grows to kMappedBytes becomes mapped.
void resize_block(RawBlock& b, size_t bytes, size_t keep);

}  // namespace detail

// A std::vector-like array of trivially copyable values, reserved up front by its user.
template <class T>
class PodArray {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  PodArray() = default;
  PodArray(const PodArray& o) { *this = o; }
  PodArray(PodArray&& o) noexcept : b_(std::exchange(o.b_, {})), size_(std::exchange(o.size_, 0)) {}
  PodArray& operator=(const PodArray& o) {
    if (this == &o) return *this;
    size_ = 0;
    reserve(o.size_);
    if (o.size_) std::memcpy(data(), o.data(), o.size_ * sizeof(T));
    size_ = o.size_;
    return *this;
  }
  PodArray& operator=(PodArray&& o) noexcept {
    std::swap(b_, o.b_);
    std::swap(size_, o.size_);
    return *this;
  }
  ~PodArray() { detail::resize_block(b_, 0, 0); }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return b_.bytes / sizeof(T); }
  T* data() { return static_cast<T*>(b_.data); }
  const T* data() const { return static_cast<const T*>(b_.data); }
  T& operator[](size_t i) { return data()[i]; }
  const T& operator[](size_t i) const { return data()[i]; }
  T& back() { return data()[size_ - 1]; }
  std::span<const T> span() const { return {data(), size_}; }

  void reserve(size_t n) {
    if (n > capacity()) detail::resize_block(b_, n * sizeof(T), size_ * sizeof(T));
  }
  void push_back(const T& v) {
    if (size_ == capacity()) grow(size_ + 1);
    data()[size_++] = v;
  }
  void append(const T* p, size_t n) {
    if (size_ + n > capacity()) grow(size_ + n);
    if (n) std::memcpy(data() + size_, p, n * sizeof(T));
    size_ += n;
  }
  // Elements [size(), n) were written through data() (n <= capacity()), or n < size().
  void set_size(size_t n) { size_ = n; }
  // Gives back the unused capacity: no copy for a mapped array, nor for malloc's in-place
  // shrink of a small one.
  void shrink_to_fit() { detail::resize_block(b_, size_ * sizeof(T), size_ * sizeof(T)); }

 private:
  void grow(size_t n) { reserve(n > 2 * capacity() + 16 ? n : 2 * capacity() + 16); }

  detail::RawBlock b_;
  size_t size_ = 0;
};

}  // namespace spbd::syntax
