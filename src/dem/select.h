// select(c, a, b) = c ? a : b, computed on the bit patterns.
//
// The value is the one the conditional operator gives, but the code is mask
// arithmetic, never a branch, and both operands are evaluated. The pair loop
// uses it where the outcome (touching or not, sliding or not, wrapped across
// the periodic boundary or not) changes from pair to pair in a pattern no
// branch predictor learns, and so that the loop has no control flow and a
// vectorising build (x86-64-v3) can run four pairs per instruction. The
// compiler will not turn a floating-point `?:` into a mask by itself when an
// arm does arithmetic, since under IEEE trapping rules it may not speculate it.
#pragma once

#include <bit>
#include <cstdint>

namespace granudrag::dem {

[[gnu::always_inline]] inline double select(bool c, double a, double b) {
  const std::uint64_t mask = -static_cast<std::uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) |
                               (std::bit_cast<std::uint64_t>(b) & ~mask));
}

}  // namespace granudrag::dem
