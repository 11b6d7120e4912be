// The two sources of elementary functions that the library's components can be built on, as types with static
// members, so that a component takes one as a template argument and pays no call through a pointer:
//   LibmMath      the C library's (std::exp, ...): fast and accurate, but its last bits differ between C libraries
//                 and platforms (glibc versions, macOS, Windows);
//   PortableMath  embevo::math (elementary.hpp): the same bits on every IEEE-754 platform and compiler.
// DefaultMath is the one the library's components use unless told otherwise: LibmMath, or PortableMath when
// EMBEVO_PORTABLE_MATH is defined (the CMake option of the same name defines it for every user of the target, so
// that all translation units agree). With it, a seed gives the same bits on every IEEE-754 platform and compiler
// (docs/math.md, "A portable build").
#pragma once

#include <embevo/math/elementary.hpp>

#include <cmath>
#include <concepts>

namespace embevo {

struct LibmMath {
  static constexpr bool portable = false;
  [[nodiscard]] static double exp(double x) noexcept { return std::exp(x); }
  [[nodiscard]] static double log(double x) noexcept { return std::log(x); }
  [[nodiscard]] static double sin(double x) noexcept { return std::sin(x); }
  [[nodiscard]] static double cos(double x) noexcept { return std::cos(x); }
  [[nodiscard]] static double atan2(double y, double x) noexcept { return std::atan2(y, x); }
  // Both of one argument; GCC makes the pair one sincos call, with the bits of std::sin and std::cos.
  [[nodiscard]] static math::SinCos sincos(double x) noexcept { return {std::sin(x), std::cos(x)}; }
  // x^y for x > 0.
  [[nodiscard]] static double pow(double x, double y) noexcept { return std::pow(x, y); }
};

struct PortableMath {
  static constexpr bool portable = true;
  [[nodiscard]] static double exp(double x) noexcept { return math::exp(x); }
  [[nodiscard]] static double log(double x) noexcept { return math::log(x); }
  [[nodiscard]] static double sin(double x) noexcept { return math::sin(x); }
  [[nodiscard]] static double cos(double x) noexcept { return math::cos(x); }
  [[nodiscard]] static double atan2(double y, double x) noexcept { return math::atan2(y, x); }
  [[nodiscard]] static math::SinCos sincos(double x) noexcept { return math::sincos(x); }
  // x^y for x > 0, as exp(y log x): log's rounding error is multiplied by |y log x|, so this is within about
  // 1 + |y log x| ulp, enough where |y log x| is small (the camera's fall-off: at most |log(0.2 / 1.2)| = 1.8
  // with the paper's ranges).
  [[nodiscard]] static double pow(double x, double y) noexcept { return math::exp(y * math::log(x)); }
};

// A type that provides the elementary functions the components call.
template <class M>
concept MathBackend = requires(double x) {
  { M::exp(x) } -> std::same_as<double>;
  { M::log(x) } -> std::same_as<double>;
  { M::atan2(x, x) } -> std::same_as<double>;
};

#ifdef EMBEVO_PORTABLE_MATH
using DefaultMath = PortableMath;
#else
using DefaultMath = LibmMath;
#endif

}  // namespace embevo
