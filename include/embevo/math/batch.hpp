// Batch forms of embevo::math's exp and atan2 for loops over many arguments (the camera's targets, a softmax's
// exponents, an RBF grid's Gaussians). Each element is exactly the scalar function's result, bit for bit: the loops
// call the same inline code, which is branch-free for exp, so that the compiler may vectorize them (SIMD lanes
// perform the same IEEE-754 operations as scalar code). Nothing allocates.
#pragma once

#include <embevo/math/elementary.hpp>

#include <cassert>
#include <cstddef>
#include <span>

namespace embevo::math {

// out[i] = exp(x[i]) for every i; out.size() == x.size(). out may be x itself.
inline void exp(std::span<const double> x, std::span<double> out) noexcept {
  assert(out.size() == x.size() && "math::exp: out and x differ in length");
  const std::size_t n = x.size();
  const double* in = x.data();
  double* result = out.data();
  for (std::size_t i = 0; i < n; ++i) result[i] = exp(in[i]);
}

// out[i] = atan2(y[i], x[i]) for every i; all three of one length. out may be y or x.
inline void atan2(std::span<const double> y, std::span<const double> x, std::span<double> out) noexcept {
  assert(y.size() == x.size() && out.size() == x.size() && "math::atan2: spans differ in length");
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = atan2(y[i], x[i]);
}

}  // namespace embevo::math
