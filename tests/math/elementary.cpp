// embevo::math's exp, log, sincos and atan2: errors in ulps against long-double references over millions of fixed
// arguments (the x87 long double's 64-bit significand makes the reference's own error below 0.001 ulp of a double),
// the special values of C Annex F, and hand-known values. The bounds checked are the documented ones
// (docs/math.md), a little above the maxima these arguments reach.
#include <embevo/math/elementary.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>

namespace math = embevo::math;
using embevo::Rng;

namespace {

constexpr bool kLongDoubleReference = LDBL_MANT_DIG >= 64;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinSubnormal = std::numeric_limits<double>::denorm_min();

// |got - reference| in units of the last place of the reference rounded to double (2^-1074 for subnormals).
double ulp_error(double got, long double reference) {
  const auto rounded = static_cast<double>(reference);
  if (std::isnan(rounded)) return std::isnan(got) ? 0.0 : kInf;
  if (std::isinf(rounded)) return got == rounded ? 0.0 : kInf;
  int exponent = 0;
  std::frexp(rounded == 0.0 ? DBL_MIN : rounded, &exponent);
  const double ulp = std::ldexp(1.0, std::max(exponent - 53, -1074));
  return static_cast<double>(std::fabs(static_cast<long double>(got) - reference) / ulp);
}

bool is_subnormal(long double v) { return std::fabs(static_cast<double>(v)) < DBL_MIN; }

// A double with a random sign (if `signed_values`), exponent uniform in [emin, emax] and random mantissa.
double random_double(Rng& rng, int emin, int emax, bool signed_values = true) {
  const auto e = static_cast<std::uint64_t>(
      emin + 1023 + static_cast<int>(embevo::uniform_below(rng, static_cast<std::uint64_t>(emax - emin + 1))));
  const std::uint64_t mask = signed_values ? 0x800FFFFFFFFFFFFFULL : 0x000FFFFFFFFFFFFFULL;
  return std::bit_cast<double>((rng() & mask) | (e << 52));
}

struct MaxError {
  double normal = 0.0;     // results of magnitude >= DBL_MIN
  double subnormal = 0.0;  // results below DBL_MIN
  double argument = 0.0;   // where `normal` was reached
  void add(double got, long double reference, double x) {
    const double e = ulp_error(got, reference);
    if (is_subnormal(reference)) {
      subnormal = std::max(subnormal, e);
    } else if (e > normal) {
      normal = e;
      argument = x;
    }
  }
};

void report(const char* name, const MaxError& m) {
  std::printf("embevo::math::%-6s max error %.3f ulp (normal results, at %a), %.3f ulp (subnormal results)\n", name,
              m.normal, m.argument, m.subnormal);
}

}  // namespace

TEST_CASE("exp: within 0.52 ulp for normal results, 1 ulp for subnormal ones (3 M arguments)") {
  if (!kLongDoubleReference) return;
  Rng rng(101);
  MaxError m;
  for (int i = 0; i < 3000000; ++i) {
    double x = 0.0;
    switch (i % 3) {
      case 0: x = embevo::uniform_real(rng, -745.2, 709.8); break;         // the whole finite range
      case 1: x = embevo::uniform_real(rng, -2.0, 2.0); break;             // the softmax's and the RBF's
      default: x = random_double(rng, -60, 0); break;                     // near 0
    }
    m.add(math::exp(x), std::exp(static_cast<long double>(x)), x);
  }
  report("exp", m);
  CHECK(m.normal <= 0.52);
  CHECK(m.subnormal <= 1.0);
}

TEST_CASE("log: within 0.95 ulp over every exponent, subnormals included (3 M arguments)") {
  if (!kLongDoubleReference) return;
  Rng rng(102);
  MaxError m;
  for (int i = 0; i < 3000000; ++i) {
    double x = 0.0;
    switch (i % 3) {
      case 0: x = random_double(rng, -1022, 1023, false); break;
      case 1: x = embevo::uniform_real(rng, 0.5, 2.0); break;  // around 1, where log x is small
      default: x = std::bit_cast<double>(rng() & 0x000FFFFFFFFFFFFFULL); break;  // subnormal arguments
    }
    if (x == 0.0) continue;
    m.add(math::log(x), std::log(static_cast<long double>(x)), x);
  }
  report("log", m);
  CHECK(m.normal <= 0.95);
}

TEST_CASE("sincos: within 0.85 ulp, small, moderate and huge arguments (4 M arguments)") {
  if (!kLongDoubleReference) return;
  Rng rng(103);
  MaxError s;
  MaxError c;
  for (int i = 0; i < 4000000; ++i) {
    double x = 0.0;
    switch (i % 4) {
      case 0: x = embevo::uniform_real(rng, -4.0, 4.0); break;  // headings and half turns
      case 1: x = embevo::uniform_real(rng, -1e6, 1e6); break;  // Cody-Waite up to 2^20, Payne-Hanek above
      case 2: x = random_double(rng, -30, 1023); break;         // every exponent up to DBL_MAX
      default: {
        // The double nearest k pi/2 for k < 2^20 (|r| tiny: the reduction's hardest cases).
        const auto k = static_cast<double>(embevo::uniform_below(rng, 1u << 20));
        x = static_cast<double>(k * std::numbers::pi_v<long double> / 2.0L);
        break;
      }
    }
    const auto v = math::sincos(x);
    s.add(v.sin, std::sin(static_cast<long double>(x)), x);
    c.add(v.cos, std::cos(static_cast<long double>(x)), x);
  }
  report("sin", s);
  report("cos", c);
  CHECK(s.normal <= 0.85);
  CHECK(c.normal <= 0.85);
}

TEST_CASE("atan2: within 0.9 ulp for normal results, 1 ulp for subnormal ones, all quadrants (3 M pairs)") {
  if (!kLongDoubleReference) return;
  Rng rng(104);
  MaxError m;
  for (int i = 0; i < 3000000; ++i) {
    double y = 0.0;
    double x = 0.0;
    switch (i % 3) {
      case 0:  // the camera's: coordinates of a few metres
        y = embevo::uniform_real(rng, -3.0, 3.0);
        x = embevo::uniform_real(rng, -3.0, 3.0);
        break;
      case 1:  // any exponents, so any ratio
        y = random_double(rng, -1022, 1023);
        x = random_double(rng, -1022, 1023);
        break;
      default:  // close ratios and the octant boundaries y = +-x
        x = random_double(rng, -40, 40);
        y = x * embevo::uniform_real(rng, 0.9, 1.1) * (embevo::bernoulli(rng, 0.5) ? -1.0 : 1.0);
        break;
    }
    m.add(math::atan2(y, x), std::atan2(static_cast<long double>(y), static_cast<long double>(x)), y);
  }
  report("atan2", m);
  CHECK(m.normal <= 0.9);
  CHECK(m.subnormal <= 1.0);
}

TEST_CASE("exp: special values and exact cases") {
  CHECK(math::exp(0.0) == 1.0);
  CHECK(math::exp(-0.0) == 1.0);
  CHECK(math::exp(kInf) == kInf);
  CHECK(std::bit_cast<std::uint64_t>(math::exp(-kInf)) == 0);  // +0
  CHECK(std::isnan(math::exp(kNaN)));
  CHECK(std::isnan(math::exp(-kNaN)));
  CHECK(math::exp(709.78) < kInf);
  CHECK(math::exp(709.79) == kInf);  // ln DBL_MAX = 709.7827
  CHECK(math::exp(1000.0) == kInf);
  CHECK(math::exp(-745.1) == kMinSubnormal);  // e^-745.1 = 1.02 * 2^-1074
  CHECK(math::exp(-745.2) == 0.0);            // below half the smallest subnormal
  CHECK(math::exp(-1000.0) == 0.0);
  CHECK(math::exp(1.0) == std::numbers::e);   // the double nearest e
  CHECK(math::exp(kMinSubnormal) == 1.0);
  // e^(k ln2) for the double nearest k ln2 is 2^k within 0.52 ulp (ln2's rounding moves it by < 2^-53 k).
  for (int k = -1021; k <= 1023; ++k) {
    const double x = static_cast<double>(k * std::numbers::ln2_v<long double>);
    REQUIRE(ulp_error(math::exp(x), std::exp(static_cast<long double>(x))) <= 0.52);
  }
}

TEST_CASE("log: special values and exact cases") {
  CHECK(std::bit_cast<std::uint64_t>(math::log(1.0)) == 0);  // +0
  CHECK(math::log(0.0) == -kInf);
  CHECK(math::log(-0.0) == -kInf);
  CHECK(std::isnan(math::log(-1.0)));
  CHECK(std::isnan(math::log(-kInf)));
  CHECK(std::isnan(math::log(kNaN)));
  CHECK(math::log(kInf) == kInf);
  CHECK(math::log(std::numbers::e) == Approx(1.0).epsilon(1e-16));
  // log 2^k = k ln 2 to 0.95 ulp, for every exponent including the subnormal powers 2^-1074 .. 2^-1023.
  for (int k = -1074; k <= 1023; ++k) {
    if (k == 0) continue;
    REQUIRE(ulp_error(math::log(std::ldexp(1.0, k)), k * std::numbers::ln2_v<long double>) <= 0.95);
  }
  CHECK(math::log(kMinSubnormal) == Approx(-744.4400719213812).epsilon(1e-15));
  CHECK(math::log(DBL_MAX) == Approx(709.782712893384).epsilon(1e-15));
}

TEST_CASE("sincos: special values, signed zeros and a huge argument") {
  CHECK(std::bit_cast<std::uint64_t>(math::sin(0.0)) == 0);
  CHECK(std::bit_cast<std::uint64_t>(math::sin(-0.0)) == std::bit_cast<std::uint64_t>(-0.0));
  CHECK(math::cos(0.0) == 1.0);
  CHECK(math::cos(-0.0) == 1.0);
  CHECK(math::sin(kMinSubnormal) == kMinSubnormal);
  CHECK(math::sin(-1e-300) == -1e-300);
  for (const double v : {kInf, -kInf, kNaN}) {
    const auto r = math::sincos(v);
    CHECK(std::isnan(r.sin));
    CHECK(std::isnan(r.cos));
  }
  // Kahan's example: sin(1e22) = -0.8522008497671888017727..., cos(1e22) = 0.5232147853951389454975...
  CHECK(math::sin(1e22) == Approx(-0.8522008497671888).epsilon(2e-16));
  CHECK(math::cos(1e22) == Approx(0.5232147853951389).epsilon(2e-16));
  // Odd and even: sin(-x) = -sin(x), cos(-x) = cos(x) exactly, every range.
  Rng rng(105);
  for (int i = 0; i < 100000; ++i) {
    const double x = random_double(rng, -30, 1023, false);
    REQUIRE(math::sin(-x) == -math::sin(x));
    REQUIRE(math::cos(-x) == math::cos(x));
    const auto v = math::sincos(x);
    REQUIRE(v.sin == math::sin(x));
    REQUIRE(v.cos == math::cos(x));
  }
  CHECK(math::sin(std::numbers::pi / 6) == Approx(0.5).epsilon(2e-16));
  CHECK(math::cos(std::numbers::pi / 3) == Approx(0.5).epsilon(2e-16));
}

TEST_CASE("atan2: the special values of C Annex F, quadrants and signed zeros") {
  const double pi = std::numbers::pi;
  const auto same = [](double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
  };
  CHECK(same(math::atan2(0.0, 0.0), 0.0));
  CHECK(same(math::atan2(-0.0, 0.0), -0.0));
  CHECK(math::atan2(0.0, -0.0) == pi);
  CHECK(math::atan2(-0.0, -0.0) == -pi);
  CHECK(math::atan2(0.0, -1.0) == pi);
  CHECK(math::atan2(-0.0, -1.0) == -pi);
  CHECK(same(math::atan2(0.0, 1.0), 0.0));
  CHECK(same(math::atan2(-0.0, 1.0), -0.0));
  CHECK(math::atan2(1.0, 0.0) == pi / 2);
  CHECK(math::atan2(1.0, -0.0) == pi / 2);
  CHECK(math::atan2(-1.0, 0.0) == -pi / 2);
  CHECK(math::atan2(kInf, kInf) == pi / 4);
  CHECK(math::atan2(-kInf, kInf) == -pi / 4);
  CHECK(math::atan2(kInf, -kInf) == 0.75 * pi);
  CHECK(math::atan2(-kInf, -kInf) == -0.75 * pi);
  CHECK(math::atan2(kInf, 1.0) == pi / 2);
  CHECK(math::atan2(-kInf, -1.0) == -pi / 2);
  CHECK(math::atan2(1.0, -kInf) == pi);
  CHECK(math::atan2(-1.0, -kInf) == -pi);
  CHECK(same(math::atan2(1.0, kInf), 0.0));
  CHECK(same(math::atan2(-1.0, kInf), -0.0));
  CHECK(std::isnan(math::atan2(kNaN, 1.0)));
  CHECK(std::isnan(math::atan2(1.0, kNaN)));
  CHECK(std::isnan(math::atan2(kInf, kNaN)));
  // One point per octant, hand values: atan2(1, 1) = pi/4, atan2(1, -1) = 3pi/4, atan2(sqrt 3, 1) = pi/3, ...
  CHECK(math::atan2(1.0, 1.0) == pi / 4);
  CHECK(math::atan2(1.0, -1.0) == Approx(0.75 * pi).epsilon(2e-16));
  CHECK(math::atan2(-1.0, -1.0) == Approx(-0.75 * pi).epsilon(2e-16));
  CHECK(math::atan2(std::sqrt(3.0), 1.0) == Approx(pi / 3).epsilon(2e-16));
  CHECK(math::atan2(1.0, std::sqrt(3.0)) == Approx(pi / 6).epsilon(2e-16));
  CHECK(math::atan2(-1.0, -std::sqrt(3.0)) == Approx(-5 * pi / 6).epsilon(2e-16));
  CHECK(math::atan2(std::sqrt(3.0), -1.0) == Approx(2 * pi / 3).epsilon(2e-16));
  // Scale invariance: atan2(2^k y, 2^k x) = atan2(y, x) exactly while nothing over- or underflows.
  Rng rng(106);
  for (int i = 0; i < 100000; ++i) {
    const double y = embevo::uniform_real(rng, -1.0, 1.0);
    const double x = embevo::uniform_real(rng, -1.0, 1.0);
    const int k = embevo::uniform_int(rng, -900, 900);
    REQUIRE(math::atan2(std::ldexp(y, k), std::ldexp(x, k)) == math::atan2(y, x));
    REQUIRE(math::atan2(-y, x) == -math::atan2(y, x));
  }
  CHECK(math::atan2(DBL_MAX, DBL_MAX) == pi / 4);
  CHECK(math::atan2(kMinSubnormal, kMinSubnormal) == pi / 4);
  CHECK(math::atan2(kMinSubnormal, 1.0) == kMinSubnormal);
}

TEST_CASE("sqrt_constexpr is the correctly rounded square root, in constant expressions too") {
  static_assert(math::sqrt_constexpr(4.0) == 2.0);
  static_assert(math::sqrt_constexpr(0.25) == 0.5);
  static_assert(math::exp(0.0) == 1.0);  // exp and log are constexpr as well (the ziggurat's tables use them)
  static_assert(math::log(1.0) == 0.0);
  Rng rng(107);
  for (int i = 0; i < 200000; ++i) {
    const double x = random_double(rng, -1074 + 52, 1023, false);
    REQUIRE(math::sqrt_constexpr(x) == std::sqrt(x));
  }
  for (int i = 0; i < 10000; ++i) {
    const double x = std::bit_cast<double>(rng() & 0x000FFFFFFFFFFFFFULL);  // subnormal
    REQUIRE(math::sqrt_constexpr(x) == std::sqrt(x));
  }
  CHECK(math::sqrt_constexpr(0.0) == 0.0);
  CHECK(std::signbit(math::sqrt_constexpr(-0.0)));
  CHECK(math::sqrt_constexpr(kInf) == kInf);
  CHECK(std::isnan(math::sqrt_constexpr(-1.0)));
  CHECK(std::isnan(math::sqrt_constexpr(kNaN)));
  CHECK(math::sqrt_constexpr(DBL_MAX) == std::sqrt(DBL_MAX));
}
