// The quadrant leap field: for each quadrant, a column pass finds each cell's nearest wall
// above (or below) it, a row pass the nearest of those ahead (or behind) it.
#include "world/leap_field.h"

#include <cmath>
#include <limits>

namespace spbd::world {

namespace {

constexpr int64_t kNone = std::numeric_limits<int64_t>::max();  // no wall cell at all

// The lower envelope of parabolas (t - j)^2 + g[j] along a line of cells, for
// nearest_ahead(): they are added from the line's end back, and asked about at the cell
// each was added at, so the last added is always the envelope's leftmost, and a part of
// it right of the cell asked about is never needed again. Where two parabolas cross is
// kept as a fraction of whole numbers: the choices are exact.
class Envelope {
 public:
  explicit Envelope(size_t n) : vertex_(n), from_(n) {}
  // d[i] = min over j >= i of (j - i)^2 + g[j] (kNone if every such g[j] is kNone).
  void nearest_ahead(const std::vector<int64_t>& g, std::vector<int64_t>& d) {
    const int n = static_cast<int>(g.size());
    front_ = back_ = n;
    for (int i = n - 1; i >= 0; --i) {
      if (g[i] != kNone) add(g, i);
      // The rightmost part begins right of i: the cells asked about from here on are left of it.
      while (back_ - front_ > 1 && from_[back_ - 1].right_of(i)) --back_;
      if (front_ == back_) {
        d[i] = kNone;
        continue;
      }
      int64_t j = vertex_[back_ - 1], along = j - i;
      d[i] = along * along + g[j];
    }
  }

 private:
  struct Crossing {  // at t = num / den, den > 0
    int64_t num, den;
    bool right_of(int64_t t) const { return num > t * den; }
    bool not_left_of(const Crossing& o) const { return num * o.den >= o.num * den; }
  };
  void add(const std::vector<int64_t>& g, int i) {
    while (front_ < back_) {
      int64_t j = vertex_[front_];
      // Where parabola i (nearer the line's start) stops being the lower of the two.
      Crossing s{g[j] - g[i] + j * j - int64_t{i} * i, 2 * (j - i)};
      if (front_ + 1 < back_ && s.not_left_of(from_[front_ + 1])) {  // j is nowhere the lowest now
        ++front_;
        continue;
      }
      from_[front_] = s;
      break;
    }
    vertex_[--front_] = i;
  }

  std::vector<int> vertex_;     // the parabolas of the envelope, left to right, in [front_, back_) ...
  std::vector<Crossing> from_;  // ... and where each is lowest from (but the front, lowest from -infinity)
  int front_ = 0, back_ = 0;
};

// floor(sqrt(d2)), at most kMaxLeap. (Below kMaxLeap^2 the square root of a whole number
// is never within a double's rounding of the next whole number: no correction needed.)
int whole_cells(int64_t d2) {
  if (d2 >= int64_t{kMaxLeap} * kMaxLeap) return kMaxLeap;
  return static_cast<int>(std::sqrt(static_cast<double>(d2)));
}

// The walls, with a free border of one cell all round: cell (x, y) at
// [(y + 1) * stride + x + 1], stride = width + 2.
struct PaddedWalls {
  int w, h;
  size_t stride;
  std::vector<uint8_t> cells;
  explicit PaddedWalls(const OccupancyGrid& grid)
      : w(grid.width()), h(grid.height()), stride(static_cast<size_t>(w) + 2),
        cells(stride * static_cast<size_t>(h + 2), 0) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) cells[start(y) + static_cast<size_t>(x)] = grid.occupied(x, y);
  }
  const uint8_t* row(int y) const { return &cells[start(y)]; }  // y in [-1, h]
  size_t start(int y) const { return static_cast<size_t>(y + 1) * stride + 1; }  // of row y's cell 0
};

// Byte q of every cell: quadrant q's leap. The quadrant's walls are grown by a cell
// toward the cells that look at them (a wall cell at (x', y') also marks (x' - 1, y'),
// (x', y' - 1) and (x' - 1, y' - 1) for the quadrant up both axes): the distances between
// cell centres to those are then the lower bounds from anywhere in a cell. Rows are taken
// from the quadrant's far end along y back, each row's cells in the quadrant's order
// along x (position p is cell x = p, or w - 1 - p down x).
void fill_quadrant(const PaddedWalls& walls, int q, std::vector<uint32_t>& field) {
  const int w = walls.w, h = walls.h;
  const bool down_x = (q & 1) != 0, down_y = (q & 2) != 0;
  const auto width = static_cast<size_t>(w);
  const int first_x = down_x ? w - 1 : 0, step = down_x ? -1 : 1;  // cell x of position p: first_x + step * p
  std::vector<uint8_t> wall(width), beside(width + 1, 0);  // along the row, in position order
  std::vector<int> last(width, -1);  // each position's nearest grown wall ahead along y (a row), -1 none
  std::vector<int64_t> g(width), d(width);
  Envelope envelope(width);
  const int shift = 8 * q;
  for (int k = 0; k < h; ++k) {
    const int y = down_y ? k : h - 1 - k;
    const uint8_t *here = walls.row(y) + first_x, *before = walls.row(down_y ? y - 1 : y + 1) + first_x;
    for (int p = 0; p < w; ++p) wall[p] = here[step * p], beside[p] = wall[p] | before[step * p];
    for (int p = 0; p < w; ++p) {
      if (beside[p] | beside[p + 1]) last[p] = k;  // grown: this row or the one before it along y, or the next cell
      int64_t along = k - last[p];
      g[p] = last[p] < 0 ? kNone : along * along;
    }
    envelope.nearest_ahead(g, d);
    uint32_t* row = &field[static_cast<size_t>(y) * width + static_cast<size_t>(first_x)];
    for (int p = 0; p < w; ++p) {
      uint32_t leap = d[p] == kNone ? kMaxLeap : static_cast<uint32_t>(whole_cells(d[p]));
      row[step * p] |= (wall[p] ? 0u : 1 + leap) << shift;
    }
  }
}

}  // namespace

std::vector<uint32_t> quadrant_leaps(const OccupancyGrid& grid) {
  std::vector<uint32_t> field(static_cast<size_t>(grid.width()) * static_cast<size_t>(grid.height()), 0);
  if (field.empty()) return field;
  PaddedWalls walls(grid);
  for (int q = 0; q < 4; ++q) fill_quadrant(walls, q, field);
  return field;
}

}  // namespace spbd::world
