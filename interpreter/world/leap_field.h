// How far a ray may leap from a cell without entering a wall, for each quadrant of
// directions it may go in: the ray caster's field (ray_caster.h).
#pragma once

#include <cstdint>
#include <vector>

#include "spbd/world/occupancy_grid.h"

namespace spbd::world {

// The quadrant of directions a ray along (dx, dy) goes in: bit 0 set if it goes down x
// (dx < 0), bit 1 if down y (dy < 0). Along it, the ray only meets cells of its quadrant
// of the cell it is in: those no lower along x (bit 0 clear) or no higher (set), and the
// same along y.
inline int quadrant_of(double dx, double dy) { return (dx < 0) | ((dy < 0) << 1); }

// Per cell of the grid (row-major from the bottom row), four bytes, byte q (bits 8q to
// 8q + 7) for quadrant q: 0 in a wall, else 1 + the whole cells (at most 254) that a ray
// going in quadrant q may leap from anywhere in the cell without entering a wall: the
// distance from the cell to the nearest wall cell of its quadrant q, less one cell along
// each axis (a lower bound from any point in the cell), rounded down. Exact: squared
// distances of whole cells, by a column pass and a lower envelope of parabolas along each
// row (Felzenszwalb & Huttenlocher's, each row's cells taken in the quadrant's order).
// The least of the four bytes is the same for every direction: the distance to the
// nearest wall of any quadrant.
std::vector<uint32_t> quadrant_leaps(const OccupancyGrid& grid);

constexpr int kMaxLeap = 254;  // cells: a leap fits a byte with the wall's 0 beside it

}  // namespace spbd::world
