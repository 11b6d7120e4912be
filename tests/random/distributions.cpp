#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

using embevo::Rng;

TEST_CASE("uniform01 is the top 53 bits of one draw") {
  auto rng = Rng::from_state({1, 2, 3, 4});
  // First raw output 11520 >> 11 = 5, so the first value is 5 * 2^-53.
  CHECK(embevo::uniform01(rng) == 5.0 * 0x1.0p-53);
  CHECK(embevo::uniform01(rng) == 0.0);  // second raw output is 0
}

TEST_CASE("uniform01 stays in [0, 1) with mean 1/2 and variance 1/12") {
  Rng rng(2024);
  const int n = 200000;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = embevo::uniform01(rng);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  // Standard error of the mean is sqrt(1/12/n) = 6.5e-4; allow 4 of them.
  CHECK(mean == Approx(0.5).margin(0.0026));
  CHECK(var == Approx(1.0 / 12.0).margin(0.002));
}

TEST_CASE("uniform_int covers [lo, hi] uniformly (chi-square, fixed seed)") {
  Rng rng(11);
  std::array<int, 7> counts{};
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const int k = embevo::uniform_int(rng, -3, 3);
    REQUIRE(k >= -3);
    REQUIRE(k <= 3);
    ++counts[static_cast<std::size_t>(k + 3)];
  }
  double chi2 = 0.0;
  for (const int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  // 6 degrees of freedom: P(chi2 > 22.46) = 0.001.
  CHECK(chi2 < 22.46);
}

TEST_CASE("uniform_below(1) is always 0 and uniform_int(k, k) is k") {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    REQUIRE(embevo::uniform_below(rng, 1) == 0);
    REQUIRE(embevo::uniform_int(rng, 5, 5) == 5);
  }
}

TEST_CASE("normal draws have the requested mean, variance and tails") {
  Rng rng(77);
  const int n = 200000;
  double sum = 0.0;
  double sum_sq = 0.0;
  int beyond_two_sigma = 0;
  for (int i = 0; i < n; ++i) {
    const double x = embevo::normal(rng, 3.0, 2.0);
    sum += x;
    sum_sq += x * x;
    beyond_two_sigma += std::abs(x - 3.0) > 4.0 ? 1 : 0;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  // SE(mean) = 2 / sqrt(n) = 0.0045; SE(var) ~ 4 * sqrt(2 / n) = 0.0126. Allow ~4 SE.
  CHECK(mean == Approx(3.0).margin(0.018));
  CHECK(var == Approx(4.0).margin(0.05));
  // P(|Z| > 2) = 0.0455; SE of the fraction = 4.7e-4.
  CHECK(static_cast<double>(beyond_two_sigma) / n == Approx(0.0455).margin(0.002));
}

TEST_CASE("bernoulli frequency matches p, and the extremes are exact") {
  Rng rng(5);
  int hits = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) hits += embevo::bernoulli(rng, 0.3) ? 1 : 0;
  // SE = sqrt(0.21 / n) = 0.00145.
  CHECK(static_cast<double>(hits) / n == Approx(0.3).margin(0.006));
  for (int i = 0; i < 1000; ++i) {
    REQUIRE_FALSE(embevo::bernoulli(rng, 0.0));
    REQUIRE(embevo::bernoulli(rng, 1.0));
  }
}

TEST_CASE("shuffle permutes, and every position sees every element equally often") {
  Rng rng(8);
  std::array<std::array<int, 4>, 4> position_counts{};
  const int n = 40000;
  for (int trial = 0; trial < n; ++trial) {
    std::array<int, 4> v{0, 1, 2, 3};
    embevo::shuffle(v.begin(), v.end(), rng);
    std::array<int, 4> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    REQUIRE(sorted == std::array<int, 4>{0, 1, 2, 3});
    for (std::size_t p = 0; p < 4; ++p) ++position_counts[p][static_cast<std::size_t>(v[p])];
  }
  for (const auto& row : position_counts) {
    for (const int c : row) CHECK(c == Approx(n / 4.0).margin(4 * std::sqrt(n * 0.25 * 0.75)));
  }
}

TEST_CASE("the same seed gives bit-identical draws of every distribution") {
  Rng a(31337);
  Rng b(31337);
  for (int i = 0; i < 1000; ++i) {
    REQUIRE(embevo::normal(a, 0.0, 1.0) == embevo::normal(b, 0.0, 1.0));
    REQUIRE(embevo::uniform_int(a, 0, 9) == embevo::uniform_int(b, 0, 9));
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The ziggurat normal (standard_normal_ziggurat). Φ(x) = erfc(-x / sqrt 2) / 2 from the C library is the reference
// (its error, ~1e-16, is far below every tolerance here).

namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

std::vector<double> ziggurat_sample(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = embevo::standard_normal_ziggurat(rng);
  return v;
}

}  // namespace

TEST_CASE("ziggurat tables: 256 layers of equal area v, a recursion that closes at the top") {
  const auto& z = embevo::detail::kZiggurat;
  const long double v = embevo::detail::Ziggurat::v;
  const auto f = [](long double x) { return std::exp(-0.5L * x * x); };
  // Layer 0: the rectangle r f(r) plus the tail, sqrt(pi/2) erfc(r / sqrt 2), is v (the definition of v).
  const long double r = embevo::detail::Ziggurat::r;
  const long double base = r * f(r) + std::sqrt(std::numbers::pi_v<long double> / 2) * std::erfc(r / std::sqrt(2.0L));
  CHECK(static_cast<double>(base / v) == Approx(1.0).epsilon(1e-14));
  CHECK(z.x[0] * z.f[1] == Approx(embevo::detail::Ziggurat::v).epsilon(1e-15));  // x_0 is v / f(r)
  // Layers 1 .. 255: x_i (f(x_{i+1}) - f(x_i)) = v, the top one with f(x_256) = f(0) = 1.
  for (int i = 1; i < 256; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const long double area = z.x[k] * (f(z.x[k + 1]) - f(z.x[k]));
    INFO("layer " << i);
    REQUIRE(static_cast<double>(area / v) == Approx(1.0).epsilon(1e-12));
    REQUIRE(z.x[k + 1] < z.x[k]);
    REQUIRE(z.f[k] == Approx(static_cast<double>(f(z.x[k]))).epsilon(1e-13));
  }
  CHECK(z.x[256] == 0.0);
  CHECK(z.f[256] == 1.0);
  // Literature values (Marsaglia & Tsang 2000): r = 3.6541528853610088, v = 0.00492867323399.
  CHECK(embevo::detail::Ziggurat::r == Approx(3.6541528853610088).epsilon(1e-15));
  CHECK(embevo::detail::Ziggurat::v == Approx(0.00492867323399).epsilon(1e-11));
  static_assert(embevo::detail::kZiggurat.x[1] == embevo::detail::Ziggurat::r);  // computed at compile time
}

TEST_CASE("ziggurat normal: moments of N(0, 1) (fixed seed, 4 M draws)") {
  const int n = 4000000;
  const auto v = ziggurat_sample(2025, n);
  double m1 = 0.0;
  double m2 = 0.0;
  double m3 = 0.0;
  double m4 = 0.0;
  for (const double x : v) {
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
  }
  m1 /= n;
  m2 /= n;
  m3 /= n;
  m4 /= n;
  // Standard errors: mean 1/sqrt(n) = 5e-4, E x^2: sqrt(2/n) = 7.1e-4, E x^3: sqrt(15/n) = 1.9e-3,
  // E x^4: sqrt(96/n) = 4.9e-3. Allow 4 of them.
  CHECK(m1 == Approx(0.0).margin(0.002));
  CHECK(m2 == Approx(1.0).margin(0.0029));
  CHECK(m3 == Approx(0.0).margin(0.0078));
  CHECK(m4 == Approx(3.0).margin(0.02));
  // normal_ziggurat scales and shifts.
  Rng a(9);
  Rng b(9);
  for (int i = 0; i < 1000; ++i) {
    REQUIRE(embevo::normal_ziggurat(a, 3.0, 2.0) == 3.0 + 2.0 * embevo::standard_normal_ziggurat(b));
  }
}

TEST_CASE("ziggurat normal: tail probabilities, the tail beyond r included (fixed seed, 4 M draws)") {
  const int n = 4000000;
  const auto v = ziggurat_sample(2026, n);
  const double r = embevo::detail::Ziggurat::r;
  for (const double k : {0.5, 1.0, 2.0, 3.0, r, 4.0, 4.5}) {
    const double p = 2.0 * normal_cdf(-k);  // P(|X| > k)
    int count = 0;
    int positive = 0;
    for (const double x : v) {
      if (std::abs(x) > k) {
        ++count;
        positive += x > 0 ? 1 : 0;
      }
    }
    INFO("k = " << k << ": " << count << " beyond, expected " << p * n);
    // Binomial sd sqrt(n p (1 - p)); 4 sd, and at least 4 counts of slack for the far tail.
    CHECK(std::abs(count - p * n) < 4.0 * std::sqrt(n * p * (1 - p)) + 4.0);
    // Symmetry: half of them positive.
    CHECK(std::abs(positive - 0.5 * count) < 4.0 * std::sqrt(0.25 * count) + 2.0);
  }
}

TEST_CASE("ziggurat normal: chi-square on 64 bins and Kolmogorov-Smirnov against the normal CDF") {
  const int n = 1000000;
  auto v = ziggurat_sample(2027, n);
  // 64 bins: 62 of width 0.125 on [-3.875, 3.875], and the two tails.
  std::array<int, 64> counts{};
  for (const double x : v) {
    const int b = x < -3.875 ? 0 : x >= 3.875 ? 63 : 1 + static_cast<int>((x + 3.875) / 0.125);
    ++counts[static_cast<std::size_t>(b)];
  }
  double chi2 = 0.0;
  for (int b = 0; b < 64; ++b) {
    const double lo = b == 0 ? -INFINITY : -3.875 + 0.125 * (b - 1);
    const double hi = b == 63 ? INFINITY : -3.875 + 0.125 * b;
    const double expected = n * (normal_cdf(hi) - normal_cdf(lo));
    chi2 += (counts[static_cast<std::size_t>(b)] - expected) * (counts[static_cast<std::size_t>(b)] - expected) /
            expected;
  }
  // 63 degrees of freedom: P(chi2 > 103.4) = 0.001.
  CHECK(chi2 < 103.4);
  // KS: sup |F_n - Φ| < 1.949 / sqrt(n) at the 0.001 level.
  std::sort(v.begin(), v.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = normal_cdf(v[static_cast<std::size_t>(i)]);
    d = std::max({d, std::abs(cdf - static_cast<double>(i) / n), std::abs(cdf - static_cast<double>(i + 1) / n)});
  }
  CHECK(d < 1.949 / std::sqrt(static_cast<double>(n)));
}

TEST_CASE("ziggurat normal: one engine word for most draws, and a fixed seed's stream") {
  // About 98.8 % of the draws return from the first rectangle test, with one word; count the words used.
  struct Counting {
    Rng rng{42};
    long long words = 0;
    std::uint64_t operator()() noexcept {
      ++words;
      return rng();
    }
  } counting;
  const int n = 1000000;
  for (int i = 0; i < n; ++i) (void)embevo::standard_normal_ziggurat(counting);
  const double per_draw = static_cast<double>(counting.words) / n;
  CHECK(per_draw > 1.0);
  CHECK(per_draw < 1.03);
  // Determinism: the same seed gives the same bits; and the polar standard_normal is unchanged beside it (its first
  // draws from seed 31337 against the same computation written out here).
  Rng a(31337);
  Rng b(31337);
  for (int i = 0; i < 1000; ++i) REQUIRE(embevo::standard_normal_ziggurat(a) == embevo::standard_normal_ziggurat(b));
  Rng polar(31337);
  Rng manual(31337);
  for (int i = 0; i < 100; ++i) {
    double u = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * embevo::uniform01(manual) - 1.0;
      const double w = 2.0 * embevo::uniform01(manual) - 1.0;
      s = u * u + w * w;
    } while (s >= 1.0 || s == 0.0);
    REQUIRE(embevo::standard_normal(polar) == u * std::sqrt(-2.0 * std::log(s) / s));
  }
}
