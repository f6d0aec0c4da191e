// A scan's beams against a footprint: the plain loop, and the same four beams at a time.
#include "world/fan.h"

#include <bit>

#if SPBD_VECTOR_LANES
#include <immintrin.h>
#endif

namespace spbd::world {

namespace {

// The footprint as the fan's point sees it: its faces, found once; and whether a beam
// has been found to hit it.
struct Faces {
  SegmentSeen seen[kFaces];
  size_t count = 0;
  bool found = false;
  bool hit = false;
  void find(const Fan& fan, const std::vector<Point2D>& shape, double orientation) {
    if (!found && shape.size() <= kFaces) count = polygon_faces({fan.x, fan.y}, shape, orientation, seen);
    found = true;
  }
};

// Beam b, as hit_footprint() tries it.
void try_beam(const Fan& fan, size_t b, Point2D centre, double radius, double nearest, const std::vector<Point2D>& shape,
              double orientation, int32_t robot, Faces& faces) {
  double& best = fan.best[b];
  if (nearest > best + 1e-9 || !ray_near_circle({fan.x, fan.y}, fan.dx[b], fan.dy[b], best, centre, radius)) return;
  faces.find(fan, shape, orientation);
  auto t = faces.count > 0 ? ray_hits_segments(faces.seen, faces.count, fan.dx[b], fan.dy[b])
                           : ray_hits_polygon({fan.x, fan.y}, fan.dx[b], fan.dy[b], shape);
  if (t && *t < best) best = *t, fan.robots[b] = robot, faces.hit = true;
}

#if SPBD_VECTOR_LANES
// Four beams from b: try_beam()'s tests and arithmetic in AVX2's four doubles, in the
// same order (no fused multiply-add: the target is AVX2 alone).
__attribute__((target("avx2"), always_inline)) inline void try_four_beams(const Fan& fan, size_t b, Point2D centre,
                                                                         double radius, double nearest,
                                                                         const std::vector<Point2D>& shape,
                                                                         double orientation, int32_t robot, Faces& faces) {
  const __m256d dx = _mm256_loadu_pd(fan.dx + b), dy = _mm256_loadu_pd(fan.dy + b);
  const __m256d best = _mm256_loadu_pd(fan.best + b);
  const __m256d r = _mm256_set1_pd(radius), minus_r = _mm256_set1_pd(-radius);
  const __m256d vx = _mm256_set1_pd(centre.x - fan.x), vy = _mm256_set1_pd(centre.y - fan.y);
  const __m256d no_sign = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffff));
  // !(nearest > best + 1e-9), and ray_near_circle().
  __m256d tried = _mm256_cmp_pd(_mm256_set1_pd(nearest), _mm256_add_pd(best, _mm256_set1_pd(1e-9)), _CMP_NGT_UQ);
  __m256d along = _mm256_add_pd(_mm256_mul_pd(vx, dx), _mm256_mul_pd(vy, dy));
  __m256d across = _mm256_sub_pd(_mm256_mul_pd(vx, dy), _mm256_mul_pd(vy, dx));
  tried = _mm256_and_pd(tried, _mm256_cmp_pd(along, minus_r, _CMP_GE_OQ));
  tried = _mm256_and_pd(tried, _mm256_cmp_pd(along, _mm256_add_pd(best, r), _CMP_LE_OQ));
  tried = _mm256_and_pd(tried, _mm256_cmp_pd(_mm256_and_pd(across, no_sign), r, _CMP_LE_OQ));
  unsigned lanes = static_cast<unsigned>(_mm256_movemask_pd(tried));
  if (lanes == 0) return;
  faces.find(fan, shape, orientation);
  if (faces.count == 0) {  // a shape of many vertices: beam by beam
    for (; lanes != 0; lanes &= lanes - 1) try_beam(fan, b + std::countr_zero(lanes), centre, radius, nearest, shape,
                                                    orientation, robot, faces);
    return;
  }
  // ray_hits_segments(): the nearest hit of the faces, the first of equal ones.
  __m256d t_best = _mm256_setzero_pd(), found = _mm256_setzero_pd();
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1), tiny = _mm256_set1_pd(1e-15);
  for (size_t f = 0; f < faces.count; ++f) {
    const SegmentSeen& s = faces.seen[f];
    __m256d den = _mm256_sub_pd(_mm256_mul_pd(dx, _mm256_set1_pd(s.ey)), _mm256_mul_pd(dy, _mm256_set1_pd(s.ex)));
    __m256d size = _mm256_and_pd(den, no_sign);
    __m256d sign = _mm256_blendv_pd(one, _mm256_set1_pd(-1.0), _mm256_cmp_pd(den, zero, _CMP_LT_OQ));
    __m256d u_num = _mm256_sub_pd(_mm256_mul_pd(_mm256_set1_pd(s.ax), dy), _mm256_mul_pd(_mm256_set1_pd(s.ay), dx));
    __m256d t_signed = _mm256_mul_pd(_mm256_set1_pd(s.t_num), sign), u_signed = _mm256_mul_pd(u_num, sign);
    __m256d hit = _mm256_cmp_pd(size, tiny, _CMP_NLT_UQ);
    hit = _mm256_and_pd(hit, _mm256_cmp_pd(t_signed, zero, _CMP_NLT_UQ));
    hit = _mm256_and_pd(hit, _mm256_cmp_pd(u_signed, zero, _CMP_NLT_UQ));
    hit = _mm256_and_pd(hit, _mm256_cmp_pd(u_signed, size, _CMP_NGT_UQ));
    __m256d t = _mm256_div_pd(_mm256_set1_pd(s.t_num), den);
    __m256d nearer = _mm256_and_pd(hit, _mm256_or_pd(_mm256_andnot_pd(found, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))),
                                                     _mm256_cmp_pd(t, t_best, _CMP_LT_OQ)));
    t_best = _mm256_blendv_pd(t_best, t, nearer);
    found = _mm256_or_pd(found, hit);
  }
  __m256d taken = _mm256_and_pd(_mm256_and_pd(tried, found), _mm256_cmp_pd(t_best, best, _CMP_LT_OQ));
  unsigned took = static_cast<unsigned>(_mm256_movemask_pd(taken));
  if (took == 0) return;
  faces.hit = true;
  _mm256_storeu_pd(fan.best + b, _mm256_blendv_pd(best, t_best, taken));
  for (; took != 0; took &= took - 1) fan.robots[b + std::countr_zero(took)] = robot;
}

// try_four_beams() on beams [b, b + 4), [b + 4, b + 8) ... while four are left of [b, to];
// returns the first beam left. (One call for them all: a call for each four cost a
// fifth of their instructions, Dec 15 2026.)
__attribute__((target("avx2"))) size_t try_beams_by_four(const Fan& fan, size_t b, size_t to, Point2D centre,
                                                         double radius, double nearest, const std::vector<Point2D>& shape,
                                                         double orientation, int32_t robot, Faces& faces) {
  for (; b + 3 <= to; b += 4) try_four_beams(fan, b, centre, radius, nearest, shape, orientation, robot, faces);
  return b;
}
#endif

}  // namespace

bool hit_footprint(const Fan& fan, size_t from, size_t to, Point2D centre, double radius, double nearest,
                   const std::vector<Point2D>& shape, double orientation, int32_t robot, Lanes lanes) {
  Faces faces;
  size_t b = from;
#if SPBD_VECTOR_LANES
  if (lanes != Lanes::Scalar && vector_lanes_available())  // Wide as Vector: four beams at a time
    b = try_beams_by_four(fan, b, to, centre, radius, nearest, shape, orientation, robot, faces);
#else
  (void)lanes;
#endif
  for (; b <= to; ++b) try_beam(fan, b, centre, radius, nearest, shape, orientation, robot, faces);
  return faces.hit;
}

}  // namespace spbd::world
