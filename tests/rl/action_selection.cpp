#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>
#include <embevo/rl/action_selection.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cfloat>
#include <utility>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>

using embevo::ActionValues;
using embevo::BoltzmannPolicy;
using embevo::EpsilonGreedyPolicy;
using embevo::GreedyPolicy;
using embevo::Rng;

namespace {

// Pearson's chi-square of observed counts against expected probabilities.
template <std::size_t N>
double chi_square(const std::array<int, N>& counts, const std::array<double, N>& p, int n) {
  double chi2 = 0.0;
  for (std::size_t a = 0; a < N; ++a) {
    const double expected = p[a] * n;
    chi2 += (counts[a] - expected) * (counts[a] - expected) / expected;
  }
  return chi2;
}

template <std::size_t N, class Policy>
std::array<int, N> frequencies(const Policy& policy, const ActionValues<static_cast<int>(N)>& q, Rng& rng, int n) {
  std::array<int, N> counts{};
  for (int i = 0; i < n; ++i) {
    const int a = policy.select(q, rng);
    REQUIRE(a >= 0);
    REQUIRE(a < static_cast<int>(N));
    ++counts[static_cast<std::size_t>(a)];
  }
  return counts;
}

// Upper 0.001 quantiles of the chi-square distribution.
constexpr double kChi2Df2 = 13.816;
constexpr double kChi2Df3 = 16.266;
constexpr double kChi2Df4 = 18.467;

struct NoSelect {};

// Engines at the ends of the range: uniform01 gives exactly 0, or 1 − 2^-53.
struct ZeroEngine {
  std::uint64_t operator()() noexcept { return 0; }
};
struct MaxEngine {
  std::uint64_t operator()() noexcept { return ~std::uint64_t{0}; }
};

}  // namespace

static_assert(embevo::ActionPolicy<BoltzmannPolicy, 5>);
static_assert(embevo::ActionPolicy<GreedyPolicy, 7>);
static_assert(embevo::ActionPolicy<EpsilonGreedyPolicy, 3>);
static_assert(!embevo::ActionPolicy<NoSelect, 3>);
static_assert(!embevo::ActionPolicy<int, 3>);

TEST_CASE("softmax_probabilities follows Eq. 6 (hand-computed)") {
  // τ = 0.5 and Q = 0.5·(ln 1, ln 2, ln 3): exp(Q/τ) = 1, 2, 3, so P = 1/6, 2/6, 3/6.
  const ActionValues<3> q(0.0, 0.5 * std::log(2.0), 0.5 * std::log(3.0));
  const auto p = embevo::softmax_probabilities(q, 0.5);
  CHECK(p[0] == Approx(1.0 / 6.0).epsilon(1e-12));
  CHECK(p[1] == Approx(2.0 / 6.0).epsilon(1e-12));
  CHECK(p[2] == Approx(3.0 / 6.0).epsilon(1e-12));
  // Eq. 6 depends only on differences of Q: adding 1000 to every Q changes nothing.
  const ActionValues<3> shifted = q + ActionValues<3>::Constant(1000.0);
  const auto p_shifted = embevo::softmax_probabilities(shifted, 0.5);
  for (int a = 0; a < 3; ++a) CHECK(p_shifted[a] == Approx(p[a]).epsilon(1e-9));
}

TEST_CASE("softmax does not overflow with Q = 1000 and tau = 0.01") {
  // exp(1000/0.01) = exp(1e5) overflows a double; Eq. 6 with the maximum subtracted does not:
  // weights exp(0) = 1, exp(-1/0.01) = exp(-100) = 3.72e-44, exp(-1000/0.01) = 0 (underflow).
  const ActionValues<3> q(1000.0, 999.0, 0.0);
  const auto p = embevo::softmax_probabilities(q, 0.01);
  for (int a = 0; a < 3; ++a) REQUIRE(std::isfinite(p[a]));
  CHECK(p[0] == Approx(1.0).epsilon(1e-15));
  CHECK(p[1] == Approx(std::exp(-100.0)).epsilon(1e-9));
  CHECK(p[2] == 0.0);

  const BoltzmannPolicy policy(0.01);
  REQUIRE_FALSE(policy.is_greedy());
  Rng rng(7);
  const auto counts = frequencies<3>(policy, q, rng, 2000);
  CHECK(counts[0] == 2000);

  // Two equal large values: exactly one half each; the frequencies agree (n = 20000, sd = 70.7, 4 sd = 283).
  const ActionValues<2> tied(1000.0, 1000.0);
  const auto p_tied = embevo::softmax_probabilities(tied, 0.01);
  CHECK(p_tied[0] == 0.5);
  CHECK(p_tied[1] == 0.5);
  const auto tied_counts = frequencies<2>(policy, tied, rng, 20000);
  CHECK(std::abs(tied_counts[0] - 10000) < 283);
}

TEST_CASE("softmax frequencies match Eq. 6 (chi-square, fixed seed)") {
  SECTION("three actions, P = 1/6, 2/6, 3/6") {
    const ActionValues<3> q(0.0, 0.5 * std::log(2.0), 0.5 * std::log(3.0));
    const BoltzmannPolicy policy(0.5);
    Rng rng(101);
    const int n = 60000;
    const auto counts = frequencies<3>(policy, q, rng, n);
    // 2 degrees of freedom, P(chi2 > 13.816) = 0.001.
    CHECK(chi_square(counts, {1.0 / 6.0, 2.0 / 6.0, 3.0 / 6.0}, n) < kChi2Df2);
  }
  SECTION("four actions, tau = 2: weights exp(Q/2) = 1, 2, 4, 1, so P = 1/8, 2/8, 4/8, 1/8") {
    const ActionValues<4> q(0.0, 2.0 * std::log(2.0), 2.0 * std::log(4.0), 0.0);
    const BoltzmannPolicy policy(2.0);
    Rng rng(202);
    const int n = 80000;
    const auto counts = frequencies<4>(policy, q, rng, n);
    CHECK(chi_square(counts, {0.125, 0.25, 0.5, 0.125}, n) < kChi2Df3);  // 3 df
  }
}

TEST_CASE("softmax draw rule: one uniform, lowest action whose cumulative weight exceeds u*W") {
  // P = 1/6, 2/6, 3/6: u < 1/6 gives 0, u < 1/2 gives 1, otherwise 2.
  const ActionValues<3> q(0.0, 0.5 * std::log(2.0), 0.5 * std::log(3.0));
  const BoltzmannPolicy policy(0.5);
  Rng rng(303);
  for (int i = 0; i < 2000; ++i) {
    Rng copy = rng;
    const double u = embevo::uniform01(copy);
    const int a = policy.select(q, rng);
    REQUIRE(rng == copy);  // exactly one draw
    if (std::abs(u - 1.0 / 6.0) < 1e-12 || std::abs(u - 0.5) < 1e-12) continue;  // rounding at a boundary
    const int expected = u < 1.0 / 6.0 ? 0 : (u < 0.5 ? 1 : 2);
    REQUIRE(a == expected);
  }
}

TEST_CASE("softmax never picks an action of probability zero, even at the ends of the uniform draw") {
  // τ = 0.01: exp(−1000/0.01) underflows to exactly 0, so those actions have weight 0 and must never be chosen.
  const BoltzmannPolicy policy(0.01);
  ZeroEngine zero;  // u = 0: the target u·W = 0 is not below the cumulative weight 0 of action 0
  CHECK(policy.select(ActionValues<2>(-1000.0, 0.0), zero) == 1);
  CHECK(policy.select(ActionValues<3>(-1000.0, -1000.0, 0.0), zero) == 2);
  MaxEngine max;  // u = 1 − 2^-53: the last action with a positive weight
  CHECK(policy.select(ActionValues<3>(0.0, -1000.0, -1000.0), max) == 0);
  CHECK(policy.select(ActionValues<3>(0.0, 0.0, -1000.0), max) == 1);
}

TEST_CASE("greedy picks the unique maximum without drawing") {
  const ActionValues<3> q(0.1, 0.7, 0.3);
  Rng rng(5);
  const Rng before = rng;
  CHECK(embevo::greedy_action(q, rng) == 1);
  CHECK(GreedyPolicy{}.select(q, rng) == 1);
  CHECK(rng == before);
  // Ties are exact: the next double above 1 beats 1.
  const ActionValues<2> almost(1.0, std::nextafter(1.0, 2.0));
  const ActionValues<2> almost_reversed(std::nextafter(1.0, 2.0), 1.0);
  for (int i = 0; i < 100; ++i) {
    REQUIRE(embevo::greedy_action(almost, rng) == 1);
    REQUIRE(embevo::greedy_action(almost_reversed, rng) == 0);
  }
  const ActionValues<2> negative(-3.0, -2.0);
  CHECK(embevo::greedy_action(negative, rng) == 1);
  const ActionValues<1> single(4.2);
  CHECK(embevo::greedy_action(single, rng) == 0);
}

TEST_CASE("greedy breaks ties uniformly among the equal maxima (chi-square, fixed seed)") {
  // Maxima at actions 1, 2 and 4: each with probability 1/3, never 0 or 3.
  const ActionValues<5> q(1.0, 3.0, 3.0, 0.0, 3.0);
  Rng rng(404);
  const int n = 30000;
  const auto counts = frequencies<5>(GreedyPolicy{}, q, rng, n);
  CHECK(counts[0] == 0);
  CHECK(counts[3] == 0);
  const std::array<int, 3> tied{counts[1], counts[2], counts[4]};
  CHECK(chi_square(tied, {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, n) < kChi2Df2);  // 2 df
}

TEST_CASE("greedy with all Q = 0 (Theta = 0) is uniform over all actions (Section 4.4)") {
  const ActionValues<5> q = ActionValues<5>::Zero();
  Rng rng(505);
  const int n = 50000;
  const auto counts = frequencies<5>(GreedyPolicy{}, q, rng, n);
  CHECK(chi_square(counts, {0.2, 0.2, 0.2, 0.2, 0.2}, n) < kChi2Df4);  // 4 df
}

TEST_CASE("greedy tie rule: k = uniform_below(count), the k-th maximum in index order") {
  const ActionValues<5> q(1.0, 3.0, 3.0, 0.0, 3.0);
  const std::array<int, 3> maxima{1, 2, 4};
  Rng rng(606);
  for (int i = 0; i < 500; ++i) {
    Rng copy = rng;
    const auto k = embevo::uniform_below(copy, 3);
    REQUIRE(embevo::greedy_action(q, rng) == maxima[k]);
    REQUIRE(rng == copy);
  }
}

TEST_CASE("tau below the greedy threshold (0.001, Section 3.5) is greedy; at or above it is softmax") {
  // Q = (0, 1e-5). Softmax at τ = 0.0011: P(0) = 1/(1 + exp(1e-5/0.0011)) = 1/(1 + exp(0.00909)) = 0.49773, so
  // the lower action is picked about half the time; at τ = 0.0009 (< 0.001) the choice is greedy: always 1.
  const ActionValues<2> q(0.0, 1e-5);
  const int n = 10000;

  const BoltzmannPolicy below(0.0009);
  CHECK(below.greedy_threshold() == 0.001);
  CHECK(below.is_greedy());
  Rng rng(707);
  const auto greedy_counts = frequencies<2>(below, q, rng, n);
  CHECK(greedy_counts[0] == 0);

  const BoltzmannPolicy above(0.0011);
  CHECK_FALSE(above.is_greedy());
  const auto soft_counts = frequencies<2>(above, q, rng, n);
  // Binomial sd = sqrt(10000 * 0.4977 * 0.5023) = 50; allow 4 sd.
  CHECK(std::abs(soft_counts[0] - 0.49773 * n) < 200.0);

  // The threshold is strict ("less than 0.001"): τ = 0.001 is still softmax.
  const BoltzmannPolicy at(0.001);
  CHECK_FALSE(at.is_greedy());
  const auto at_counts = frequencies<2>(at, q, rng, n);
  CHECK(at_counts[0] > 4000);

  // τ = 0 (the median τ after generation 194, Section 4.4) is greedy, with no division by zero.
  const BoltzmannPolicy zero(0.0);
  CHECK(zero.is_greedy());
  CHECK(frequencies<2>(zero, q, rng, 100)[1] == 100);

  // The threshold is a parameter.
  const BoltzmannPolicy custom(0.005, 0.01);
  CHECK(custom.is_greedy());
  CHECK(frequencies<2>(custom, q, rng, 100)[1] == 100);
}

TEST_CASE("greedy regime of the Boltzmann policy breaks ties at random") {
  const BoltzmannPolicy policy(0.0);
  const ActionValues<3> q(0.0, 0.0, 0.0);
  Rng rng(808);
  const int n = 30000;
  const auto counts = frequencies<3>(policy, q, rng, n);
  CHECK(chi_square(counts, {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, n) < kChi2Df2);
}

TEST_CASE("epsilon-greedy frequencies (chi-square, fixed seed)") {
  const int n = 60000;
  Rng rng(909);
  SECTION("unique maximum: P(greedy) = 1 - eps + eps/N") {
    // ε = 0.3, N = 3, greedy action 1: P = (0.1, 0.7 + 0.1, 0.1).
    const ActionValues<3> q(0.0, 1.0, 0.5);
    const auto counts = frequencies<3>(EpsilonGreedyPolicy(0.3), q, rng, n);
    CHECK(chi_square(counts, {0.1, 0.8, 0.1}, n) < kChi2Df2);
  }
  SECTION("tied maxima share the greedy probability") {
    // ε = 0.3, maxima 0 and 1: P(0) = P(1) = 0.7/2 + 0.1 = 0.45, P(2) = 0.1.
    const ActionValues<3> q(2.0, 2.0, 0.0);
    const auto counts = frequencies<3>(EpsilonGreedyPolicy(0.3), q, rng, n);
    CHECK(chi_square(counts, {0.45, 0.45, 0.1}, n) < kChi2Df2);
  }
  SECTION("eps = 0 is greedy, eps = 1 is uniform") {
    const ActionValues<3> q(0.0, 1.0, 0.5);
    CHECK(frequencies<3>(EpsilonGreedyPolicy(0.0), q, rng, 1000)[1] == 1000);
    const auto counts = frequencies<3>(EpsilonGreedyPolicy(1.0), q, rng, n);
    CHECK(chi_square(counts, {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}, n) < kChi2Df2);
  }
}

TEST_CASE("epsilon-greedy draw rule: u = uniform01; u < eps gives uniform_below(N)") {
  const ActionValues<4> q(0.0, 0.0, 5.0, 1.0);
  const EpsilonGreedyPolicy policy(0.25);
  Rng rng(1010);
  for (int i = 0; i < 1000; ++i) {
    Rng copy = rng;
    const double u = embevo::uniform01(copy);
    const int expected = u < 0.25 ? static_cast<int>(embevo::uniform_below(copy, 4)) : 2;
    REQUIRE(policy.select(q, rng) == expected);
    REQUIRE(rng == copy);
  }
}

TEST_CASE("invalid policy parameters are rejected with a message naming them") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(BoltzmannPolicy(-0.1), std::invalid_argument);
  CHECK_THROWS_WITH(BoltzmannPolicy(-0.1), Catch::Contains("tau"));
  CHECK_THROWS_WITH(BoltzmannPolicy(nan), Catch::Contains("tau"));
  CHECK_THROWS_WITH(BoltzmannPolicy(inf), Catch::Contains("tau"));
  CHECK_THROWS_WITH(BoltzmannPolicy(0.5, 0.0), Catch::Contains("greedy_threshold"));
  CHECK_THROWS_WITH(BoltzmannPolicy(0.5, -1.0), Catch::Contains("greedy_threshold"));
  CHECK_THROWS_WITH(BoltzmannPolicy(0.5, nan), Catch::Contains("greedy_threshold"));
  CHECK_THROWS_WITH(EpsilonGreedyPolicy(-0.01), Catch::Contains("epsilon"));
  CHECK_THROWS_WITH(EpsilonGreedyPolicy(1.01), Catch::Contains("epsilon"));
  CHECK_THROWS_WITH(EpsilonGreedyPolicy(nan), Catch::Contains("epsilon"));
  CHECK_THROWS_AS(EpsilonGreedyPolicy(2.0), std::invalid_argument);

  BoltzmannPolicy policy(0.4);
  CHECK_THROWS_AS(policy.set_tau(-1.0), std::invalid_argument);
  CHECK(policy.tau() == 0.4);  // unchanged by the rejected value
  policy.set_tau(0.0);
  CHECK(policy.tau() == 0.0);
  EpsilonGreedyPolicy eps(0.2);
  CHECK_THROWS_AS(eps.set_epsilon(-0.5), std::invalid_argument);
  CHECK(eps.epsilon() == 0.2);
}

TEST_CASE("default Boltzmann policy: tau = 1, greedy threshold 0.001") {
  const BoltzmannPolicy policy;
  CHECK(policy.tau() == 1.0);
  CHECK(policy.greedy_threshold() == 0.001);
  CHECK(embevo::kDefaultGreedyThreshold == 0.001);
}

static_assert(embevo::MaskedActionPolicy<BoltzmannPolicy, 5>);
static_assert(embevo::MaskedActionPolicy<GreedyPolicy, 7>);
static_assert(embevo::MaskedActionPolicy<EpsilonGreedyPolicy, 3>);

TEST_CASE("masked greedy: the maximum among the allowed actions, ties among them only") {
  // Action 1 is the global maximum but disabled: 2 and 4 (3.0 each) tie among the allowed ones.
  const ActionValues<5> q(1.0, 9.0, 3.0, 0.0, 3.0);
  const embevo::ActionMask allowed = 0b11101;  // actions 0, 2, 3, 4
  Rng rng(707);
  const int n = 30000;
  std::array<int, 5> counts{};
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(embevo::greedy_action(q, rng, allowed))];
  CHECK(counts[1] == 0);
  CHECK(counts[0] == 0);
  CHECK(counts[3] == 0);
  const std::array<int, 2> tied{counts[2], counts[4]};
  CHECK(chi_square(tied, {0.5, 0.5}, n) < 10.828);  // 1 df, 0.001 quantile
  // A unique allowed maximum is returned without a draw, even below a disabled one.
  const Rng before = rng;
  CHECK(GreedyPolicy{}.select(ActionValues<3>(5.0, 1.0, 2.0), rng, embevo::ActionMask{0b110}) == 2);
  CHECK(rng == before);
  // Every bit set: the same choice and the same draws as the unmasked rule.
  Rng a(808);
  Rng b(808);
  const ActionValues<5> ties = ActionValues<5>::Zero();
  for (int i = 0; i < 200; ++i) {
    REQUIRE(embevo::greedy_action(ties, a, embevo::all_actions) == embevo::greedy_action(ties, b));
  }
  CHECK(a == b);
}

TEST_CASE("masked softmax: Eq. 6 renormalized over the allowed actions (chi-square, fixed seed)") {
  // tau = 1, q = (0, ln 2, ln 3) with action 2 disabled: P = (1, 2) / 3 over actions 0 and 1.
  const ActionValues<3> q(0.0, std::log(2.0), std::log(3.0));
  const BoltzmannPolicy policy(1.0);
  Rng rng(909);
  const int n = 60000;
  std::array<int, 3> counts{};
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(policy.select(q, rng, embevo::ActionMask{0b011}))];
  CHECK(counts[2] == 0);
  const std::array<int, 2> allowed{counts[0], counts[1]};
  CHECK(chi_square(allowed, {1.0 / 3.0, 2.0 / 3.0}, n) < 10.828);
  // Every bit set draws exactly as the unmasked policy.
  Rng a(910);
  Rng b(910);
  for (int i = 0; i < 500; ++i) REQUIRE(policy.select(q, a, embevo::all_actions) == policy.select(q, b));
  // Greedy regime (tau below the threshold): greedy among the allowed.
  const BoltzmannPolicy cold(0.0);
  CHECK(cold.select(q, rng, embevo::ActionMask{0b011}) == 1);
}

TEST_CASE("masked epsilon-greedy: the random action is uniform over the allowed ones") {
  // eps = 1: always random; allowed {0, 3} of 4: each 1/2.
  const EpsilonGreedyPolicy policy(1.0);
  const ActionValues<4> q(0.0, 5.0, 1.0, 0.0);
  Rng rng(911);
  const int n = 40000;
  std::array<int, 4> counts{};
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(policy.select(q, rng, embevo::ActionMask{0b1001}))];
  CHECK(counts[1] == 0);
  CHECK(counts[2] == 0);
  CHECK(chi_square(std::array<int, 2>{counts[0], counts[3]}, {0.5, 0.5}, n) < 10.828);
}

TEST_CASE("softmax at extreme ranges: a spread of Q beyond DBL_MAX does not overflow (issue 11, item 10)") {
  // Q = (1e308, -1e308), tau = 1e308: the exponent of action 1 is -2e308 / 1e308 = -2, so P = (1, e^-2) / (1 + e^-2)
  // = (0.880797, 0.119203). q_1 - q_0 = -2e308 overflows a double; the halved difference does not.
  const ActionValues<2> q(1e308, -1e308);
  const double p1 = std::exp(-2.0) / (1.0 + std::exp(-2.0));
  const auto p = embevo::softmax_probabilities(q, 1e308);
  CHECK(p[0] == Approx(1.0 - p1).epsilon(1e-15));
  CHECK(p[1] == Approx(p1).epsilon(1e-14));
  const auto portable = embevo::softmax_probabilities<embevo::PortableMath>(q, 1e308);
  CHECK(portable[1] == Approx(p1).epsilon(1e-14));
  // select samples it: n = 40000, sd = sqrt(n p (1-p)) = 64.8, 4 sd.
  for (const bool use_portable : {false, true}) {
    Rng rng(1201);
    const int n = 40000;
    int ones = 0;
    for (int i = 0; i < n; ++i) {
      const int a = use_portable ? embevo::PortableBoltzmannPolicy(1e308).select(q, rng)
                                 : BoltzmannPolicy(1e308).select(q, rng);
      ones += a;
    }
    CHECK(std::abs(ones - p1 * n) < 260.0);
  }
  // The masked form too; and DBL_MAX against -DBL_MAX with tau = 1 gives P = (1, 0) without NaN.
  CHECK(BoltzmannPolicy(1e308).probabilities(q, embevo::ActionMask{0b11})[1] == Approx(p1).epsilon(1e-14));
  const auto extreme = embevo::softmax_probabilities(ActionValues<2>(DBL_MAX, -DBL_MAX), 1.0);
  CHECK(extreme[0] == 1.0);
  CHECK(extreme[1] == 0.0);
}

TEST_CASE("softmax_probabilities follows the greedy threshold, as select does (issue 11, item 10)") {
  // 0 < tau < 0.001: select is greedy, so the distribution is the greedy one (ties shared), not Eq. 6.
  const ActionValues<3> q(0.0, 1e-5, 1e-5);
  const auto p = embevo::softmax_probabilities(q, 0.0005);
  CHECK(p[0] == 0.0);
  CHECK(p[1] == 0.5);
  CHECK(p[2] == 0.5);
  CHECK(embevo::softmax_probabilities(q, 0.0)[1] == 0.5);  // tau = 0 is allowed and greedy
  // A custom threshold; at tau = threshold it is Eq. 6 again.
  CHECK(embevo::softmax_probabilities(q, 0.005, 0.01)[0] == 0.0);
  const auto soft = embevo::softmax_probabilities(q, 0.001);
  CHECK(soft[0] == Approx(1.0 / (1.0 + 2.0 * std::exp(0.01))).epsilon(1e-12));
  // The policy's own distribution uses its own threshold.
  CHECK(BoltzmannPolicy(0.005, 0.01).probabilities(q)[0] == 0.0);
  CHECK(BoltzmannPolicy(0.005).probabilities(q)[0] > 0.3);
}

namespace {

// Chi-square of select's frequencies against action_probabilities, over the actions of positive probability (the
// others must never be chosen); returns the statistic and the degrees of freedom.
template <int N, class Policy>
std::pair<double, int> check_against_probabilities(const Policy& policy, const ActionValues<N>& q,
                                                   embevo::ActionMask allowed, std::uint64_t seed, int n) {
  const ActionValues<N> p = embevo::action_probabilities(policy, q, allowed);
  REQUIRE(p.sum() == Approx(1.0).epsilon(1e-12));
  Rng rng(seed);
  std::array<int, N> counts{};
  for (int i = 0; i < n; ++i) {
    const int a = allowed == embevo::all_actions ? policy.select(q, rng) : policy.select(q, rng, allowed);
    ++counts[static_cast<std::size_t>(a)];
  }
  double chi2 = 0.0;
  int cells = 0;
  for (int a = 0; a < N; ++a) {
    if (p[a] == 0.0) {
      REQUIRE(counts[static_cast<std::size_t>(a)] == 0);
      continue;
    }
    const double expected = p[a] * n;
    chi2 += (counts[static_cast<std::size_t>(a)] - expected) * (counts[static_cast<std::size_t>(a)] - expected) /
            expected;
    ++cells;
  }
  return {chi2, cells - 1};
}

// Upper 0.001 quantiles of chi-square with 0 .. 6 degrees of freedom (0: a single cell, the statistic is 0).
constexpr double kChi2Critical[7] = {1e-9, 10.828, 13.816, 16.266, 18.467, 20.515, 22.458};

}  // namespace

TEST_CASE("action_probabilities is the distribution select samples, for every policy, with and without masks") {
  const ActionValues<5> q(0.3, 1.0, 1.0, -0.5, 0.7);  // a tie at the maximum (actions 1 and 2)
  const embevo::ActionMask masks[] = {embevo::all_actions, embevo::ActionMask{0b11101}, embevo::ActionMask{0b11001},
                                      embevo::ActionMask{0b00100}};
  std::uint64_t seed = 1300;
  for (const embevo::ActionMask mask : masks) {
    INFO("mask " << mask);
    for (const double tau : {0.0, 0.0005, 0.001, 0.3, 2.0}) {
      INFO("tau " << tau);
      const auto [chi2, df] = check_against_probabilities(BoltzmannPolicy(tau), q, mask, ++seed, 30000);
      CHECK(chi2 < kChi2Critical[df]);
      const auto [chi2p, dfp] =
          check_against_probabilities(embevo::PortableBoltzmannPolicy(tau), q, mask, ++seed, 30000);
      CHECK(chi2p < kChi2Critical[dfp]);
    }
    for (const double eps : {0.0, 0.1, 1.0}) {
      INFO("epsilon " << eps);
      const auto [chi2, df] = check_against_probabilities(EpsilonGreedyPolicy(eps), q, mask, ++seed, 30000);
      CHECK(chi2 < kChi2Critical[df]);
    }
    const auto [chi2, df] = check_against_probabilities(GreedyPolicy{}, q, mask, ++seed, 30000);
    CHECK(chi2 < kChi2Critical[df]);
  }
  // Hand values: greedy over the tie {1, 2}; epsilon-greedy with eps = 0.1 over all 5: 0.02 + 0.9 * 0.5 on 1, 2.
  const auto g = embevo::action_probabilities(GreedyPolicy{}, q);
  CHECK(g[1] == 0.5);
  CHECK(g[2] == 0.5);
  CHECK(g[0] == 0.0);
  const auto e = embevo::action_probabilities(EpsilonGreedyPolicy(0.1), q);
  CHECK(e[1] == Approx(0.02 + 0.45).epsilon(1e-15));
  CHECK(e[3] == Approx(0.02).epsilon(1e-15));
  // With action 2 masked out, the greedy maximum is action 1 alone.
  CHECK(embevo::action_probabilities(GreedyPolicy{}, q, embevo::ActionMask{0b11011})[1] == 1.0);
}

TEST_CASE("PortableBoltzmannPolicy: Eq. 6 with the portable exp, the same draw rule") {
  // P = 1/6, 2/6, 3/6 as in the hand-computed case; the draw rule replayed on a copy of the engine.
  const ActionValues<3> q(0.0, 0.5 * std::log(2.0), 0.5 * std::log(3.0));
  const embevo::PortableBoltzmannPolicy policy(0.5);
  const auto p = policy.probabilities(q);
  CHECK(p[0] == Approx(1.0 / 6.0).epsilon(1e-12));
  CHECK(p[2] == Approx(3.0 / 6.0).epsilon(1e-12));
  Rng rng(1401);
  for (int i = 0; i < 2000; ++i) {
    Rng copy = rng;
    const double u = embevo::uniform01(copy);
    const int a = policy.select(q, rng);
    REQUIRE(rng == copy);
    if (std::abs(u - 1.0 / 6.0) < 1e-12 || std::abs(u - 0.5) < 1e-12) continue;
    REQUIRE(a == (u < 1.0 / 6.0 ? 0 : (u < 0.5 ? 1 : 2)));
  }
  static_assert(embevo::ActionPolicy<embevo::PortableBoltzmannPolicy, 7>);
  static_assert(embevo::MaskedActionPolicy<embevo::PortableBoltzmannPolicy, 7>);
  static_assert(embevo::PolicyWithProbabilities<embevo::PortableBoltzmannPolicy, 7>);
  static_assert(embevo::PolicyWithProbabilities<GreedyPolicy, 3>);
}
