// Unit tests of PodArray: growing from malloc to a mapping and within it, shrinking, copying.
#include "spbd/syntax/pod_array.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace spbd::syntax {
namespace {

void expect_counts(const PodArray<uint32_t>& a, size_t n) {
  ASSERT_EQ(a.size(), n);
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(a[i], i);
}

TEST(PodArray, GrowsPastTheMappingThresholdAndWithinAMapping) {
  PodArray<uint32_t> a;
  size_t n = 3 * detail::kMappedBytes / sizeof(uint32_t) + 5;  // malloc, then mapped, then mremap
  for (size_t i = 0; i < n; ++i) a.push_back(static_cast<uint32_t>(i));
  expect_counts(a, n);
  EXPECT_GE(a.capacity(), n);
}

TEST(PodArray, ShrinksToWhatItHoldsAndStillGrows) {
  PodArray<uint32_t> big;
  big.reserve(8 * detail::kMappedBytes);
  for (uint32_t i = 0; i < 1000; ++i) big.push_back(i);
  big.shrink_to_fit();
  expect_counts(big, 1000);
  EXPECT_EQ(big.capacity() * sizeof(uint32_t), 4096u);  // a mapping keeps whole pages
  for (uint32_t i = 1000; i < 5000; ++i) big.push_back(i);
  expect_counts(big, 5000);

  PodArray<uint32_t> small;
  small.reserve(100);
  for (uint32_t i = 0; i < 10; ++i) small.push_back(i);
  small.shrink_to_fit();
  EXPECT_EQ(small.capacity(), 10u);
  expect_counts(small, 10);
  small.set_size(0);
  small.shrink_to_fit();
  EXPECT_EQ(small.capacity(), 0u);
}

TEST(PodArray, CopiesAndMoves) {
  PodArray<uint32_t> a;
  for (uint32_t i = 0; i < 300000; ++i) a.push_back(i);  // mapped
  PodArray<uint32_t> b = a;
  expect_counts(b, 300000);
  PodArray<uint32_t> c = std::move(a);
  expect_counts(c, 300000);
  EXPECT_TRUE(a.empty());
  PodArray<uint32_t> d;
  d.push_back(7);
  d = c;
  expect_counts(d, 300000);
  d = PodArray<uint32_t>();
  EXPECT_TRUE(d.empty());
  const uint32_t three[] = {0, 1, 2};
  d.append(three, 3);
  expect_counts(d, 3);
}

}  // namespace
}  // namespace spbd::syntax
