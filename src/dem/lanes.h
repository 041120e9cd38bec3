// Two-lane doubles for the portable build's pair loop; four-lane doubles
// for the x86-64-v3 build's second kick.
//
// The portable x86-64 build has SSE2 and nothing wider, and the compiler
// will not vectorise the pair loop there by itself (its operands are
// gathered through index arrays, which SSE2 cannot do in one instruction).
// The pair loop is therefore written once, as templates over the value
// type, and run either on `double` (one pair) or on `Lane2` (two pairs,
// loaded lane by lane). Every operation here is the IEEE operation of the
// scalar code applied to each lane (addpd, mulpd, divpd, sqrtpd are
// correctly rounded like their scalar forms; fabs, copysign and select are
// bit operations), so a pair gives the same bits in either form.
//
// Lane4 (AVX) is for loops the compiler vectorises well by itself but that
// gain from a branch it cannot write: the second kick skips the square root
// and division of the bottom friction when all four disks of a group stay
// stuck (kick_loop in simulation.cpp).
#pragma once

#include <cmath>
#include <cstdint>

#include "dem/select.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace granudrag::dem {

using Lane2 = double __attribute__((vector_size(16)));
using Mask2 = std::int64_t __attribute__((vector_size(16)));  // lanes all ones or zero

[[gnu::always_inline]] inline Lane2 select(Mask2 c, Lane2 a, Lane2 b) {
  return reinterpret_cast<Lane2>((reinterpret_cast<Mask2>(a) & c) |
                                 (reinterpret_cast<Mask2>(b) & ~c));
}

[[gnu::always_inline]] inline double lane_sqrt(double v) {
  return std::sqrt(v);
}
[[gnu::always_inline]] inline Lane2 lane_sqrt(Lane2 v) {
#if defined(__SSE2__)
  return reinterpret_cast<Lane2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(v)));
#else
  return Lane2{std::sqrt(v[0]), std::sqrt(v[1])};
#endif
}

[[gnu::always_inline]] inline double lane_fabs(double v) {
  return std::fabs(v);
}
[[gnu::always_inline]] inline Lane2 lane_fabs(Lane2 v) {
  const Mask2 magnitude = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return reinterpret_cast<Lane2>(reinterpret_cast<Mask2>(v) & magnitude);
}

// The magnitude of `mag` with the sign of `sgn`.
[[gnu::always_inline]] inline double lane_copysign(double mag, double sgn) {
  return std::copysign(mag, sgn);
}
[[gnu::always_inline]] inline Lane2 lane_copysign(Lane2 mag, Lane2 sgn) {
  const Mask2 sign = {static_cast<std::int64_t>(0x8000000000000000ULL),
                      static_cast<std::int64_t>(0x8000000000000000ULL)};
  return reinterpret_cast<Lane2>((reinterpret_cast<Mask2>(mag) & ~sign) |
                                 (reinterpret_cast<Mask2>(sgn) & sign));
}

// max(v, m) in each lane, and m where v is NaN, so that a running maximum
// never becomes NaN (maxpd's rule); for numbers >= +0 (not -0, which
// maxpd does not order against +0) this is the larger bit pattern, the
// maximum the scalar code takes on the bits.
[[gnu::always_inline]] inline Lane2 lane_max_of_numbers(Lane2 v, Lane2 m) {
#if defined(__SSE2__)
  return reinterpret_cast<Lane2>(
      _mm_max_pd(reinterpret_cast<__m128d>(v), reinterpret_cast<__m128d>(m)));
#else
  return select(v > m, v, m);
#endif
}

// The lanes whose value is infinite or NaN (v - v is +0 for every finite v
// and NaN otherwise): the scalar code's test on the exponent bits.
[[gnu::always_inline]] inline Mask2 lane_not_finite(Lane2 v) {
  return (v - v) != 0.0;
}

// True when any lane of the mask is set.
[[gnu::always_inline]] inline bool any_lane(bool c) {
  return c;
}
[[gnu::always_inline]] inline bool any_lane(Mask2 c) {
  return (c[0] | c[1]) != 0;
}

// True when every lane of the mask is set.
[[gnu::always_inline]] inline bool all_lanes(bool c) {
  return c;
}
[[gnu::always_inline]] inline bool all_lanes(Mask2 c) {
  return (c[0] & c[1]) != 0;
}

#if defined(__AVX__)
// Four lanes, the same operations on 256-bit vectors (AVX builds only).
using Lane4 = double __attribute__((vector_size(32)));
using Mask4 = std::int64_t __attribute__((vector_size(32)));

[[gnu::always_inline]] inline Lane4 select(Mask4 c, Lane4 a, Lane4 b) {
  return reinterpret_cast<Lane4>((reinterpret_cast<Mask4>(a) & c) |
                                 (reinterpret_cast<Mask4>(b) & ~c));
}
[[gnu::always_inline]] inline Lane4 lane_sqrt(Lane4 v) {
  return reinterpret_cast<Lane4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v)));
}
[[gnu::always_inline]] inline Mask4 lane_not_finite(Lane4 v) {
  return (v - v) != 0.0;
}
[[gnu::always_inline]] inline bool any_lane(Mask4 c) {
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(c)) != 0;
}

[[gnu::always_inline]] inline bool all_lanes(Mask4 c) {
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(c)) == 0xf;
}
#endif  // __AVX__

}  // namespace granudrag::dem
