// The library's own distributions. std::uniform_real_distribution and std::normal_distribution produce
// different streams on different standard libraries; these are fixed algorithms, so a seed gives the same
// draws everywhere. Each takes the engine by reference: no state is hidden here.
#pragma once

#include <embevo/math/backend.hpp>
#include <embevo/math/elementary.hpp>

#include <array>
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <iterator>
#include <utility>

namespace embevo {

// A generator of uniformly distributed 64-bit words, such as embevo::Xoshiro256StarStar.
template <class G>
concept RandomEngine64 = requires(G& g) {
  { g() } -> std::same_as<std::uint64_t>;
};

// Uniform on [0, 1): the top 53 bits of one draw, so every representable multiple of 2^-53 is equally likely.
template <RandomEngine64 G>
double uniform01(G& rng) noexcept {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform on [lo, hi).
template <RandomEngine64 G>
double uniform_real(G& rng, double lo, double hi) noexcept {
  return lo + (hi - lo) * uniform01(rng);
}

// Uniform integer on [0, n), n > 0, without bias (Lemire 2019, "Fast random integer generation in an
// interval", multiply-and-reject).
template <RandomEngine64 G>
std::uint64_t uniform_below(G& rng, std::uint64_t n) noexcept {
  assert(n > 0);
  __extension__ using Wide = unsigned __int128;
  Wide product = static_cast<Wide>(rng()) * n;
  auto low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<Wide>(rng()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

// Uniform integer on the closed interval [lo, hi].
template <RandomEngine64 G>
int uniform_int(G& rng, int lo, int hi) noexcept {
  assert(lo <= hi);
  const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  return static_cast<int>(lo + static_cast<std::int64_t>(uniform_below(rng, span)));
}

// Standard normal by Marsaglia's polar method. Stateless: the second variate of each pair is discarded, so
// a draw depends only on the engine's state. Its log is DefaultMath's (portable with EMBEVO_PORTABLE_MATH).
template <RandomEngine64 G>
double standard_normal(G& rng) noexcept {
  double u = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform01(rng) - 1.0;
    const double v = 2.0 * uniform01(rng) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  return u * std::sqrt(-2.0 * DefaultMath::log(s) / s);
}

// Normal with the given mean and standard deviation (Marsaglia's polar method).
template <RandomEngine64 G>
double normal(G& rng, double mean, double stddev) noexcept {
  return mean + stddev * standard_normal(rng);
}

namespace detail {

// The ziggurat of Marsaglia & Tsang (2000), "The ziggurat method for generating random variables", for the
// standard normal density's unnormalized f(x) = exp(-x^2/2), with 256 layers of equal area v: layer 0 is the
// rectangle [0, r] x [0, f(r)] plus the tail x > r; layer i = 1 .. 255 the box [0, x_i] x [f(x_i), f(x_{i+1})],
// with x_1 = r, x_{i+1} = f^-1(v / x_i + f(x_i)) and x_256 = 0 (the top box ends at f = 1). r is the root that
// closes the recursion (found by bisection in scripts/math_tables.py; tests/random/distributions.cpp checks
// that every layer has area v and that the recursion ends at 0). The tables are computed at compile time with
// embevo::math's exp and log and a constexpr square root, so they are the same bits on every compiler.
struct Ziggurat {
  static constexpr int layers = 256;
  static constexpr double r = 0x1.d3bb48209ad34p+1;  // 3.6541528853610092 (Marsaglia & Tsang: 3.6541528853610088)
  static constexpr double v = 0x1.43016a5a4372ap-8;  // r f(r) + integral_r^inf f = 0.0049286732339746...
  // x[i]: the right edge of layer i (x[0] = v / f(r), layer 0's width as a rectangle of area v); x[256] = 0.
  std::array<double, layers + 1> x{};
  // f[i] = f(x[i]) for i >= 1 (f[256] = 1); f[0] = 0 (layer 0's box reaches down to the axis).
  std::array<double, layers + 1> f{};
};

constexpr Ziggurat make_ziggurat() noexcept {
  Ziggurat z;
  const double f_r = math::exp(-0.5 * Ziggurat::r * Ziggurat::r);
  z.x[0] = Ziggurat::v / f_r;
  z.f[0] = 0.0;
  z.x[1] = Ziggurat::r;
  z.f[1] = f_r;
  for (int i = 1; i < Ziggurat::layers - 1; ++i) {
    const double y = Ziggurat::v / z.x[static_cast<std::size_t>(i)] + z.f[static_cast<std::size_t>(i)];
    z.x[static_cast<std::size_t>(i + 1)] = math::sqrt_constexpr(-2.0 * math::log(y));
    z.f[static_cast<std::size_t>(i + 1)] = y;
  }
  z.x[Ziggurat::layers] = 0.0;
  z.f[Ziggurat::layers] = 1.0;
  return z;
}

inline constexpr Ziggurat kZiggurat = make_ziggurat();

}  // namespace detail

// Standard normal by the ziggurat method (Marsaglia & Tsang 2000, 256 layers; detail::Ziggurat): exact (no
// approximation of the density), with no logarithm per draw. One 64-bit word picks the layer (its low 8 bits), the
// sign (bit 8) and a 53-bit uniform U (bits 11-63); x = U x_i is returned at once when x < x_{i+1}, about 98.8 % of
// the draws. Otherwise, in a layer's wedge, one more uniform decides by f(x) = exp(-x^2/2) (embevo::math::exp)
// whether x is kept, else the draw starts again; in layer 0 beyond r, Marsaglia's tail method (1964) draws
// r + t, t = -ln(U1)/r, accepted when -2 ln(U2) > t^2 (embevo::math::log). Every function it uses is
// embevo::math's, so a seed gives the same normals on every platform. The stream differs from standard_normal's
// (a different algorithm), which stays as it was.
namespace detail {

#if defined(_MSC_VER) && !defined(__clang__)
#define EMBEVO_NOINLINE __declspec(noinline)
#else
#define EMBEVO_NOINLINE __attribute__((noinline))
#endif

// The ziggurat's rare cases, out of line so that the common one inlines into the caller: the tail beyond r
// (layer 0) or the wedge test of layer i for x = U x_i, then, on rejection, new draws until one is accepted.
template <RandomEngine64 G>
EMBEVO_NOINLINE double ziggurat_rest(G& rng, std::size_t i, double x, bool negative) noexcept {
  const Ziggurat& z = kZiggurat;
  for (;;) {
    if (i == 0) {
      // The tail x > r. 1 - uniform01 is in (0, 1], so the logarithms are finite.
      double t = 0.0;
      double y = 0.0;
      do {
        t = -math::log(1.0 - uniform01(rng)) / Ziggurat::r;
        y = -math::log(1.0 - uniform01(rng));
      } while (!(y + y > t * t));
      const double tail = Ziggurat::r + t;
      return negative ? -tail : tail;
    }
    // The wedge between f(x_i) and f(x_{i+1}): keep x when a uniform height under the box falls under f(x).
    const double height = z.f[i] + uniform01(rng) * (z.f[i + 1] - z.f[i]);
    if (height < math::exp(-0.5 * x * x)) return negative ? -x : x;
    // Rejected: a new draw, as in standard_normal_ziggurat.
    const std::uint64_t bits = rng();
    i = static_cast<std::size_t>(bits & 0xFF);
    negative = ((bits >> 8) & 1) != 0;
    x = static_cast<double>(bits >> 11) * 0x1.0p-53 * z.x[i];
    if (x < z.x[i + 1]) return negative ? -x : x;
  }
}

}  // namespace detail

template <RandomEngine64 G>
double standard_normal_ziggurat(G& rng) noexcept {
  const detail::Ziggurat& z = detail::kZiggurat;
  const std::uint64_t bits = rng();
  const auto i = static_cast<std::size_t>(bits & 0xFF);
  const bool negative = ((bits >> 8) & 1) != 0;
  const double x = static_cast<double>(bits >> 11) * 0x1.0p-53 * z.x[i];
  if (x < z.x[i + 1]) return negative ? -x : x;  // inside the rectangle that lies under the curve
  return detail::ziggurat_rest(rng, i, x, negative);
}

// Normal with the given mean and standard deviation, by the ziggurat method (standard_normal_ziggurat).
template <RandomEngine64 G>
double normal_ziggurat(G& rng, double mean, double stddev) noexcept {
  return mean + stddev * standard_normal_ziggurat(rng);
}

// True with probability p (p <= 0 never, p >= 1 always).
template <RandomEngine64 G>
bool bernoulli(G& rng, double p) noexcept {
  return uniform01(rng) < p;
}

// Fisher-Yates shuffle of [first, last) with the library's own integer draw.
template <std::random_access_iterator It, RandomEngine64 G>
void shuffle(It first, It last, G& rng) noexcept {
  const auto n = static_cast<std::uint64_t>(last - first);
  for (std::uint64_t i = n; i > 1; --i) {
    const std::uint64_t j = uniform_below(rng, i);
    using std::swap;
    swap(first[static_cast<std::ptrdiff_t>(i - 1)], first[static_cast<std::ptrdiff_t>(j)]);
  }
}

}  // namespace embevo
