// Unit tests of LineVector: its buffers start on a cache line and hold whole lines, so
// that two of them never share one.
#include "world/cache_lines.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace spbd::world {
namespace {

uintptr_t address(const void* p) { return reinterpret_cast<uintptr_t>(p); }

TEST(LineVector, BuffersStartOnALineAndNoTwoShareOne) {
  LineVector<double> a(3, 1.0), b(3, 2.0), c(17, 3.0);
  LineVector<int32_t> d(5, 4);
  for (uintptr_t p : {address(a.data()), address(b.data()), address(c.data()), address(d.data())})
    EXPECT_EQ(p % kCacheLine, 0u);
  // The lines each buffer touches: [start, start + size rounded up to lines).
  auto lines = [](const void* p, size_t bytes) {
    uintptr_t first = address(p) / kCacheLine;
    return std::pair{first, first + (bytes + kCacheLine - 1) / kCacheLine};
  };
  std::pair<uintptr_t, uintptr_t> spans[] = {lines(a.data(), 3 * sizeof(double)), lines(b.data(), 3 * sizeof(double)),
                                             lines(c.data(), 17 * sizeof(double)), lines(d.data(), 5 * sizeof(int32_t))};
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = i + 1; j < 4; ++j)
      EXPECT_TRUE(spans[i].second <= spans[j].first || spans[j].second <= spans[i].first) << i << " and " << j;
  a.resize(100, 5.0);  // grows as a vector does, its values kept
  EXPECT_EQ(a[0], 1.0);
  EXPECT_EQ(a[99], 5.0);
  EXPECT_EQ(address(a.data()) % kCacheLine, 0u);
}

}  // namespace
}  // namespace spbd::world
