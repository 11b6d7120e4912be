#include <embevo/features/rbf_potential.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

using embevo::FeatureState;
using embevo::RbfPotential;
using embevo::Rng;

namespace {

using Potential2 = RbfPotential<2>;
using State2 = FeatureState<2>;

// Section 3.3: 4 angle x 3 distance basis functions, sigma = sqrt(2)/4, three not-visible states.
Potential2::Config foraging_config() { return {{4, 3}, std::numbers::sqrt2 / 4.0, 1, 3}; }
Potential2::Config mating_config() { return {{4, 3}, std::numbers::sqrt2 / 4.0, 2, 3}; }

// Eq. 10 written out directly over the full grid (no factorization), for comparison: centres j / (n - 1),
// grid index i = j0 + n0 * j1 + n0 * n1 * j2.
template <std::size_t D>
std::vector<double> direct_eq10(const std::array<int, D>& n, double sigma, const std::array<double, D>& x) {
  int count = 1;
  for (int nd : n) count *= nd;
  std::vector<double> g(static_cast<std::size_t>(count));
  double sum = 0.0;
  for (int i = 0; i < count; ++i) {
    int rest = i;
    double dist_sq = 0.0;
    for (std::size_t d = 0; d < D; ++d) {
      const int j = rest % n[d];
      rest /= n[d];
      const double c = n[d] == 1 ? 0.5 : static_cast<double>(j) / (n[d] - 1);
      dist_sq += (x[d] - c) * (x[d] - c);
    }
    g[static_cast<std::size_t>(i)] = std::exp(-dist_sq / (2.0 * sigma * sigma));
    sum += g[static_cast<std::size_t>(i)];
  }
  for (double& v : g) v /= sum;
  return g;
}

}  // namespace

TEST_CASE("parameter counts: 15 for foraging, 27 for mating (Section 3.3)") {
  const Potential2 foraging(foraging_config());
  CHECK(foraging.parameters_per_selector() == 12);
  CHECK(foraging.num_parameters() == 15);  // 4 * 3 + 3
  CHECK(foraging.first_special_parameter() == 12);
  const Potential2 mating(mating_config());
  CHECK(mating.num_parameters() == 27);  // 2 * (4 * 3) + 3
  CHECK(mating.first_special_parameter() == 24);
  // The default width is the paper's sqrt(2)/4.
  CHECK(Potential2::Config{}.sigma == std::sqrt(2.0) / 4.0);
}

TEST_CASE("centres are equidistant on [0, 1]; a single centre sits at 0.5") {
  const Potential2 p(foraging_config());
  CHECK(p.centre(0, 0) == 0.0);
  CHECK(p.centre(0, 1) == Approx(1.0 / 3.0));
  CHECK(p.centre(0, 2) == Approx(2.0 / 3.0));
  CHECK(p.centre(0, 3) == 1.0);
  CHECK(p.centre(1, 0) == 0.0);
  CHECK(p.centre(1, 1) == 0.5);
  CHECK(p.centre(1, 2) == 1.0);
  const RbfPotential<1> single({{1}, 0.3, 1, 0});
  CHECK(single.centre(0, 0) == 0.5);
}

TEST_CASE("the normalized basis sums to 1 and is non-negative everywhere (random points, fixed seed)") {
  const Potential2 p(mating_config());
  Rng rng(99);
  std::array<double, 27> phi{};
  for (int i = 0; i < 5000; ++i) {
    const int selector = static_cast<int>(embevo::uniform_below(rng, 2));
    p.basis(State2::continuous({embevo::uniform_real(rng, -0.1, 1.1), embevo::uniform_real(rng, -0.1, 1.1)}, selector),
            phi);
    double sum = 0.0;
    for (std::size_t k = 0; k < phi.size(); ++k) {
      REQUIRE(phi[k] >= 0.0);
      const bool in_block =
          k >= static_cast<std::size_t>(12 * selector) && k < static_cast<std::size_t>(12 * selector + 12);
      if (!in_block) REQUIRE(phi[k] == 0.0);  // other selector's grid and the specials are off
      sum += phi[k];
    }
    REQUIRE(sum == Approx(1.0).margin(1e-12));
  }
}

TEST_CASE("hand-computed phi and Phi at a centre, the paper's 4 x 3 grid") {
  // sigma = sqrt(2)/4 -> 2 sigma^2 = 2 * 2/16 = 1/4, so each factor is exp(-4 d^2).
  // s = (0, 0), the corner centre. Dimension 0 (centres 0, 1/3, 2/3, 1): d^2 = 0, 1/9, 4/9, 1
  //   g0 = 1, e^{-4/9} = 0.641180, e^{-16/9} = 0.169013, e^{-4} = 0.018316;  S0 = 1.828509
  // Dimension 1 (centres 0, 1/2, 1): d^2 = 0, 1/4, 1 -> g1 = 1, e^{-1} = 0.367879, e^{-4} = 0.018316;  S1 = 1.386195
  // phi_{j0, j1} = g0[j0] g1[j1] / (S0 S1): phi_{0,0} = 1 / (1.828509 * 1.386195) = 0.394529.
  const Potential2 p(foraging_config());
  const double g0[4] = {1.0, std::exp(-4.0 / 9.0), std::exp(-16.0 / 9.0), std::exp(-4.0)};
  const double g1[3] = {1.0, std::exp(-1.0), std::exp(-4.0)};
  const double s0 = g0[0] + g0[1] + g0[2] + g0[3];
  const double s1 = g1[0] + g1[1] + g1[2];
  std::array<double, 15> phi{};
  p.basis(State2::continuous({0.0, 0.0}), phi);
  CHECK(phi[0] == Approx(0.394529).epsilon(1e-5));
  CHECK(phi[1] == Approx(0.252964).epsilon(1e-5));  // phi_{1,0} = e^{-4/9} / (S0 S1) = 0.641180 / 2.534671
  CHECK(phi[4] == Approx(0.145139).epsilon(1e-5));  // phi_{0,1} = e^{-1} / (S0 S1) = 0.367879 / 2.534671
  for (int j1 = 0; j1 < 3; ++j1) {
    for (int j0 = 0; j0 < 4; ++j0) {
      CHECK(phi[static_cast<std::size_t>(j0 + 4 * j1)] == Approx(g0[j0] * g1[j1] / (s0 * s1)).epsilon(1e-12));
    }
  }
  // Phi with v_i = i (i = j0 + 4 j1): sum_i i phi_i = E[j0] + 4 E[j1] under the per-dimension weights:
  //   E[j0] = (0.641180 + 2 * 0.169013 + 3 * 0.018316) / 1.828509 = 1.034154 / 1.828509 = 0.565572
  //   E[j1] = (0.367879 + 2 * 0.018316) / 1.386195 = 0.404511 / 1.386195 = 0.291814
  //   Phi = 0.565572 + 4 * 0.291814 = 1.732827.
  std::array<double, 15> v{};
  for (std::size_t i = 0; i < 12; ++i) v[i] = static_cast<double>(i);
  CHECK(p.value(State2::continuous({0.0, 0.0}), v) == Approx(1.732827).epsilon(1e-6));
}

TEST_CASE("hand-computed phi and Phi between centres") {
  // s = (1/6, 1/4), halfway between the first two centres in both dimensions; factor exp(-4 d^2).
  // Dimension 0: d = 1/6, 1/6, 1/2, 5/6 -> 4 d^2 = 1/9, 1/9, 1, 25/9
  //   g0 = 0.894839, 0.894839, 0.367879, 0.062177;  S0 = 2.219735
  //   w0 = 0.403129, 0.403129, 0.165731, 0.028011
  // Dimension 1: d = 1/4, 1/4, 3/4 -> 4 d^2 = 1/4, 1/4, 9/4
  //   g1 = 0.778801, 0.778801, 0.105399;  S1 = 1.663001;  w1 = 0.468311, 0.468311, 0.063379
  // phi_{0,0} = phi_{1,0} = phi_{0,1} = phi_{1,1} = 0.403129 * 0.468311 = 0.188790 (the four nearest centres tie),
  // phi_{3,2} = 0.028011 * 0.063379 = 0.001775.
  const Potential2 p(foraging_config());
  const State2 s = State2::continuous({1.0 / 6.0, 0.25});
  std::array<double, 15> phi{};
  p.basis(s, phi);
  CHECK(phi[0] == Approx(0.188790).epsilon(1e-5));
  CHECK(phi[1] == Approx(phi[0]).epsilon(1e-12));
  CHECK(phi[4] == Approx(phi[0]).epsilon(1e-12));
  CHECK(phi[5] == Approx(phi[0]).epsilon(1e-12));
  CHECK(phi[2] == Approx(0.165731 * 0.468311).epsilon(1e-5));
  CHECK(phi[11] == Approx(0.001775).epsilon(1e-3));
  // v_i = i: Phi = E[j0] + 4 E[j1]
  //   E[j0] = 0.4031290 + 2 * 0.1657313 + 3 * 0.0280108 = 0.8186239
  //   E[j1] = 0.4683105 + 2 * 0.0633789 = 0.5950684
  //   Phi = 0.8186239 + 4 * 0.5950684 = 3.1988975.
  std::array<double, 15> v{};
  for (std::size_t i = 0; i < 12; ++i) v[i] = static_cast<double>(i);
  CHECK(p.value(s, v) == Approx(3.1988975).epsilon(1e-6));
}

TEST_CASE("one dimension, two centres: the logistic of the distance difference") {
  // Centres 0 and 1, sigma = 1/sqrt(2) -> 2 sigma^2 = 1. At x: phi_0 = e^{-x^2} / (e^{-x^2} + e^{-(1-x)^2})
  //   = 1 / (1 + e^{x^2 - (1-x)^2}) = 1 / (1 + e^{2x - 1}).
  // x = 0: 1 / (1 + e^{-1}) = 0.731059; x = 0.5: 1/2; x = 0.75: 1 / (1 + e^{0.5}) = 0.377541.
  const RbfPotential<1> p({{2}, 1.0 / std::sqrt(2.0), 1, 0});
  std::array<double, 2> phi{};
  p.basis(FeatureState<1>::continuous({0.0}), phi);
  CHECK(phi[0] == Approx(0.731059).epsilon(1e-6));
  CHECK(phi[1] == Approx(1.0 - 0.731059).epsilon(1e-5));
  p.basis(FeatureState<1>::continuous({0.5}), phi);
  CHECK(phi[0] == Approx(0.5).epsilon(1e-12));
  p.basis(FeatureState<1>::continuous({0.75}), phi);
  CHECK(phi[0] == Approx(0.377541).epsilon(1e-6));
  // Phi = v0 phi_0 + v1 phi_1 with v = (2, -1) at x = 0.75: 2 * 0.377541 - 0.622459 = 0.132623.
  const std::array<double, 2> v{2.0, -1.0};
  CHECK(p.value(FeatureState<1>::continuous({0.75}), v) == Approx(0.132623).epsilon(1e-5));
}

TEST_CASE("the factorized basis equals Eq. 10 evaluated directly, three dimensions with unequal grids") {
  // Exercises the layout (dimension 0 fastest) and the odometer over dimensions 1 and 2.
  const std::array<int, 3> n{2, 3, 4};
  const double sigma = 0.37;
  const RbfPotential<3> p({n, sigma, 2, 1});
  REQUIRE(p.num_parameters() == 2 * 24 + 1);
  Rng rng(2011);
  std::array<double, 49> phi{};
  std::array<double, 49> v{};
  for (double& vi : v) vi = embevo::uniform_real(rng, -1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const std::array<double, 3> x{embevo::uniform01(rng), embevo::uniform01(rng), embevo::uniform01(rng)};
    const int selector = trial % 2;
    p.basis(FeatureState<3>::continuous(x, selector), phi);
    const auto expected = direct_eq10<3>(n, sigma, x);
    double expected_value = 0.0;
    for (std::size_t i = 0; i < 24; ++i) {
      const std::size_t k = static_cast<std::size_t>(24 * selector) + i;
      REQUIRE(phi[k] == Approx(expected[i]).margin(1e-14).epsilon(1e-12));
      expected_value += v[k] * expected[i];
    }
    REQUIRE(p.value(FeatureState<3>::continuous(x, selector), v) == Approx(expected_value).margin(1e-13));
  }
}

TEST_CASE("value is the dot product of basis and v (Eq. 9), random v and states") {
  const Potential2 p(mating_config());
  Rng rng(4);
  std::array<double, 27> v{};
  std::array<double, 27> phi{};
  for (int trial = 0; trial < 1000; ++trial) {
    for (double& vi : v) vi = embevo::normal(rng, 0.0, 1.0);
    const State2 s = trial % 10 == 0 ? State2::special_state(trial % 3)
                                     : State2::continuous({embevo::uniform01(rng), embevo::uniform01(rng)}, trial % 2);
    p.basis(s, phi);
    double dot = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) dot += phi[i] * v[i];
    REQUIRE(p.value(s, v) == Approx(dot).margin(1e-13));
  }
}

TEST_CASE("special states: Phi is that state's own parameter, basis is its indicator") {
  const Potential2 foraging(foraging_config());
  std::array<double, 15> v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 10.0 + static_cast<double>(i);
  for (int k = 0; k < 3; ++k) CHECK(foraging.value(State2::special_state(k), v) == 22.0 + k);  // v[12 + k]
  const Potential2 mating(mating_config());
  std::array<double, 27> w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = -static_cast<double>(i);
  std::array<double, 27> phi{};
  for (int k = 0; k < 3; ++k) {
    CHECK(mating.value(State2::special_state(k), w) == -(24.0 + k));  // v[24 + k]
    mating.basis(State2::special_state(k), phi);
    for (std::size_t i = 0; i < phi.size(); ++i) CHECK(phi[i] == (i == static_cast<std::size_t>(24 + k) ? 1.0 : 0.0));
  }
}

TEST_CASE("the selector picks its own block of the parameters") {
  // Block 0 all 1, block 1 all 2, specials 5: since the basis sums to 1 on its block, Phi is 1 or 2 exactly.
  const Potential2 p(mating_config());
  std::array<double, 27> v{};
  for (std::size_t i = 0; i < 12; ++i) v[i] = 1.0;
  for (std::size_t i = 12; i < 24; ++i) v[i] = 2.0;
  for (std::size_t i = 24; i < 27; ++i) v[i] = 5.0;
  Rng rng(8);
  for (int trial = 0; trial < 200; ++trial) {
    const std::array<double, 2> x{embevo::uniform01(rng), embevo::uniform01(rng)};
    CHECK(p.value(State2::continuous(x, 0), v) == Approx(1.0).epsilon(1e-12));
    CHECK(p.value(State2::continuous(x, 1), v) == Approx(2.0).epsilon(1e-12));
  }
  // A single non-zero parameter in block 1 is invisible from selector 0.
  std::array<double, 27> one{};
  one[12] = 1.0;
  CHECK(p.value(State2::continuous({0.0, 0.0}, 0), one) == 0.0);
  CHECK(p.value(State2::continuous({0.0, 0.0}, 1), one) == Approx(0.394529).epsilon(1e-5));  // phi_{0,0} at a corner
}

TEST_CASE("v is a view: changing the caller's array changes Phi") {
  const Potential2 p(foraging_config());
  std::array<double, 15> genotype_segment{};
  const std::span<const double> view(genotype_segment);
  const State2 corner = State2::continuous({0.0, 0.0});
  CHECK(p.value(corner, view) == 0.0);
  genotype_segment[0] = 1.0;
  CHECK(p.value(corner, view) == Approx(0.394529).epsilon(1e-5));
  genotype_segment[13] = -0.5;
  CHECK(p.value(State2::special_state(1), view) == -0.5);
}

TEST_CASE("inputs outside [0, 1] are clamped") {
  const Potential2 p(foraging_config());
  std::array<double, 15> v{};
  for (std::size_t i = 0; i < 12; ++i) v[i] = static_cast<double>(i * i);
  CHECK(p.value(State2::continuous({-0.3, -2.0}), v) == p.value(State2::continuous({0.0, 0.0}), v));
  CHECK(p.value(State2::continuous({1.4, 7.0}), v) == p.value(State2::continuous({1.0, 1.0}), v));
  CHECK(p.value(State2::continuous({-0.3, 0.4}), v) == p.value(State2::continuous({0.0, 0.4}), v));
}

TEST_CASE("a very narrow sigma stays finite: the exponent is taken relative to the nearest centre") {
  // sigma = 0.001: exp(-d^2 / 2e-6) underflows to 0 for every centre once d > ~0.04; Eq. 10 is still well defined
  // (its limit is the indicator of the nearest centre) and the implementation must return it, not 0/0.
  const Potential2 p({{4, 3}, 0.001, 1, 0});
  std::array<double, 12> phi{};
  p.basis(State2::continuous({0.2, 0.3}), phi);  // nearest centres: 1/3 (j0 = 1) and 1/2 (j1 = 1)
  double sum = 0.0;
  for (double f : phi) {
    REQUIRE(std::isfinite(f));
    sum += f;
  }
  CHECK(sum == Approx(1.0).epsilon(1e-12));
  CHECK(phi[1 + 4 * 1] == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("invalid configurations are rejected with a message naming the field") {
  using Catch::Matchers::Contains;
  const double s = std::numbers::sqrt2 / 4.0;
  REQUIRE_THROWS_AS(Potential2({{4, 0}, s, 1, 3}), std::invalid_argument);
  REQUIRE_THROWS_WITH(Potential2({{4, 0}, s, 1, 3}), Contains("centres[1]"));
  REQUIRE_THROWS_WITH(Potential2({{33, 3}, s, 1, 3}), Contains("centres[0]"));
  REQUIRE_NOTHROW(Potential2({{32, 3}, s, 1, 3}));
  REQUIRE_THROWS_WITH(Potential2({{4, 3}, 0.0, 1, 3}), Contains("sigma"));
  REQUIRE_THROWS_WITH(Potential2({{4, 3}, -0.1, 1, 3}), Contains("sigma"));
  REQUIRE_THROWS_WITH(Potential2({{4, 3}, std::numeric_limits<double>::quiet_NaN(), 1, 3}), Contains("sigma"));
  REQUIRE_THROWS_WITH(Potential2({{4, 3}, std::numeric_limits<double>::infinity(), 1, 3}), Contains("sigma"));
  REQUIRE_THROWS_WITH(Potential2({{4, 3}, s, 0, 3}), Contains("selectors"));
  REQUIRE_THROWS_WITH(Potential2({{4, 3}, s, 1, -1}), Contains("specials"));
  REQUIRE_NOTHROW(Potential2(foraging_config()));
}

TEST_CASE("value() on the unrolled 2-D grids is bit for bit the general evaluation") {
  // Every grid from 2 x 2 to 6 x 6 (those above 5 centres take the general loops), two selectors and the three
  // special states, random parameters and states including clamped ones outside [0, 1]; sigma both the paper's
  // and narrow (so that the `up` ratio underflows past 1e-100 and the second exponential is taken).
  Rng rng(4);
  for (const double sigma : {std::sqrt(2.0) / 4.0, 0.02}) {
    for (int n0 = 2; n0 <= 6; ++n0) {
      for (int n1 = 2; n1 <= 6; ++n1) {
        const RbfPotential<2> p({{n0, n1}, sigma, 2, 3});
        REQUIRE(p.unrolled() == (n0 <= 5 && n1 <= 5));
        std::vector<double> v(static_cast<std::size_t>(p.num_parameters()));
        for (double& x : v) x = embevo::uniform_real(rng, -2.0, 2.0);
        for (int k = 0; k < 200; ++k) {
          const State2 s = k % 10 == 9 ? State2::special_state(k % 3)
                                       : State2::continuous({embevo::uniform_real(rng, -0.1, 1.1),
                                                             embevo::uniform_real(rng, -0.1, 1.1)},
                                                            k % 2);
          const double fast = p.value(s, v);
          const double general = p.value_general(s, v);
          REQUIRE(std::bit_cast<std::uint64_t>(fast) == std::bit_cast<std::uint64_t>(general));
        }
      }
    }
  }
}

TEST_CASE("RbfPotential<D, PortableMath>: Eq. 9-10 with embevo::math's exp, within 1e-15 of the C library's") {
  // The same algorithm on another exp: both are within an ulp of e^x, so Phi differs by a few ulps at most; the
  // unrolled grid evaluation stays bit for bit the general one.
  using Portable = RbfPotential<2, embevo::PortableMath>;
  const Potential2::Config config{.centres = {4, 3}, .selectors = 2, .specials = 3};
  const Potential2 libm(config);
  const Portable portable(Portable::Config{.centres = {4, 3}, .selectors = 2, .specials = 3});
  REQUIRE(portable.unrolled());
  Rng rng(4242);
  std::vector<double> v(static_cast<std::size_t>(libm.num_parameters()));
  for (double& x : v) x = embevo::normal(rng, 0.0, 0.1);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const State2 s =
        State2::continuous({embevo::uniform01(rng), embevo::uniform01(rng)}, embevo::uniform_int(rng, 0, 1));
    const double a = libm.value(s, v);
    const double b = portable.value(s, v);
    REQUIRE(b == portable.value_general(s, v));
    worst = std::max(worst, std::abs(a - b));
  }
  CHECK(worst < 1e-15);
  CHECK(portable.value(State2::special_state(1), v) ==
        v[static_cast<std::size_t>(portable.first_special_parameter() + 1)]);
}
