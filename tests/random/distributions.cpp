#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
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
