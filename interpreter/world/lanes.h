// Whether the CPU has the vector instructions that the ray caster's walk uses four (AVX2)
// or eight (AVX-512) lanes at a time, and the beams' footprint tests four (AVX2), and a
// choice of lanes for tests.
#pragma once

namespace spbd::world {

#if defined(__x86_64__) && defined(__GNUC__)
#define SPBD_VECTOR_LANES 1
#else
#define SPBD_VECTOR_LANES 0
#endif

// Scalar: one value at a time (any CPU); Vector: four at a time by AVX2, where the CPU
// has it (elsewhere the scalar way); Wide: eight at a time by AVX-512 in the ray caster's
// walk, where the CPU has it (elsewhere, and in the footprint tests, as Vector). All give
// the same results, bit for bit: the same operations on the same operands, in the same
// order, without fused multiply-adds.
enum class Lanes { Scalar, Vector, Wide };

inline bool vector_lanes_available() {
#if SPBD_VECTOR_LANES
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
#else
  return false;
#endif
}

// AVX-512's foundation and its instructions on 256-bit vectors (libgcc's check includes
// the operating system's support of the wider registers).
inline bool wide_lanes_available() {
#if SPBD_VECTOR_LANES
  static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return avx512;
#else
  return false;
#endif
}

inline Lanes best_lanes() {
  return wide_lanes_available() ? Lanes::Wide : vector_lanes_available() ? Lanes::Vector : Lanes::Scalar;
}

}  // namespace spbd::world
