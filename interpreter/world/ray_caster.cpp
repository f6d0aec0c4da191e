// The ray caster: distance fields of whole cells, one for each quadrant of directions
// (leap_field.h), then leaps and an exact cell walk whose crossings are computed from the
// ray's origin.
#include "world/ray_caster.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "world/leap_field.h"

#if SPBD_VECTOR_LANES
#include <immintrin.h>
#endif

namespace spbd::world {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// floor() for the cell coordinates of points near the grid, without a library call.
int floor_to_int(double v) {
  int i = static_cast<int>(v);
  return i - (v < i);
}

// Where a ray along (dx, dy) finds its leaps in a cell's four bytes.
int shift_of(double dx, double dy) { return 8 * quadrant_of(dx, dy); }

uint8_t leap_byte(uint32_t cell, int shift) { return static_cast<uint8_t>(cell >> shift); }

}  // namespace

// A ray being walked, in grid units (one cell = 1), its origin at (gx, gy).
struct RayCaster::Walk {
  double gx, gy, dx, dy, t_max;
  double inv_dx, inv_dy;  // infinite along an axis the ray does not move on
  double t;               // how far it has come: where it entered cell (cx, cy) or leapt to
  int cx, cy;
  int step_x, step_y;     // +1 along an axis it does not move on, so that crossings are +infinite
  int ahead_x, ahead_y;   // 1 if the next boundary is the cell's upper one, else 0
  int shift;              // where its quadrant's leaps are in a cell's four bytes
  bool stepped;           // entered (cx, cy) across a boundary (not by a leap) ...
  bool crossed_x;         // ... an x boundary
  double* range;          // where the ray's range goes ...
  double reach;           // ... and its max_range
};

RayCaster::RayCaster(const OccupancyGrid& grid)
    : grid_(&grid), width_(grid.width()), height_(grid.height()), inv_resolution_(1.0 / grid.resolution()) {
  if (width_ == 0 || height_ == 0) return;
  field_ = quadrant_leaps(grid);
}

double RayCaster::clearance(double x, double y) const {
  if (!grid_ || field_.empty()) return std::numeric_limits<double>::max();
  int cx = grid_->cell_x(x), cy = grid_->cell_y(y);
  if (!grid_->in_bounds(cx, cy)) return std::numeric_limits<double>::max();
  // The nearest wall of any quadrant: the least of the four.
  uint32_t four = cell(cx, cy);
  uint8_t c = std::min({leap_byte(four, 0), leap_byte(four, 8), leap_byte(four, 16), leap_byte(four, 24)});
  return c == 0 ? 0.0 : (c - 1) * grid_->resolution();
}

// Where rays from (x, y) start, in grid units: the same for every ray of a scan.
struct RayCaster::Origin {
  double x, y;    // as given
  double gx, gy;  // in grid units
  bool inside;    // on the grid
  int cx, cy;     // its cell, if inside
  uint32_t c;     // and that cell's leaps
  // The cells every ray from here of the quadrant at `shift` surely leaps at its first
  // move (advance()'s c - 1 where it leaps), or -infinity if it does not leap (in or
  // beside a wall that way, off the grid).
  double free_leap(int shift) const {
    uint8_t leap = leap_byte(c, shift);
    return inside && leap > 1 ? leap - 1 : -kInfinity;
  }
};

RayCaster::Origin RayCaster::origin_of(double x, double y) const {
  Origin o{x, y, (x - grid_->origin_x()) * inv_resolution_, (y - grid_->origin_y()) * inv_resolution_, false, 0, 0, 0};
  o.inside = o.gx >= 0 && o.gy >= 0 && o.gx < width_ && o.gy < height_;
  if (o.inside) o.cx = floor_to_int(o.gx), o.cy = floor_to_int(o.gy), o.c = cell(o.cx, o.cy);
  return o;
}

// The cell of a fan's origin, asked for before the fans are cast: origin_of() finds it in
// cache then, instead of waiting on each fan's in turn (a robot's sonars are sixteen fans
// of a ray each: the waits were a thirtieth of a crowd's time, Dec 15 2026).
void RayCaster::ask_for_origin(double x, double y) const {
  double gx = (x - grid_->origin_x()) * inv_resolution_, gy = (y - grid_->origin_y()) * inv_resolution_;
  if (gx >= 0 && gy >= 0 && gx < width_ && gy < height_)
    __builtin_prefetch(&field_[index(static_cast<int>(gx), static_cast<int>(gy))]);
}

double RayCaster::cast(double x, double y, double dx, double dy, double max_range) const {
  RayQuery ray{x, y, dx, dy, max_range};
  double range = max_range;
  cast({&ray, 1}, {&range, 1});
  return range;
}

// Sets up the walk of a ray, and takes its first leap; false if it misses the grid
// (or leaves it by that leap). Rays shorter than that leap are not started (cast()
// tells them).
// Outside the grid all is free: a ray from outside starts where it enters the grid.
// (Not forced inline into cast(), nor advance(): that took a sixth of the instructions
// of a move away but made the walk slower by CPU time, Dec 15 2026.)
bool RayCaster::start(const RayQuery& ray, const Origin& o, Walk& w) const {
  // Worked in locals and stored once (the walk and the ray might alias, for the compiler).
  const double dx = ray.dx, dy = ray.dy, gx = o.gx, gy = o.gy;
  const double t_max = ray.max_range * inv_resolution_;
  const int shift = shift_of(dx, dy);
  double t = 0;
  int cx = o.cx, cy = o.cy;
  if (o.inside) {
    // advance()'s first move, here: the leap out of the origin's cell (the caller has
    // made sure it ends short of t_max), unless that is a wall or beside one.
    if (uint8_t c = leap_byte(o.c, shift); c > 1) {
      t = c - 1;
      cx = floor_to_int(gx + dx * t), cy = floor_to_int(gy + dy * t);
      // The grid is convex: a ray that leaves it never returns, and hits nothing.
      if (static_cast<unsigned>(cx) >= static_cast<unsigned>(width_) ||
          static_cast<unsigned>(cy) >= static_cast<unsigned>(height_))
        return false;
    }
  } else {
    double enter = 0, leave = t_max;
    auto slab = [&](double g, double d, double size) {
      if (d == 0) {
        if (g < 0 || g >= size) enter = kInfinity;
        return;
      }
      double t0 = (0 - g) / d, t1 = (size - g) / d;
      enter = std::max(enter, std::min(t0, t1)), leave = std::min(leave, std::max(t0, t1));
    };
    slab(gx, dx, width_);
    slab(gy, dy, height_);
    if (enter > leave) return false;
    t = enter;
    // Clamped: a ray entering from outside starts on the grid's edge.
    cx = std::clamp(floor_to_int(gx + dx * t), 0, width_ - 1);
    cy = std::clamp(floor_to_int(gy + dy * t), 0, height_ - 1);
  }
  w.gx = gx, w.gy = gy, w.dx = dx, w.dy = dy, w.t_max = t_max;
  w.inv_dx = dx != 0 ? 1 / dx : kInfinity, w.inv_dy = dy != 0 ? 1 / dy : kInfinity;
  w.step_x = dx < 0 ? -1 : 1, w.step_y = dy < 0 ? -1 : 1;
  w.ahead_x = dx >= 0, w.ahead_y = dy >= 0, w.shift = shift;
  w.t = t, w.cx = cx, w.cy = cy, w.stepped = false, w.crossed_x = false;
  return true;
}

// One move of a walk: a leap while the field allows, else a step into the cell beyond
// the nearer of the next x and y boundaries, each crossing computed afresh from the
// origin (no sum of steps to drift). False when the walk is over: w.t is then where
// the ray enters a wall, or infinite. Four moves in five are leaps: a branch between
// leap and step does less than computing both and choosing by masks (as the walk did
// until Dec 15 2026), and measured faster (bench/README.md).
bool RayCaster::advance(Walk& w) const {
  uint8_t c = leap_byte(cell(w.cx, w.cy), w.shift);
  if (c == 0) {
    // The exact crossing into the wall: one division from the origin.
    if (w.stepped) w.t = w.crossed_x ? (w.cx + 1 - w.ahead_x - w.gx) / w.dx : (w.cy + 1 - w.ahead_y - w.gy) / w.dy;
    return false;
  }
  if (c > 1) {
    w.t += c - 1;
    w.cx = floor_to_int(w.gx + w.dx * w.t), w.cy = floor_to_int(w.gy + w.dy * w.t);
    w.stepped = false;
  } else {
    double tx = (w.cx + w.ahead_x - w.gx) * w.inv_dx;
    double ty = (w.cy + w.ahead_y - w.gy) * w.inv_dy;
    int along_x = tx < ty;  // a tie steps along y, as the walk always has
    w.t = std::min(tx, ty);
    w.cx += along_x * w.step_x, w.cy += (1 - along_x) * w.step_y;
    w.stepped = true, w.crossed_x = along_x;
  }
  // The grid is convex: a ray that leaves it never returns.
  bool outside = static_cast<unsigned>(w.cx) >= static_cast<unsigned>(width_) ||
                 static_cast<unsigned>(w.cy) >= static_cast<unsigned>(height_);
  if (w.t >= w.t_max || outside) {
    w.t = kInfinity;
    return false;
  }
  // The next move of this walk comes after a move of every other lane: its cell is in
  // cache by then, instead of the walk waiting on it.
  __builtin_prefetch(&field_[index(w.cx, w.cy)]);
  return true;
}

// A ray to walk from its origin's cell on the grid, not started (the walk's first move
// is its start's leap): its direction, its reach and where its range goes.
struct RayCaster::GridRay {
  double dx, dy, reach;
  double* range;
};

// The rays of a cast, handed out in order to be walked; those that need no walk (shorter
// than the free space round their origin, or missing the grid) are answered at once.
struct RayCaster::Feed {
  const RayCaster& caster;
  std::span<const RayQuery> rays;
  std::span<double> ranges;
  size_t next = 0;
  // The rays of a scan share their origin: it is worked out once.
  Origin from{std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, false, 0, 0, 0};

  // A ray shorter than the free space its way from its origin hits nothing (advance()'s
  // first move would leap past its end, by the same comparison), so it is not walked.
  bool short_of_walls(const RayQuery& ray) {
    if (ray.x != from.x || ray.y != from.y) from = caster.origin_of(ray.x, ray.y);
    return from.free_leap(shift_of(ray.dx, ray.dy)) >= ray.max_range * caster.inv_resolution_;
  }
  // The next ray if it needs a walk from a point on the grid (its origin in `from`);
  // false if there is none or it is from elsewhere (next_walk() tells).
  bool next_from_grid(GridRay& out) {
    for (; next < rays.size(); ++next) {
      const RayQuery& ray = rays[next];
      if (!short_of_walls(ray)) {
        if (!from.inside) return false;
        out = {ray.dx, ray.dy, ray.max_range, &ranges[next]};
        ++next;
        return true;
      }
      ranges[next] = ray.max_range;
    }
    return false;
  }
  // The next ray that needs a walk, started in w; false when there is none.
  bool next_walk(Walk& w) {
    for (; next < rays.size(); ++next) {
      if (!short_of_walls(rays[next]) && caster.start(rays[next], from, w)) {
        w.range = &ranges[next], w.reach = rays[next].max_range;
        ++next;
        return true;
      }
      ranges[next] = rays[next].max_range;
    }
    return false;
  }
};

// The rays of fans, handed out fan by fan, as Feed hands out rays: a fan's origin is
// worked out once, and its rays read from its arrays.
struct RayCaster::FanFeed {
  const RayCaster& caster;
  std::span<const RayFan> fans;
  size_t fan = 0, next = 0;  // the next ray: fans[fan]'s ray `next`
  bool found = false;        // fans[fan]'s origin is in `from`
  Origin from{};
  double free_leap[4] = {};  // from.free_leap() of each quadrant, in grid units

  // The fan of the next ray, its origin found; nullptr when all are handed out.
  const RayFan* current() {
    for (; fan < fans.size(); ++fan, next = 0, found = false)
      if (next < fans[fan].n) {
        if (!found) {
          from = caster.origin_of(fans[fan].x, fans[fan].y), found = true;
          for (int q = 0; q < 4; ++q) free_leap[q] = from.free_leap(8 * q);
        }
        return &fans[fan];
      }
    return nullptr;
  }
  // Feed::short_of_walls(), for ray `next` of fan f.
  bool short_of_walls(const RayFan& f) const {
    return free_leap[quadrant_of(f.dx[next], f.dy[next])] >= f.reach[next] * caster.inv_resolution_;
  }
  bool next_from_grid(GridRay& out) {
    for (const RayFan* f; (f = current()) != nullptr;) {
      if (!from.inside) return false;
      for (; next < f->n; ++next) {
        if (short_of_walls(*f)) {
          f->ranges[next] = f->reach[next];
          continue;
        }
        out = {f->dx[next], f->dy[next], f->reach[next], &f->ranges[next]};
        ++next;
        return true;
      }
    }
    return false;
  }
  bool next_walk(Walk& w) {
    for (const RayFan* f; (f = current()) != nullptr;)
      for (; next < f->n; ++next) {
        RayQuery ray{f->x, f->y, f->dx[next], f->dy[next], f->reach[next]};
        if (!short_of_walls(*f) && caster.start(ray, from, w)) {
          w.range = &f->ranges[next], w.reach = ray.max_range;
          ++next;
          return true;
        }
        f->ranges[next] = ray.max_range;
      }
    return false;
  }
};

// A walk's range, from where it ended (t, infinite if it met no wall).
void RayCaster::finish(double* range, double reach, double t, double t_max) const {
  *range = t < t_max ? std::min(t * grid_->resolution(), reach) : reach;
}

// Walks kLanes rays at a time, a move of each in turn: their memory reads and
// arithmetic overlap instead of waiting on each other.
template <class Rays>
void RayCaster::cast_scalar(Rays& feed) const {
  constexpr int kLanes = 8;
  Walk lanes[kLanes];
  int active = 0;
  while (active < kLanes && feed.next_walk(lanes[active])) ++active;
  while (active > 0)
    for (int l = 0; l < active;) {
      if (advance(lanes[l])) {
        ++l;
        continue;
      }
      finish(lanes[l].range, lanes[l].reach, lanes[l].t, lanes[l].t_max);
      if (!feed.next_walk(lanes[l])) lanes[l] = lanes[--active];
    }
}

#if SPBD_VECTOR_LANES
namespace {

// The walks of the vector lanes, an array for each of a walk's quantities, as the vectors
// load them; a bit of `live` for each lane with a ray. Every lane starts with defined
// values (a lane without a ray is moved, unheeded): the vector code never reads an
// uninitialised double. A lane whose ray is done keeps its.
template <int kLanes>
struct LaneWalks {
  static_assert(kLanes <= 32, "a lane's bit in an unsigned mask");
  static constexpr int kCount = kLanes;
  alignas(64) double gx[kLanes], gy[kLanes], dx[kLanes], dy[kLanes];
  alignas(64) double inv_dx[kLanes], inv_dy[kLanes], t[kLanes], t_max[kLanes];
  alignas(64) double cx[kLanes], cy[kLanes];
  alignas(64) double stepped[kLanes], crossed_x[kLanes];  // all bits set for true, as compares give
  alignas(64) int32_t shift[kLanes];  // where the lane's leaps are in a cell's four bytes
  alignas(64) int32_t cell[kLanes];   // the index of its cell (cx, cy) in the field
  double* range[kLanes];  // where each lane's range goes ...
  double reach[kLanes];   // ... and its max_range
  unsigned live = 0;
  LaneWalks() {
    for (int l = 0; l < kLanes; ++l) {
      cx[l] = cy[l] = 0, t[l] = 0, t_max[l] = kInfinity, stepped[l] = crossed_x[l] = 0;
      gx[l] = gy[l] = 0.5, dx[l] = 1, dy[l] = 0, inv_dx[l] = 1, inv_dy[l] = kInfinity, shift[l] = 0, cell[l] = 0;
    }
  }
};

// AVX2: six groups of four lanes. More walks in flight hide more of the wait for each
// walk's next cell (which, with four bytes a cell, is seldom in the nearest caches):
// against three groups, -2.5 % of a crowd's time a step on one thread, Dec 15 2026;
// eight were no faster than six.
using VectorWalks = LaneWalks<24>;
// AVX-512: four groups of eight, a move of eight walks by each instruction.
using WideWalks = LaneWalks<32>;

// advance() on the four walks of lanes [first, first + 4) at once, in AVX2's four doubles:
// a move of each (a leap, a step, or none in a wall) by the same operations on the same
// operands as advance(), in the same order (no fused multiply-add: the target is AVX2
// alone), so the same bits. A lane with no ray reads the first cell; its move is unheeded.
// Returns a bit for each lane whose walk ended (in a wall, past its reach, off the grid);
// `walls` gets one for each in a wall.
// Inlined into the walk (Dec 15 2026: a call for each move cost 3 % of a crowd's step).
__attribute__((target("avx2"), always_inline)) inline unsigned move_four(VectorWalks& w, int first,
                                                                         const uint32_t* field, int width, int height,
                                                                         unsigned& walls) {
  const __m256d one = _mm256_set1_pd(1), zero = _mm256_setzero_pd(), all = _mm256_cmp_pd(zero, zero, _CMP_EQ_OQ);
  const __m256d w_cells = _mm256_set1_pd(width), h_cells = _mm256_set1_pd(height);
  unsigned group = w.live >> first;
  __m256d cx = _mm256_load_pd(w.cx + first), cy = _mm256_load_pd(w.cy + first), t = _mm256_load_pd(w.t + first);
  __m256d gx = _mm256_load_pd(w.gx + first), gy = _mm256_load_pd(w.gy + first);
  __m256d dx = _mm256_load_pd(w.dx + first), dy = _mm256_load_pd(w.dy + first);
  // The cells, by one gather (as fast as four loads, in fewer instructions, Dec 15 2026),
  // each lane's quadrant's byte of them; cell 0 for a lane without a ray.
  __m128i live = _mm_cmpgt_epi32(_mm_and_si128(_mm_set1_epi32(static_cast<int>(group)), _mm_setr_epi32(1, 2, 4, 8)),
                                 _mm_setzero_si128());
  // Their indices as the last move left them (not worked out again from cx and cy: the
  // next gather then waits on less).
  __m128i index = _mm_and_si128(_mm_load_si128(reinterpret_cast<const __m128i*>(w.cell + first)), live);
  __m128i cells = _mm_i32gather_epi32(reinterpret_cast<const int*>(field), index, 4);
  cells = _mm_srlv_epi32(cells, _mm_load_si128(reinterpret_cast<const __m128i*>(w.shift + first)));
  __m256d c = _mm256_cvtepi32_pd(_mm_and_si128(cells, _mm_set1_epi32(0xff)));
  __m256d wall = _mm256_cmp_pd(c, zero, _CMP_EQ_OQ), leap = _mm256_cmp_pd(c, one, _CMP_GT_OQ);
  // A leap: t += c - 1, and the cell there.
  __m256d t_leap = _mm256_add_pd(t, _mm256_sub_pd(c, one));
  __m256d cx_leap = _mm256_floor_pd(_mm256_add_pd(gx, _mm256_mul_pd(dx, t_leap)));
  __m256d cy_leap = _mm256_floor_pd(_mm256_add_pd(gy, _mm256_mul_pd(dy, t_leap)));
  // A step across the nearer boundary (a tie steps along y): ahead 1 where the ray goes
  // up an axis (or along none), else 0; the step 1 or -1 (advance()'s ahead and step).
  __m256d ahead_x = _mm256_and_pd(_mm256_cmp_pd(dx, zero, _CMP_GE_OQ), one);
  __m256d ahead_y = _mm256_and_pd(_mm256_cmp_pd(dy, zero, _CMP_GE_OQ), one);
  __m256d tx = _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(cx, ahead_x), gx), _mm256_load_pd(w.inv_dx + first));
  __m256d ty = _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(cy, ahead_y), gy), _mm256_load_pd(w.inv_dy + first));
  __m256d along_x = _mm256_cmp_pd(tx, ty, _CMP_LT_OQ);
  __m256d t_step = _mm256_blendv_pd(ty, tx, along_x);
  __m256d step_x = _mm256_sub_pd(_mm256_add_pd(ahead_x, ahead_x), one);
  __m256d step_y = _mm256_sub_pd(_mm256_add_pd(ahead_y, ahead_y), one);
  __m256d cx_step = _mm256_add_pd(cx, _mm256_and_pd(along_x, step_x));
  __m256d cy_step = _mm256_add_pd(cy, _mm256_andnot_pd(along_x, step_y));
  // The move, none in a wall: the lane ends where it stands.
  __m256d nt = _mm256_blendv_pd(_mm256_blendv_pd(t_step, t_leap, leap), t, wall);
  __m256d ncx = _mm256_blendv_pd(_mm256_blendv_pd(cx_step, cx_leap, leap), cx, wall);
  __m256d ncy = _mm256_blendv_pd(_mm256_blendv_pd(cy_step, cy_leap, leap), cy, wall);
  __m256d stepped = _mm256_blendv_pd(_mm256_andnot_pd(leap, all), _mm256_load_pd(w.stepped + first), wall);
  _mm256_store_pd(w.t + first, nt), _mm256_store_pd(w.cx + first, ncx), _mm256_store_pd(w.cy + first, ncy);
  _mm256_store_pd(w.stepped + first, stepped);
  _mm256_store_pd(w.crossed_x + first, _mm256_blendv_pd(along_x, _mm256_load_pd(w.crossed_x + first), wall));
  __m256d outside = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(ncx, zero, _CMP_LT_OQ), _mm256_cmp_pd(ncx, w_cells, _CMP_GE_OQ)),
                                 _mm256_or_pd(_mm256_cmp_pd(ncy, zero, _CMP_LT_OQ), _mm256_cmp_pd(ncy, h_cells, _CMP_GE_OQ)));
  __m256d over = _mm256_or_pd(_mm256_cmp_pd(nt, _mm256_load_pd(w.t_max + first), _CMP_GE_OQ), outside);
  // The cells of the next move, asked for now: by then the other groups have moved, and
  // they are in cache (a lane that ended may ask for one off the grid: a prefetch of
  // any address is harmless).
  __m128i next = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(ncy, w_cells), ncx));
  _mm_store_si128(reinterpret_cast<__m128i*>(w.cell + first), next);
  _mm_prefetch(reinterpret_cast<const char*>(field + _mm_cvtsi128_si32(next)), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(field + _mm_extract_epi32(next, 1)), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(field + _mm_extract_epi32(next, 2)), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(field + _mm_extract_epi32(next, 3)), _MM_HINT_T0);
  unsigned in_wall = static_cast<unsigned>(_mm256_movemask_pd(wall));
  walls |= in_wall << first;
  return (in_wall | static_cast<unsigned>(_mm256_movemask_pd(_mm256_andnot_pd(wall, over)))) << first;
}

// move_four() on the eight walks of lanes [first, first + 8) at once, in AVX-512's eight
// doubles: the same operations on the same operands in the same order (masks where
// move_four() blends), so the same bits.
__attribute__((target("avx2,avx512f,avx512vl"), always_inline)) inline unsigned move_eight(
    WideWalks& w, int first, const uint32_t* field, int width, int height, unsigned& walls) {
  // (The zero-masked forms of conversions and rounding, all lanes kept: GCC 12 warns of the
  // undefined vectors the plain forms pass.)
  constexpr __mmask8 kAll = 0xff;
  const __m512d one = _mm512_set1_pd(1), zero = _mm512_setzero_pd();
  const __m512d all = _mm512_castsi512_pd(_mm512_set1_epi64(-1));
  const __m512d w_cells = _mm512_set1_pd(width), h_cells = _mm512_set1_pd(height);
  const auto live = static_cast<__mmask8>(w.live >> first);
  __m512d cx = _mm512_load_pd(w.cx + first), cy = _mm512_load_pd(w.cy + first), t = _mm512_load_pd(w.t + first);
  __m512d gx = _mm512_load_pd(w.gx + first), gy = _mm512_load_pd(w.gy + first);
  __m512d dx = _mm512_load_pd(w.dx + first), dy = _mm512_load_pd(w.dy + first);
  // The cells by one gather, each lane's quadrant's byte of them; cell 0 for a lane without a ray.
  __m256i index = _mm256_maskz_mov_epi32(live, _mm256_load_si256(reinterpret_cast<const __m256i*>(w.cell + first)));
  __m256i cells = _mm256_i32gather_epi32(reinterpret_cast<const int*>(field), index, 4);
  cells = _mm256_srlv_epi32(cells, _mm256_load_si256(reinterpret_cast<const __m256i*>(w.shift + first)));
  __m512d c = _mm512_maskz_cvtepi32_pd(kAll, _mm256_and_si256(cells, _mm256_set1_epi32(0xff)));
  const __mmask8 wall = _mm512_cmp_pd_mask(c, zero, _CMP_EQ_OQ), leap = _mm512_cmp_pd_mask(c, one, _CMP_GT_OQ);
  // A leap: t += c - 1, and the cell there.
  __m512d t_leap = _mm512_add_pd(t, _mm512_sub_pd(c, one));
  __m512d cx_leap = _mm512_maskz_roundscale_pd(kAll, _mm512_add_pd(gx, _mm512_mul_pd(dx, t_leap)), _MM_FROUND_FLOOR);
  __m512d cy_leap = _mm512_maskz_roundscale_pd(kAll, _mm512_add_pd(gy, _mm512_mul_pd(dy, t_leap)), _MM_FROUND_FLOOR);
  // A step across the nearer boundary (a tie steps along y).
  __m512d ahead_x = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, zero, _CMP_GE_OQ), one);
  __m512d ahead_y = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, zero, _CMP_GE_OQ), one);
  __m512d tx = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(cx, ahead_x), gx), _mm512_load_pd(w.inv_dx + first));
  __m512d ty = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(cy, ahead_y), gy), _mm512_load_pd(w.inv_dy + first));
  const __mmask8 along_x = _mm512_cmp_pd_mask(tx, ty, _CMP_LT_OQ), along_y = static_cast<__mmask8>(~along_x);
  __m512d t_step = _mm512_mask_blend_pd(along_x, ty, tx);
  __m512d step_x = _mm512_sub_pd(_mm512_add_pd(ahead_x, ahead_x), one);
  __m512d step_y = _mm512_sub_pd(_mm512_add_pd(ahead_y, ahead_y), one);
  __m512d cx_step = _mm512_add_pd(cx, _mm512_maskz_mov_pd(along_x, step_x));
  __m512d cy_step = _mm512_add_pd(cy, _mm512_maskz_mov_pd(along_y, step_y));
  // The move, none in a wall: the lane ends where it stands.
  __m512d nt = _mm512_mask_blend_pd(wall, _mm512_mask_blend_pd(leap, t_step, t_leap), t);
  __m512d ncx = _mm512_mask_blend_pd(wall, _mm512_mask_blend_pd(leap, cx_step, cx_leap), cx);
  __m512d ncy = _mm512_mask_blend_pd(wall, _mm512_mask_blend_pd(leap, cy_step, cy_leap), cy);
  __m512d stepped = _mm512_mask_blend_pd(wall, _mm512_maskz_mov_pd(static_cast<__mmask8>(~leap), all),
                                         _mm512_load_pd(w.stepped + first));
  __m512d crossed_x =
      _mm512_mask_blend_pd(wall, _mm512_maskz_mov_pd(along_x, all), _mm512_load_pd(w.crossed_x + first));
  _mm512_store_pd(w.t + first, nt), _mm512_store_pd(w.cx + first, ncx), _mm512_store_pd(w.cy + first, ncy);
  _mm512_store_pd(w.stepped + first, stepped), _mm512_store_pd(w.crossed_x + first, crossed_x);
  const unsigned outside = _mm512_cmp_pd_mask(ncx, zero, _CMP_LT_OQ) | _mm512_cmp_pd_mask(ncx, w_cells, _CMP_GE_OQ) |
                           _mm512_cmp_pd_mask(ncy, zero, _CMP_LT_OQ) | _mm512_cmp_pd_mask(ncy, h_cells, _CMP_GE_OQ);
  const unsigned over = _mm512_cmp_pd_mask(nt, _mm512_load_pd(w.t_max + first), _CMP_GE_OQ) | outside;
  // The cells of the next move, asked for now (as move_four() does).
  _mm256_store_si256(reinterpret_cast<__m256i*>(w.cell + first),
                     _mm512_maskz_cvttpd_epi32(kAll, _mm512_add_pd(_mm512_mul_pd(ncy, w_cells), ncx)));
  for (int k = 0; k < 8; ++k) _mm_prefetch(reinterpret_cast<const char*>(field + w.cell[first + k]), _MM_HINT_T0);
  walls |= static_cast<unsigned>(wall) << first;
  return (static_cast<unsigned>(wall) | (over & ~static_cast<unsigned>(wall) & 0xffu)) << first;
}

}  // namespace

// Lane l of the walks takes the feed's next ray, or is left without one (its bit of
// `live` cleared; `rays_left` false once the feed has none). A ray from a point on the
// grid (nearly all) starts in its origin's cell, and the lane takes start()'s first leap
// as its first move (advance()'s, the same arithmetic): setting a lane up is then a few
// stores. Plain code, for either lanes.
template <class Walks, class Rays>
__attribute__((always_inline)) inline void RayCaster::fill_lane(Walks& w, Rays& feed, bool& rays_left, int l) const {
  if (!rays_left) {
    w.live &= ~(1u << l);
    return;
  }
  // From the grid: the origin's cell, nothing walked.
  if (GridRay ray; feed.next_from_grid(ray)) {
    const double dx = ray.dx, dy = ray.dy;
    w.live |= 1u << l;
    w.gx[l] = feed.from.gx, w.gy[l] = feed.from.gy, w.dx[l] = dx, w.dy[l] = dy;
    w.inv_dx[l] = dx != 0 ? 1 / dx : kInfinity, w.inv_dy[l] = dy != 0 ? 1 / dy : kInfinity;
    w.t[l] = 0, w.t_max[l] = ray.reach * inv_resolution_, w.cx[l] = feed.from.cx, w.cy[l] = feed.from.cy;
    w.stepped[l] = w.crossed_x[l] = 0, w.range[l] = ray.range, w.reach[l] = ray.reach, w.shift[l] = shift_of(dx, dy);
    w.cell[l] = static_cast<int32_t>(index(feed.from.cx, feed.from.cy));
    return;
  }
  Walk r;
  if (!feed.next_walk(r)) {
    w.live &= ~(1u << l);
    rays_left = false;
    return;
  }
  w.live |= 1u << l;
  w.gx[l] = r.gx, w.gy[l] = r.gy, w.dx[l] = r.dx, w.dy[l] = r.dy, w.inv_dx[l] = r.inv_dx, w.inv_dy[l] = r.inv_dy;
  w.t[l] = r.t, w.t_max[l] = r.t_max, w.cx[l] = r.cx, w.cy[l] = r.cy;
  w.stepped[l] = w.crossed_x[l] = 0, w.range[l] = r.range, w.reach[l] = r.reach, w.shift[l] = r.shift;
  w.cell[l] = static_cast<int32_t>(index(r.cx, r.cy));
}

// The lanes whose walks ended (`ended`; in a wall: `walls`) answered, and refilled from
// the feed. Plain code, for either lanes.
template <class Walks, class Rays>
__attribute__((always_inline)) inline void RayCaster::refill(Walks& w, Rays& feed, bool& rays_left, unsigned ended,
                                                             unsigned walls) const {
  for (unsigned done = ended & w.live; done != 0; done &= done - 1) {
    int l = std::countr_zero(done);
    double end = kInfinity;  // past its reach, or off the grid
    if (walls & (1u << l)) {  // the exact crossing into the wall, as advance() finds it
      end = w.t[l];
      if (w.stepped[l] != 0)
        end = w.crossed_x[l] != 0 ? (w.cx[l] + 1 - (w.dx[l] >= 0) - w.gx[l]) / w.dx[l]
                                  : (w.cy[l] + 1 - (w.dy[l] >= 0) - w.gy[l]) / w.dy[l];
    }
    finish(w.range[l], w.reach[l], end, w.t_max[l]);
    fill_lane(w, feed, rays_left, l);
  }
}

// The walks VectorWalks::kCount at a time, four lanes a move (move_four()): the groups'
// moves are independent, so the CPU overlaps one group's wait for its cells with the
// others' arithmetic. A lane whose walk ends is answered and refilled from the feed
// between moves, in plain code.
template <class Rays>
__attribute__((target("avx2"))) void RayCaster::cast_vector(Rays& feed) const {
  VectorWalks w;
  bool rays_left = true;  // the feed has not said it has none
  for (int l = 0; l < VectorWalks::kCount; ++l) fill_lane(w, feed, rays_left, l);
  while (w.live != 0) {
    unsigned walls = 0, ended = 0;
    for (int first = 0; first < VectorWalks::kCount; first += 4)
      if ((w.live >> first) & 15) ended |= move_four(w, first, field_.data(), width_, height_, walls);
    refill(w, feed, rays_left, ended, walls);
  }
}

// The same, eight lanes a move (move_eight()). (A function apart, not the same template
// of another width: a template's target holds for all its instances, and the AVX2 walk
// must not have AVX-512 instructions.)
template <class Rays>
__attribute__((target("avx2,avx512f,avx512vl"))) void RayCaster::cast_wide(Rays& feed) const {
  WideWalks w;
  bool rays_left = true;
  for (int l = 0; l < WideWalks::kCount; ++l) fill_lane(w, feed, rays_left, l);
  while (w.live != 0) {
    unsigned walls = 0, ended = 0;
    for (int first = 0; first < WideWalks::kCount; first += 8)
      if ((w.live >> first) & 255) ended |= move_eight(w, first, field_.data(), width_, height_, walls);
    refill(w, feed, rays_left, ended, walls);
  }
}
#else
template <class Rays>
void RayCaster::cast_vector(Rays& feed) const {
  cast_scalar(feed);
}
template <class Rays>
void RayCaster::cast_wide(Rays& feed) const {
  cast_scalar(feed);
}
#endif

// (After the walks: a template's target attribute holds only where it is defined before
// its first use.)
void RayCaster::cast(std::span<const RayQuery> rays, std::span<double> ranges) const {
  // A ray or three are not worth filling the vector's lanes for.
  cast(rays, ranges, rays.size() >= 4 ? best_lanes() : Lanes::Scalar);
}

// The walks of a feed's rays in the lanes asked for, or the best the CPU has below them.
template <class Rays>
void RayCaster::walk(Rays& feed, Lanes lanes) const {
  if (lanes == Lanes::Wide && wide_lanes_available()) cast_wide(feed);
  else if (lanes != Lanes::Scalar && vector_lanes_available()) cast_vector(feed);
  else cast_scalar(feed);
}

void RayCaster::cast(std::span<const RayQuery> rays, std::span<double> ranges, Lanes lanes) const {
  if (!grid_ || field_.empty()) {
    for (size_t i = 0; i < rays.size(); ++i) ranges[i] = rays[i].max_range;
    return;
  }
  Feed feed{*this, rays, ranges};
  walk(feed, lanes);
}

void RayCaster::cast(std::span<const RayFan> fans, Lanes lanes) const {
  if (!grid_ || field_.empty()) {
    for (const RayFan& f : fans)
      for (size_t k = 0; k < f.n; ++k) f.ranges[k] = f.reach[k];
    return;
  }
  FanFeed feed{*this, fans};
  size_t rays = 0;  // a ray or three are not worth filling the vector's lanes for
  for (const RayFan& f : fans) {
    rays += f.n;
    ask_for_origin(f.x, f.y);
  }
  walk(feed, rays >= 4 ? lanes : Lanes::Scalar);
}

}  // namespace spbd::world
