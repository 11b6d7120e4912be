// The library's own distributions. std::uniform_real_distribution and std::normal_distribution produce
// different streams on different standard libraries; these are fixed algorithms, so a seed gives the same
// draws everywhere. Each takes the engine by reference: no state is hidden here.
#pragma once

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
// a draw depends only on the engine's state.
template <RandomEngine64 G>
double standard_normal(G& rng) noexcept {
  double u = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform01(rng) - 1.0;
    const double v = 2.0 * uniform01(rng) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  return u * std::sqrt(-2.0 * std::log(s) / s);
}

// Normal with the given mean and standard deviation.
template <RandomEngine64 G>
double normal(G& rng, double mean, double stddev) noexcept {
  return mean + stddev * standard_normal(rng);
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
