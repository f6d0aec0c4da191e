// Whether the CPU has the vector instructions (AVX2) that the ray caster's walk and the
// beams' footprint tests use four lanes at a time, and a choice of lanes for tests.
#pragma once

namespace spbd::world {

#if defined(__x86_64__) && defined(__GNUC__)
#define SPBD_VECTOR_LANES 1
#else
#define SPBD_VECTOR_LANES 0
#endif

// Scalar: one value at a time (any CPU); Vector: four at a time by AVX2, where the CPU
// has it (elsewhere the scalar way). Both give the same results, bit for bit: the same
// operations on the same operands, in the same order, without fused multiply-adds.
enum class Lanes { Scalar, Vector };

inline bool vector_lanes_available() {
#if SPBD_VECTOR_LANES
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
#else
  return false;
#endif
}

inline Lanes best_lanes() { return vector_lanes_available() ? Lanes::Vector : Lanes::Scalar; }

}  // namespace spbd::world
