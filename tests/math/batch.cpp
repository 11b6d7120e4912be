// The batch forms: every element bit for bit the scalar function's result (whatever the compiler vectorized), in
// place too, special values included.
#include <embevo/math/batch.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_CASE("batch exp equals the scalar exp bit for bit, lengths 0 .. 67, in place too") {
  embevo::Rng rng(201);
  const double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {0.0, -0.0, inf, -inf, std::numeric_limits<double>::quiet_NaN(), 709.79, -745.2, 1e-300};
  for (std::size_t n = 0; n < 68; ++n) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = i % 9 == 8 ? specials[(i / 9) % 8] : embevo::uniform_real(rng, -750.0, 712.0);
    }
    std::vector<double> out(n, 12345.0);
    embevo::math::exp(x, out);
    for (std::size_t i = 0; i < n; ++i) REQUIRE(same_bits(out[i], embevo::math::exp(x[i])));
    std::vector<double> in_place = x;
    embevo::math::exp(in_place, in_place);
    REQUIRE(in_place.size() == n);
    for (std::size_t i = 0; i < n; ++i) REQUIRE(same_bits(in_place[i], out[i]));
  }
}

TEST_CASE("batch atan2 equals the scalar atan2 bit for bit, all quadrants and signed zeros") {
  embevo::Rng rng(202);
  const std::size_t n = 4096;
  std::vector<double> y(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = i % 17 == 0 ? -0.0 : embevo::uniform_real(rng, -3.0, 3.0);
    x[i] = i % 13 == 0 ? 0.0 : embevo::uniform_real(rng, -3.0, 3.0);
  }
  std::vector<double> out(n);
  embevo::math::atan2(y, x, out);
  for (std::size_t i = 0; i < n; ++i) REQUIRE(same_bits(out[i], embevo::math::atan2(y[i], x[i])));
  embevo::math::atan2(y, x, y);  // out aliases y
  for (std::size_t i = 0; i < n; ++i) REQUIRE(same_bits(y[i], out[i]));
}
