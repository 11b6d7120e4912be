// The backends forward to the C library (LibmMath) and to embevo::math (PortableMath), and DefaultMath is the C
// library's unless EMBEVO_PORTABLE_MATH is defined (docs/math.md, "A portable build").
#include <embevo/math/backend.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>

static_assert(embevo::MathBackend<embevo::LibmMath>);
static_assert(embevo::MathBackend<embevo::PortableMath>);
static_assert(!embevo::MathBackend<int>);
#ifdef EMBEVO_PORTABLE_MATH
static_assert(std::is_same_v<embevo::DefaultMath, embevo::PortableMath>);
#else
static_assert(std::is_same_v<embevo::DefaultMath, embevo::LibmMath>);
#endif
static_assert(embevo::PortableMath::portable && !embevo::LibmMath::portable);

TEST_CASE("LibmMath is the C library's, PortableMath is embevo::math's") {
  for (const double x : {-3.7, -0.25, 0.0, 0.5, 1.0, 2.5, 40.0}) {
    CHECK(embevo::LibmMath::exp(x) == std::exp(x));
    CHECK(embevo::LibmMath::sin(x) == std::sin(x));
    CHECK(embevo::LibmMath::cos(x) == std::cos(x));
    CHECK(embevo::LibmMath::atan2(x, 0.75) == std::atan2(x, 0.75));
    CHECK(embevo::LibmMath::sincos(x).sin == std::sin(x));
    CHECK(embevo::LibmMath::sincos(x).cos == std::cos(x));
    CHECK(embevo::PortableMath::exp(x) == embevo::math::exp(x));
    CHECK(embevo::PortableMath::sin(x) == embevo::math::sin(x));
    CHECK(embevo::PortableMath::cos(x) == embevo::math::cos(x));
    CHECK(embevo::PortableMath::atan2(x, 0.75) == embevo::math::atan2(x, 0.75));
    CHECK(embevo::PortableMath::sincos(x).sin == embevo::math::sin(x));
    CHECK(embevo::PortableMath::sincos(x).cos == embevo::math::cos(x));
    if (x > 0.0) {
      CHECK(embevo::LibmMath::log(x) == std::log(x));
      CHECK(embevo::PortableMath::log(x) == embevo::math::log(x));
      CHECK(embevo::LibmMath::pow(x, 0.37) == std::pow(x, 0.37));
      CHECK(embevo::PortableMath::pow(x, 0.37) == embevo::math::exp(0.37 * embevo::math::log(x)));
      CHECK(embevo::PortableMath::pow(x, 0.37) == Approx(std::pow(x, 0.37)).epsilon(4e-16));
    }
  }
}
