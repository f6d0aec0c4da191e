// Unit tests of the quadrant leap field: every cell's four leaps against a search of
// every wall cell, on random grids and on a long one where leaps reach their cap.
#include "world/leap_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace spbd::world {
namespace {

// Quadrant q's byte of cell (x, y), by trying every wall cell of the grid.
uint32_t leap_by_search(const OccupancyGrid& g, int x, int y, int q) {
  if (g.occupied(x, y)) return 0;
  const int ax = (q & 1) ? -1 : 1, ay = (q & 2) ? -1 : 1;
  int64_t best = -1;
  for (int wy = 0; wy < g.height(); ++wy)
    for (int wx = 0; wx < g.width(); ++wx) {
      if (!g.occupied(wx, wy) || (wx - x) * ax < 0 || (wy - y) * ay < 0) continue;
      int64_t a = std::max(std::abs(wx - x) - 1, 0), b = std::max(std::abs(wy - y) - 1, 0);
      if (best < 0 || a * a + b * b < best) best = a * a + b * b;
    }
  if (best < 0) return 1 + kMaxLeap;
  return 1 + static_cast<uint32_t>(std::min<double>(kMaxLeap, std::floor(std::sqrt(static_cast<double>(best)))));
}

uint32_t byte_of(uint32_t cell, int q) { return (cell >> (8 * q)) & 0xff; }

TEST(LeapField, EveryQuadrantsLeapIsTheSearchOfEveryWallCell) {
  std::mt19937 rng(3);
  int walls_seen = 0;
  for (int grid = 0; grid < 24; ++grid) {
    std::uniform_int_distribution<int> size(1, 60);
    int w = size(rng), h = size(rng);
    OccupancyGrid g(w, h, 0.05, 0, 0);
    std::bernoulli_distribution wall(grid % 3 == 0 ? 0.01 : 0.08);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (wall(rng)) g.set_occupied(x, y, true), ++walls_seen;
    std::vector<uint32_t> field = quadrant_leaps(g);
    ASSERT_EQ(field.size(), static_cast<size_t>(w * h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int q = 0; q < 4; ++q)
          ASSERT_EQ(byte_of(field[static_cast<size_t>(y * w + x)], q), leap_by_search(g, x, y, q))
              << "grid " << grid << " (" << w << " x " << h << ") cell (" << x << ", " << y << ") quadrant " << q;
  }
  EXPECT_GT(walls_seen, 1000);  // the leaps were tried against walls, not open grids alone
}

// The least of a cell's four leaps is its leap in every direction: the distance to the
// nearest wall cell, grown by a cell all round.
TEST(LeapField, TheLeastOfTheFourIsTheLeapFromTheNearestWall) {
  OccupancyGrid g(30, 20, 0.05, 0, 0);
  g.set_occupied(12, 7, true), g.set_occupied(25, 15, true), g.set_occupied(3, 18, true);
  std::vector<uint32_t> field = quadrant_leaps(g);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      uint32_t c = field[static_cast<size_t>(y * 30 + x)], least = 255;
      for (int q = 0; q < 4; ++q) least = std::min(least, byte_of(c, q));
      uint32_t nearest = 255;
      for (int q = 0; q < 4; ++q) nearest = std::min(nearest, leap_by_search(g, x, y, q));
      EXPECT_EQ(least, nearest) << x << ", " << y;
    }
  // Beside the wall at (12, 7): a step toward it, a leap away from it.
  uint32_t beside = field[7 * 30 + 11];
  EXPECT_EQ(byte_of(beside, 0), 1u);   // up x: the wall is the next cell
  EXPECT_GT(byte_of(beside, 1), 1u);   // down x: the nearest wall that way is (3, 18)
}

TEST(LeapField, LeapsStopAtTheirCapAndAGridWithoutWallsLeapsAsFarAsItMay) {
  OccupancyGrid g(700, 3, 0.02, 0, 0);
  g.set_occupied(699, 1, true);
  std::vector<uint32_t> field = quadrant_leaps(g);
  EXPECT_EQ(byte_of(field[1 * 700 + 0], 0), 1u + kMaxLeap);       // 697 cells from the wall: capped
  EXPECT_EQ(byte_of(field[1 * 700 + 600], 0), 1u + 98u);          // 99 cells on, less one
  EXPECT_EQ(byte_of(field[1 * 700 + 600], 1), 1u + kMaxLeap);     // the wall is behind: no wall that way
  EXPECT_EQ(byte_of(field[1 * 700 + 699], 2), 0u);                // in the wall
  OccupancyGrid open(5, 5, 0.1, 0, 0), none;
  for (uint32_t c : quadrant_leaps(open)) EXPECT_EQ(c, 0xffffffffu);
  EXPECT_TRUE(quadrant_leaps(none).empty());
}

}  // namespace
}  // namespace spbd::world
