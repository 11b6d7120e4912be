// Action selection for the Sarsa learning modules (Elfwing et al. 2011, Section 2.3.1):
//  - Boltzmann softmax, Eq. 6: P(a|s) = exp(Q(s,a)/τ) / Σ_b exp(Q(s,b)/τ), evaluated as exp((Q(s,a) − max_b Q)/τ)
//    so that no exponent is positive (no overflow; a spread of Q beyond DBL_MAX is halved first); greedy when
//    τ < 0.001 (Section 3.5). The exponential comes from a MathBackend: BoltzmannPolicy uses DefaultMath,
//    PortableBoltzmannPolicy embevo::math's portable exp (the same bits on every platform, docs/math.md).
//  - greedy, argmax_a Q(s,a), with exact ties broken uniformly at random: with Θ = 0 a greedy agent picks at
//    random among the untried actions (Section 4.4).
//  - ε-greedy (Section 2.3.1), for comparison: a uniformly random action with probability ε, else greedy.
// Every policy draws only through embevo::uniform01 / embevo::uniform_below, in a documented order, so a seed
// reproduces the choices exactly (docs/action_selection.md). Every policy also returns the distribution its select
// samples (probabilities(q[, allowed]); action_probabilities). Nothing here allocates.
#pragma once

#include <embevo/math/backend.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <Eigen/Core>

#include <bit>
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace embevo {

// The action values Q_s of one state (Algorithm 3, lines 6 and 18), one entry per action.
template <int N>
using ActionValues = Eigen::Matrix<double, N, 1>;

// Section 3.5: "If τ was evolved to become less than 0.001, then the action selection was considered to be
// greedy".
inline constexpr double kDefaultGreedyThreshold = 0.001;

// A policy maps the action values of the current state to an action index in [0, N). It may draw from the
// engine; it may keep state (select is called on a non-const policy), but the library's policies do not.
template <class P, int N>
concept ActionPolicy = requires(P& policy, const ActionValues<N>& q, Rng& rng) {
  { policy.select(q, rng) } -> std::convertible_to<int>;
};

// The actions a policy may choose from: bit a set = action a allowed (at most 64 actions). Used when a task
// disables an action for a while (the survival task's reading in which an agent in its post-mating cooldown
// runs its mating module without the mating action, docs/MODEL.md).
using ActionMask = std::uint64_t;
inline constexpr ActionMask all_actions = ~ActionMask{0};

// A policy that can also choose among a subset of the actions: select(q, rng, allowed) never returns an action
// whose bit is clear, and with every bit set it returns what select(q, rng) returns, drawing the same.
template <class P, int N>
concept MaskedActionPolicy = ActionPolicy<P, N> && requires(P& policy, const ActionValues<N>& q, Rng& rng,
                                                           ActionMask allowed) {
  { policy.select(q, rng, allowed) } -> std::convertible_to<int>;
};

// Whether action a is allowed by the mask.
[[nodiscard]] constexpr bool allowed_action(ActionMask allowed, int a) noexcept {
  return ((allowed >> static_cast<unsigned>(a)) & 1U) != 0;
}

// The mask restricted to the first N actions (the actions that exist).
template <int N>
[[nodiscard]] constexpr ActionMask existing_actions(ActionMask allowed) noexcept {
  static_assert(N > 0 && N <= 64, "ActionMask covers at most 64 actions");
  return N == 64 ? allowed : allowed & ((ActionMask{1} << static_cast<unsigned>(N)) - 1);
}

namespace detail {

template <int N>
[[nodiscard]] bool all_finite(const ActionValues<N>& q) noexcept {
  for (int a = 0; a < N; ++a) {
    if (!std::isfinite(q[a])) return false;
  }
  return true;
}

// (q_a − q_max) / τ, the exponent of Eq. 6's weight relative to the maximum (<= 0). When the spread of Q exceeds
// DBL_MAX the difference overflows to −inf; halving both terms and τ then gives the same quotient without overflow
// (halving is exact above the subnormals), so only that rare case takes the second formula and every other result
// keeps its bits.
[[nodiscard]] inline double softmax_exponent(double q_a, double q_max, double tau) noexcept {
  const double difference = q_a - q_max;
  if (difference == -std::numeric_limits<double>::infinity()) return (0.5 * q_a - 0.5 * q_max) / (0.5 * tau);
  return difference / tau;
}

}  // namespace detail

// argmax_a q(a) over the allowed actions (at least one; by default all). Ties are exact equalities of the
// largest value. Draw rule: if the maximum is unique, nothing is drawn; otherwise, with `count` maxima,
// k = uniform_below(rng, count) and the k-th maximum in increasing action index is returned (k = 0 is the
// lowest index).
template <int N, RandomEngine64 G>
  requires(N > 0)
[[nodiscard]] int greedy_action(const ActionValues<N>& q, G& rng, ActionMask allowed = all_actions) noexcept {
  assert(detail::all_finite(q) && "greedy_action: non-finite Q-value");
  assert(existing_actions<N>(allowed) != 0 && "greedy_action: no action allowed");
  int best_index = -1;
  double best = 0.0;
  int count = 0;
  for (int a = 0; a < N; ++a) {
    if (!allowed_action(allowed, a)) continue;
    if (best_index < 0 || q[a] > best) {
      best = q[a];
      best_index = a;
      count = 1;
    } else if (q[a] == best) {
      ++count;
    }
  }
  if (count == 1) return best_index;
  auto k = uniform_below(rng, static_cast<std::uint64_t>(count));
  for (int a = best_index;; ++a) {
    if (allowed_action(allowed, a) && q[a] == best) {
      if (k == 0) return a;
      --k;
    }
  }
}

// The distribution greedy_action samples: 1/count on each of the `count` allowed maxima, 0 elsewhere.
template <int N>
  requires(N > 0)
[[nodiscard]] ActionValues<N> greedy_probabilities(const ActionValues<N>& q,
                                                   ActionMask allowed = all_actions) noexcept {
  assert(detail::all_finite(q) && "greedy_probabilities: non-finite Q-value");
  assert(existing_actions<N>(allowed) != 0 && "greedy_probabilities: no action allowed");
  int best_index = -1;
  for (int a = 0; a < N; ++a) {
    if (allowed_action(allowed, a) && (best_index < 0 || q[a] > q[best_index])) best_index = a;
  }
  ActionValues<N> p = ActionValues<N>::Zero();
  int count = 0;
  for (int a = 0; a < N; ++a) {
    if (allowed_action(allowed, a) && q[a] == q[best_index]) {
      p[a] = 1.0;
      ++count;
    }
  }
  return p / static_cast<double>(count);
}

// Eq. 6 over the allowed actions, as BasicBoltzmannPolicy<Math>::select samples it: greedy_probabilities when
// tau < greedy_threshold (Section 3.5), else w_a / Σ_b w_b with the weights of select (w = 0 for the actions not
// allowed). tau >= 0, greedy_threshold > 0.
template <class Math = DefaultMath, int N>
  requires(N > 0 && MathBackend<Math>)
[[nodiscard]] ActionValues<N> softmax_probabilities(const ActionValues<N>& q, double tau,
                                                    double greedy_threshold = kDefaultGreedyThreshold,
                                                    ActionMask allowed = all_actions) noexcept {
  assert(tau >= 0.0 && greedy_threshold > 0.0 && "softmax_probabilities: tau >= 0 and greedy_threshold > 0");
  assert(detail::all_finite(q) && "softmax_probabilities: non-finite Q-value");
  assert(existing_actions<N>(allowed) != 0 && "softmax_probabilities: no action allowed");
  if (tau < greedy_threshold) return greedy_probabilities(q, allowed);
  int arg_max = -1;
  for (int a = 0; a < N; ++a) {
    if (allowed_action(allowed, a) && (arg_max < 0 || q[a] > q[arg_max])) arg_max = a;
  }
  ActionValues<N> weight;
  for (int a = 0; a < N; ++a) {
    weight[a] = allowed_action(allowed, a) ? Math::exp(detail::softmax_exponent(q[a], q[arg_max], tau)) : 0.0;
  }
  return weight / weight.sum();  // the maximum has weight 1
}

// Always the greedy action (random among exact ties, see greedy_action).
struct GreedyPolicy {
  template <int N, RandomEngine64 G>
    requires(N > 0)
  [[nodiscard]] int select(const ActionValues<N>& q, G& rng) const noexcept {
    return greedy_action(q, rng);
  }
  template <int N, RandomEngine64 G>
    requires(N > 0)
  [[nodiscard]] int select(const ActionValues<N>& q, G& rng, ActionMask allowed) const noexcept {
    return greedy_action(q, rng, allowed);
  }
  // The distribution select samples (uniform over the allowed maxima).
  template <int N>
    requires(N > 0)
  [[nodiscard]] ActionValues<N> probabilities(const ActionValues<N>& q,
                                              ActionMask allowed = all_actions) const noexcept {
    return greedy_probabilities(q, allowed);
  }
};

// Softmax action selection with temperature τ (Eq. 6); greedy when τ < greedy_threshold (Section 3.5).
// Draw rule for softmax: one u = uniform01(rng); with the unnormalized weights w_a = exp((q_a − max q)/τ) and
// W = w_0 + ... + w_{N-1} (summed in index order), the action is the lowest a with u·W < w_0 + ... + w_a.
// In the greedy regime the draw rule is greedy_action's. Math supplies exp (BoltzmannPolicy: DefaultMath, the C
// library's until the survival task moves; PortableBoltzmannPolicy: embevo::math, whose weights are computed in
// one loop that the compiler may vectorize, docs/math.md).
template <class Math>
  requires MathBackend<Math>
class BasicBoltzmannPolicy {
 public:
  using math_backend = Math;

  BasicBoltzmannPolicy() noexcept = default;  // τ = 1, threshold 0.001

  // tau: the temperature, >= 0 (the evolution enforces only the lower limit 0, Section 3.5).
  // greedy_threshold: τ below it means greedy selection; > 0, so τ = 0 is always greedy.
  explicit BasicBoltzmannPolicy(double tau, double greedy_threshold = kDefaultGreedyThreshold) {
    set_greedy_threshold(greedy_threshold);
    set_tau(tau);
  }

  void set_tau(double tau) {
    if (!(std::isfinite(tau) && tau >= 0.0)) {
      throw std::invalid_argument("BoltzmannPolicy: tau must be a finite number >= 0");
    }
    tau_ = tau;
  }

  void set_greedy_threshold(double greedy_threshold) {
    if (!(std::isfinite(greedy_threshold) && greedy_threshold > 0.0)) {
      throw std::invalid_argument("BoltzmannPolicy: greedy_threshold must be a finite number > 0");
    }
    greedy_threshold_ = greedy_threshold;
  }

  [[nodiscard]] double tau() const noexcept { return tau_; }
  [[nodiscard]] double greedy_threshold() const noexcept { return greedy_threshold_; }
  [[nodiscard]] bool is_greedy() const noexcept { return tau_ < greedy_threshold_; }

  template <int N, RandomEngine64 G>
    requires(N > 0)
  [[nodiscard]] int select(const ActionValues<N>& q, G& rng) const noexcept {
    if (is_greedy()) return greedy_action(q, rng);
    assert(detail::all_finite(q) && "BoltzmannPolicy::select: non-finite Q-value");
    int arg_max = 0;
    for (int a = 1; a < N; ++a) {
      if (q[a] > q[arg_max]) arg_max = a;
    }
    const double q_max = q[arg_max];
    ActionValues<N> weight;
    if constexpr (Math::portable) {
      // exp(0) = 1 exactly here too; one call per action, in a loop without branches (vectorizable).
      for (int a = 0; a < N; ++a) weight[a] = detail::softmax_exponent(q[a], q_max, tau_);
      for (int a = 0; a < N; ++a) weight[a] = Math::exp(weight[a]);
    } else {
      for (int a = 0; a < N; ++a) {
        // exp(0) = 1 exactly (C Annex F): the maximum's weight, and that of any action tied with it, needs no call.
        const double exponent = detail::softmax_exponent(q[a], q_max, tau_);
        weight[a] = exponent == 0.0 ? 1.0 : Math::exp(exponent);
      }
    }
    return sample(weight, uniform01(rng), arg_max);
  }

  // Eq. 6 over the allowed actions only (the others have probability 0), with the same draw rule; greedy among
  // the allowed ones when τ < greedy_threshold.
  template <int N, RandomEngine64 G>
    requires(N > 0)
  [[nodiscard]] int select(const ActionValues<N>& q, G& rng, ActionMask allowed) const noexcept {
    if (is_greedy()) return greedy_action(q, rng, allowed);
    assert(detail::all_finite(q) && "BoltzmannPolicy::select: non-finite Q-value");
    assert(existing_actions<N>(allowed) != 0 && "BoltzmannPolicy::select: no action allowed");
    int arg_max = -1;
    for (int a = 0; a < N; ++a) {
      if (allowed_action(allowed, a) && (arg_max < 0 || q[a] > q[arg_max])) arg_max = a;
    }
    const double q_max = q[arg_max];
    ActionValues<N> weight;
    for (int a = 0; a < N; ++a) {
      const double exponent = detail::softmax_exponent(q[a], q_max, tau_);
      weight[a] = !allowed_action(allowed, a) ? 0.0 : exponent == 0.0 ? 1.0 : Math::exp(exponent);
    }
    return sample(weight, uniform01(rng), arg_max);
  }

  // The distribution select samples: softmax_probabilities<Math>(q, tau, greedy_threshold, allowed).
  template <int N>
    requires(N > 0)
  [[nodiscard]] ActionValues<N> probabilities(const ActionValues<N>& q,
                                              ActionMask allowed = all_actions) const noexcept {
    return softmax_probabilities<Math>(q, tau_, greedy_threshold_, allowed);
  }

 private:
  // The lowest a with u·W < w_0 + ... + w_a, W accumulated in the same order, so that u·W < W = the last cumulative.
  template <int N>
  [[nodiscard]] static int sample(const ActionValues<N>& weight, double u, int arg_max) noexcept {
    double total = 0.0;
    for (int a = 0; a < N; ++a) total += weight[a];
    const double target = u * total;
    double cumulative = 0.0;
    for (int a = 0; a < N; ++a) {
      cumulative += weight[a];
      if (target < cumulative) return a;  // never an action of weight 0: its cumulative equals the previous one
    }
    return arg_max;  // not reached (u < 1 gives u·W < W); a safe answer all the same
  }

  double tau_ = 1.0;
  double greedy_threshold_ = kDefaultGreedyThreshold;
};

// The paper's softmax policy with DefaultMath's exp (today the C library's: the survival task's outputs).
using BoltzmannPolicy = BasicBoltzmannPolicy<DefaultMath>;
// The same with embevo::math's exp: the same choices on every platform and compiler.
using PortableBoltzmannPolicy = BasicBoltzmannPolicy<PortableMath>;

// ε-greedy (Section 2.3.1). Draw rule: one u = uniform01(rng); if u < ε the action is uniform_below(rng, N)
// (any action, the greedy one included), else greedy_action's rule follows.
class EpsilonGreedyPolicy {
 public:
  // epsilon: probability of a uniformly random action, in [0, 1].
  explicit EpsilonGreedyPolicy(double epsilon) { set_epsilon(epsilon); }

  void set_epsilon(double epsilon) {
    if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
      throw std::invalid_argument("EpsilonGreedyPolicy: epsilon must be in [0, 1]");
    }
    epsilon_ = epsilon;
  }

  [[nodiscard]] double epsilon() const noexcept { return epsilon_; }

  template <int N, RandomEngine64 G>
    requires(N > 0)
  [[nodiscard]] int select(const ActionValues<N>& q, G& rng) const noexcept {
    if (bernoulli(rng, epsilon_)) return static_cast<int>(uniform_below(rng, static_cast<std::uint64_t>(N)));
    return greedy_action(q, rng);
  }

  // The same over the allowed actions: the random action is the k-th allowed one, k uniform over their count.
  template <int N, RandomEngine64 G>
    requires(N > 0)
  [[nodiscard]] int select(const ActionValues<N>& q, G& rng, ActionMask allowed) const noexcept {
    const ActionMask existing = existing_actions<N>(allowed);
    assert(existing != 0 && "EpsilonGreedyPolicy::select: no action allowed");
    if (bernoulli(rng, epsilon_)) {
      auto k = uniform_below(rng, static_cast<std::uint64_t>(std::popcount(existing)));
      for (int a = 0;; ++a) {
        if (!allowed_action(existing, a)) continue;
        if (k == 0) return a;
        --k;
      }
    }
    return greedy_action(q, rng, allowed);
  }

  // The distribution select samples: ε / |allowed| on every allowed action, plus (1 − ε) greedy_probabilities.
  template <int N>
    requires(N > 0)
  [[nodiscard]] ActionValues<N> probabilities(const ActionValues<N>& q,
                                              ActionMask allowed = all_actions) const noexcept {
    const ActionMask existing = existing_actions<N>(allowed);
    assert(existing != 0 && "EpsilonGreedyPolicy::probabilities: no action allowed");
    const double uniform = epsilon_ / static_cast<double>(std::popcount(existing));
    ActionValues<N> p = (1.0 - epsilon_) * greedy_probabilities(q, allowed);
    for (int a = 0; a < N; ++a) {
      if (allowed_action(existing, a)) p[a] += uniform;
    }
    return p;
  }

 private:
  double epsilon_ = 0.0;
};

// A policy that can state the distribution its select samples, for the allowed actions.
template <class P, int N>
concept PolicyWithProbabilities = ActionPolicy<P, N> && requires(const P& policy, const ActionValues<N>& q,
                                                                 ActionMask allowed) {
  { policy.probabilities(q, allowed) } -> std::convertible_to<ActionValues<N>>;
};

// P(select returns a) for every action a: the distribution that policy.select(q, rng) (or, with a mask,
// select(q, rng, allowed)) samples.
template <int N, class P>
  requires(N > 0 && PolicyWithProbabilities<P, N>)
[[nodiscard]] ActionValues<N> action_probabilities(const P& policy, const ActionValues<N>& q,
                                                   ActionMask allowed = all_actions) noexcept {
  return policy.probabilities(q, allowed);
}

}  // namespace embevo
