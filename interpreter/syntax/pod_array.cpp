// PodArray storage: malloc for small arrays, 2 MiB-aligned huge-page mappings for large ones.
#include "spbd/syntax/pod_array.h"

#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace spbd::syntax::detail {
namespace {

constexpr size_t kPage = 4096;
constexpr size_t kHugePage = size_t{2} << 20;

size_t round_up(size_t n, size_t to) { return (n + to - 1) / to * to; }

#if defined(__linux__)
// A fresh mapping of round_up(bytes, 2 MiB) bytes at a 2 MiB boundary (the kernel backs
// only aligned 2 MiB ranges with huge pages), advised for them. Untouched pages cost nothing.
void* map_aligned(size_t bytes) {
  size_t want = round_up(bytes, kHugePage);
  void* raw = mmap(nullptr, want + kHugePage, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  uintptr_t start = reinterpret_cast<uintptr_t>(raw);
  uintptr_t aligned = round_up(start, kHugePage);
  if (aligned > start) munmap(raw, aligned - start);
  if (size_t tail = start + kHugePage - aligned)  // what is left after aligned + want
    munmap(reinterpret_cast<void*>(aligned + want), tail);
  void* p = reinterpret_cast<void*>(aligned);
  madvise(p, want, MADV_HUGEPAGE);  // advice only: without it the array still works
  return p;
}
#endif

}  // namespace

void resize_block(RawBlock& b, size_t bytes, [[maybe_unused]] size_t keep) {
#if defined(__linux__)
  if (b.mapped) {
    if (bytes == 0) {
      munmap(b.data, b.bytes);
      b = {};
    } else if (size_t want = round_up(bytes, kPage); want <= b.bytes) {
      if (want < b.bytes) munmap(static_cast<char*>(b.data) + want, b.bytes - want);
      b.bytes = want;
    } else {  // grows in place or moves its pages, never copies them
      want = round_up(bytes, kHugePage);
      void* p = mremap(b.data, b.bytes, want, MREMAP_MAYMOVE);
      if (p == MAP_FAILED) throw std::bad_alloc();
      madvise(p, want, MADV_HUGEPAGE);
      b.data = p;
      b.bytes = want;
    }
    return;
  }
  if (bytes >= kMappedBytes) {
    void* p = map_aligned(bytes);
    if (keep) std::memcpy(p, b.data, keep);
    std::free(b.data);
    b = {p, round_up(bytes, kHugePage), true};
    return;
  }
#endif
  if (bytes == 0) {
    std::free(b.data);
    b = {};
    return;
  }
  void* p = std::realloc(b.data, bytes);
  if (!p) throw std::bad_alloc();
  b.data = p;
  b.bytes = bytes;
}

}  // namespace spbd::syntax::detail
