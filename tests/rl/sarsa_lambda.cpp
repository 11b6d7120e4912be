// The allocation probe replaces operator new and must come before Eigen.
#include <support/rl_allocation_probe.hpp>

#include <embevo/features/feature_state.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>
#include <embevo/rl/action_selection.hpp>
#include <embevo/rl/sarsa_lambda.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using embevo::ActionValues;
using embevo::LearningRates;
using embevo::Rng;
using embevo::SarsaLambda;
using embevo::TraceKind;

namespace {

// A random state of a tile-coder-like layout: 3 tilings of 4 tiles (features 0-11, one per tiling), or with
// probability 0.2 one of 3 special states (features 12-14, one feature alone).
embevo::ActiveFeatures<3> random_tile_state(Rng& rng) {
  embevo::ActiveFeatures<3> f;
  if (embevo::bernoulli(rng, 0.2)) {
    f.index[0] = 12 + static_cast<int>(embevo::uniform_below(rng, 3));
    f.count = 1;
  } else {
    for (std::size_t k = 0; k < 3; ++k) {
      f.index[k] = 4 * static_cast<int>(k) + static_cast<int>(embevo::uniform_below(rng, 4));
    }
    f.count = 3;
  }
  return f;
}

template <std::size_t T>
embevo::ActiveFeatures<T> features(std::initializer_list<int> indices) {
  embevo::ActiveFeatures<T> f;
  for (const int i : indices) f.index[static_cast<std::size_t>(f.count++)] = i;
  return f;
}

// Returns the actions of a fixed script, ignoring Q and drawing nothing, and records the Q_s it was shown.
struct ScriptedPolicy {
  std::vector<int> script;
  std::size_t next = 0;
  std::vector<double> last_q;

  template <int N, embevo::RandomEngine64 G>
  int select(const ActionValues<N>& q, G&) {
    last_q.assign(q.data(), q.data() + N);
    if (next >= script.size()) {  // a test bug; select() runs inside noexcept code, so no Catch2 exception
      std::fputs("ScriptedPolicy: script exhausted\n", stderr);
      std::abort();
    }
    return script[next++];
  }
};
static_assert(embevo::ActionPolicy<ScriptedPolicy, 3>);

// Algorithm 3 written out with dense matrices: line 8 and lines 21-23 loop over every feature and action.
// Line 23 is evaluated as Θ += (αδ/N_t)·e, the same rounding as the library.
template <int A, std::size_t T, class Policy>
class DenseSarsa {
 public:
  using Features = embevo::ActiveFeatures<T>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, A>;

  // cutoff: the opt-in trace cutoff, applied right after the decay of line 8 (0: Algorithm 3 as printed).
  DenseSarsa(int n, TraceKind kind, Policy policy, LearningRates rates, double cutoff = 0.0)
      : theta(Matrix::Zero(n, A)), e(Matrix::Zero(n, A)), kind_(kind), policy_(policy), rates_(rates),
        cutoff_(cutoff) {}

  template <class G>
  int begin_step(bool reinitialize, const Features& current, double phi, G& rng) {
    if (reinitialize) {
      e.setZero();
      s_ = current;
      phi_ = phi;
      a_ = policy_.select(q(s_), rng);
    }
    for (int i = 0; i < e.rows(); ++i)
      for (int b = 0; b < A; ++b) {
        e(i, b) = rates_.gamma * rates_.lambda * e(i, b);
        if (std::abs(e(i, b)) < cutoff_) e(i, b) = 0.0;
      }
    for (const int i : s_) {
      if (kind_ == TraceKind::accumulating) {
        e(i, a_) += 1.0;
      } else {
        e(i, a_) = 1.0;
        if (kind_ == TraceKind::replacing_with_clearing)
          for (int b = 0; b < A; ++b)
            if (b != a_) e(i, b) = 0.0;
      }
    }
    return a_;
  }

  template <class G>
  void end_step(double r, const Features& next, double phi_next, G& rng) {
    double delta = r - q(s_)[a_] - phi_;
    s_ = next;
    phi_ = phi_next;
    a_ = policy_.select(q(s_), rng);
    delta += rates_.gamma * (q(s_)[a_] + phi_);
    update(delta);
  }

  void end_episode(double r) { update(r - q(s_)[a_] - phi_); }

  [[nodiscard]] int action() const { return a_; }

  Matrix theta;
  Matrix e;

 private:
  ActionValues<A> q(const Features& s) const {
    ActionValues<A> v = ActionValues<A>::Zero();
    for (const int i : s) v += theta.row(i).transpose();
    return v;
  }
  void update(double delta) {
    const double c = rates_.alpha * delta / static_cast<double>(T);
    for (int i = 0; i < theta.rows(); ++i)
      for (int b = 0; b < A; ++b) theta(i, b) += c * e(i, b);
  }

  TraceKind kind_;
  Policy policy_;
  LearningRates rates_;
  double cutoff_;
  Features s_{};
  double phi_ = 0.0;
  int a_ = 0;
};

template <class Learner, class Reference>
double max_abs_difference(const Learner& learner, const Reference& reference) {
  double diff = 0.0;
  for (int i = 0; i < learner.num_features(); ++i) {
    for (int b = 0; b < Learner::num_actions; ++b) {
      diff = std::max(diff, std::abs(learner.theta(i, b) - reference.theta(i, b)));
      diff = std::max(diff, std::abs(learner.trace(i, b) - reference.e(i, b)));
    }
  }
  return diff;
}

constexpr double kExact = 1e-15;  // hand-computed values below are exact to a few ulps

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Hand-computed three-step sequence. 4 features, N_t = 2 tilings, 2 actions; α = 0.5, γ = 0.9, λ = 0.5
// (γλ = 0.45), Φ = 0. States s0 = {0, 2}, s1 = {1, 2} (they share feature 2). Scripted actions:
// a = 0 in s0, 1 in s1, 0 in s0, 1 in s1; rewards 1, 0, -1. Line 23 adds (αδ/N_t)·e = (δ/4)·e.
//
// Step 1 (begin_step(true, s0)): e ← 0; a = 0; e(0,0) = e(2,0) = 1.
//   end_step(1, s1): δ = 1 − (Θ(0,0)+Θ(2,0)) − 0 = 1; Q_s1 = (0, 0), a = 1; δ += 0.9·0 → 1.
//   Θ += 0.25·e: Θ(0,0) = Θ(2,0) = 0.25. (Same for all three trace kinds.)
// Step 2 (begin_step(false)): e ← 0.45e: e(0,0) = e(2,0) = 0.45; then for i ∈ {1,2}, a = 1: e(1,1) = e(2,1) = 1.
//   With clearing e(2,0) ← 0 (feature 2 revisited with another action); without clearing it stays 0.45.
//   end_step(0, s0): δ = 0 − (Θ(1,1)+Θ(2,1)) = 0; Q_s0 = Θ(0,·)+Θ(2,·) = (0.5, 0), a = 0; δ += 0.9·0.5 → 0.45.
//   Θ += 0.1125·e:
//     clearing:     Θ(0,0) = 0.25 + 0.1125·0.45 = 0.300625, Θ(2,0) = 0.25, Θ(1,1) = Θ(2,1) = 0.1125.
//     no clearing:  Θ(0,0) = Θ(2,0) = 0.300625,             Θ(1,1) = Θ(2,1) = 0.1125.
//     accumulating: same as no clearing (no pair was revisited yet).
// Step 3 (begin_step(false)): e ← 0.45e, then for i ∈ {0,2}, a = 0:
//     clearing:     e(0,0) = 1, e(2,0) = 1, e(2,1) ← 0, e(1,1) = 0.45.
//     no clearing:  e(0,0) = 1, e(2,0) = 1, e(1,1) = e(2,1) = 0.45.
//     accumulating: e(0,0) = e(2,0) = 0.2025 + 1 = 1.2025, e(1,1) = e(2,1) = 0.45.
//   end_step(−1, s1): δ = −1 − (Θ(0,0)+Θ(2,0)), Q_s1 = Θ(1,·)+Θ(2,·), a = 1, δ += 0.9·Q_s1(1):
//     clearing:     δ = −1 − 0.550625 = −1.550625; Q_s1 = (0.25, 0.225); δ = −1.550625 + 0.2025 = −1.348125;
//                   c = δ/4 = −0.33703125: Θ(0,0) = 0.300625 − 0.33703125 = −0.03640625,
//                   Θ(2,0) = 0.25 − 0.33703125 = −0.08703125, Θ(1,1) = 0.1125 − 0.33703125·0.45 = −0.0391640625,
//                   Θ(2,1) = 0.1125 (trace cleared).
//     no clearing:  δ = −1 − 0.60125 = −1.60125; Q_s1 = (0.300625, 0.225); δ = −1.39875; c = −0.3496875:
//                   Θ(0,0) = Θ(2,0) = 0.300625 − 0.3496875 = −0.0490625,
//                   Θ(1,1) = Θ(2,1) = 0.1125 − 0.3496875·0.45 = 0.1125 − 0.157359375 = −0.044859375.
//     accumulating: δ and c as without clearing; Θ(0,0) = Θ(2,0) = 0.300625 − 0.3496875·1.2025
//                   = 0.300625 − 0.42049921875 = −0.11987421875; Θ(1,1) = Θ(2,1) = −0.044859375.
// ---------------------------------------------------------------------------------------------------------

namespace {

using Small = SarsaLambda<2, 2, ScriptedPolicy>;

Small make_small(TraceKind kind) {
  Small learner(4, kind, ScriptedPolicy{{0, 1, 0, 1}, 0, {}});
  learner.set_rates({0.5, 0.9, 0.5});
  return learner;
}

void check_matrix(const Small& learner, bool theta, const std::array<std::array<double, 2>, 4>& expected) {
  for (int i = 0; i < 4; ++i) {
    for (int b = 0; b < 2; ++b) {
      INFO((theta ? "theta(" : "trace(") << i << ", " << b << ")");
      const double value = theta ? learner.theta(i, b) : learner.trace(i, b);
      CHECK(value == Approx(expected[static_cast<std::size_t>(i)][static_cast<std::size_t>(b)]).margin(kExact));
    }
  }
}

// Steps 1-2, which the three trace kinds share except for e(2,0) after step 2's begin_step.
void run_first_two_steps(Small& learner, double e20_after_step2) {
  Rng rng(1);
  const auto s0 = features<2>({0, 2});
  const auto s1 = features<2>({1, 2});
  CHECK(learner.begin_step(true, s0, 0.0, rng) == 0);
  check_matrix(learner, false, {{{1, 0}, {0, 0}, {1, 0}, {0, 0}}});
  learner.end_step(1.0, s1, 0.0, rng);
  CHECK(learner.action() == 1);
  check_matrix(learner, true, {{{0.25, 0}, {0, 0}, {0.25, 0}, {0, 0}}});

  CHECK(learner.begin_step(false, s0, 0.0, rng) == 1);
  check_matrix(learner, false, {{{0.45, 0}, {0, 1}, {e20_after_step2, 1}, {0, 0}}});
  learner.end_step(0.0, s0, 0.0, rng);
  CHECK(learner.action() == 0);
  REQUIRE(learner.policy().last_q.size() == 2);
  CHECK(learner.policy().last_q[0] == Approx(0.5).margin(kExact));  // Q_s0 before the update of line 23
  CHECK(learner.policy().last_q[1] == 0.0);
}

}  // namespace

TEST_CASE("Algorithm 3 by hand: replacing traces with clearing (the paper, Eq. 5)") {
  Small learner = make_small(TraceKind::replacing_with_clearing);
  run_first_two_steps(learner, 0.0);
  check_matrix(learner, true, {{{0.300625, 0}, {0, 0.1125}, {0.25, 0.1125}, {0, 0}}});

  Rng rng(1);
  CHECK(learner.begin_step(false, features<2>({0, 2}), 0.0, rng) == 0);
  check_matrix(learner, false, {{{1, 0}, {0, 0.45}, {1, 0}, {0, 0}}});
  learner.end_step(-1.0, features<2>({1, 2}), 0.0, rng);
  CHECK(learner.policy().last_q[0] == Approx(0.25).margin(kExact));
  CHECK(learner.policy().last_q[1] == Approx(0.225).margin(kExact));
  check_matrix(learner, true, {{{-0.03640625, 0}, {0, -0.0391640625}, {-0.08703125, 0.1125}, {0, 0}}});
}

TEST_CASE("Algorithm 3 by hand: replacing traces without clearing") {
  Small learner = make_small(TraceKind::replacing);
  run_first_two_steps(learner, 0.45);
  check_matrix(learner, true, {{{0.300625, 0}, {0, 0.1125}, {0.300625, 0.1125}, {0, 0}}});

  Rng rng(1);
  CHECK(learner.begin_step(false, features<2>({0, 2}), 0.0, rng) == 0);
  check_matrix(learner, false, {{{1, 0}, {0, 0.45}, {1, 0.45}, {0, 0}}});
  learner.end_step(-1.0, features<2>({1, 2}), 0.0, rng);
  CHECK(learner.policy().last_q[0] == Approx(0.300625).margin(kExact));
  CHECK(learner.policy().last_q[1] == Approx(0.225).margin(kExact));
  check_matrix(learner, true, {{{-0.0490625, 0}, {0, -0.044859375}, {-0.0490625, -0.044859375}, {0, 0}}});
}

TEST_CASE("Algorithm 3 by hand: accumulating traces") {
  Small learner = make_small(TraceKind::accumulating);
  run_first_two_steps(learner, 0.45);
  check_matrix(learner, true, {{{0.300625, 0}, {0, 0.1125}, {0.300625, 0.1125}, {0, 0}}});

  Rng rng(1);
  CHECK(learner.begin_step(false, features<2>({0, 2}), 0.0, rng) == 0);
  check_matrix(learner, false, {{{1.2025, 0}, {0, 0.45}, {1.2025, 0.45}, {0, 0}}});
  learner.end_step(-1.0, features<2>({1, 2}), 0.0, rng);
  check_matrix(learner, true,
               {{{-0.11987421875, 0}, {0, -0.044859375}, {-0.11987421875, -0.044859375}, {0, 0}}});
}

TEST_CASE("shaping: Phi(s) is subtracted on line 15 and gamma*Phi(s') added on line 20") {
  // r = 0 throughout, so only Φ drives learning. 4 features, N_t = 2, 2 actions, α = 0.4, γ = 0.5, λ = 0.
  // s0 = {0,1} with Φ = 0.2, s1 = {2,3} with Φ = 1.0. Scripted actions 0 (s0), 1 (s1), 0 (s0).
  Small learner(4, TraceKind::replacing_with_clearing, ScriptedPolicy{{0, 1, 0}, 0, {}});
  learner.set_rates({0.4, 0.5, 0.0});
  Rng rng(2);
  const auto s0 = features<2>({0, 1});
  const auto s1 = features<2>({2, 3});

  // Step 1: δ = 0 − 0 − Φ(s0) + γ(Q(s1,1) + Φ(s1)) = −0.2 + 0.5·(0 + 1.0) = 0.3; Θ(0,0) = Θ(1,0) = 0.4·0.3/2 = 0.06.
  learner.begin_step(true, s0, 0.2, rng);
  learner.end_step(0.0, s1, 1.0, rng);
  check_matrix(learner, true, {{{0.06, 0}, {0.06, 0}, {0, 0}, {0, 0}}});
  CHECK(learner.potential() == 1.0);

  // Step 2: λ = 0 empties the old rows; Φ(s1) = 1.0 stored by end_step is the Φ(s) of line 15:
  // δ = 0 − Q(s1,1) − 1.0 + 0.5·(Q(s0,0) + 0.2) = −1 + 0.5·(0.12 + 0.2) = −0.84;
  // Θ(2,1) = Θ(3,1) = 0.4·(−0.84)/2 = −0.168.
  learner.begin_step(false, s1, 999.0, rng);  // not re-initialized: the 999 is ignored
  CHECK(learner.active_trace_rows() == 2);
  learner.end_step(0.0, s0, 0.2, rng);
  check_matrix(learner, true, {{{0.06, 0}, {0.06, 0}, {0, -0.168}, {0, -0.168}}});

  // Step 3 ends the episode: terminal Q = 0 and Φ = 0, δ = 1 − Q(s0,0) − Φ(s0) = 1 − 0.12 − 0.2 = 0.68;
  // Θ(0,0) = Θ(1,0) = 0.06 + 0.4·0.68/2 = 0.196.
  learner.begin_step(false, s0, 0.0, rng);
  learner.end_episode(1.0);
  check_matrix(learner, true, {{{0.196, 0}, {0.196, 0}, {0, -0.168}, {0, -0.168}}});
}

TEST_CASE("without shaping: restart(s, rng) and end_step(r, s', rng) are Phi = 0") {
  // r = 1 on the first step, then 0; 4 features, N_t = 2, alpha = 0.4, gamma = 0.5, lambda = 0. Scripted actions.
  // Step 1: delta = 1 - 0 - 0 + 0.5 * (0 + 0) = 1, Theta(0,0) = Theta(1,0) = 0.4 * 1 / 2 = 0.2.
  // Step 2 (restart at s1, a = 1; the traces cleared): delta = 0 - 0 + 0.5 * Q(s0,0) = 0.5 * 0.4 = 0.2,
  // Theta(2,1) = Theta(3,1) = 0.4 * 0.2 / 2 = 0.04. Actions: 0 at s0, 1 at s1 (end_step), 1 (restart), 0.
  Small learner(4, TraceKind::replacing_with_clearing, ScriptedPolicy{{0, 1, 1, 0}, 0, {}});
  learner.set_rates({0.4, 0.5, 0.0});
  Rng rng(2);
  const auto s0 = features<2>({0, 1});
  const auto s1 = features<2>({2, 3});
  CHECK(learner.restart(s0, rng) == 0);
  learner.end_step(1.0, s1, rng);
  CHECK(learner.potential() == 0.0);
  check_matrix(learner, true, {{{0.2, 0}, {0.2, 0}, {0, 0}, {0, 0}}});
  CHECK(learner.restart(s1, rng) == 1);
  learner.end_step(0.0, s0, rng);
  check_matrix(learner, true, {{{0.2, 0}, {0.2, 0}, {0, 0.04}, {0, 0.04}}});
}

TEST_CASE("line 23 divides by N_t even when a special state activates one feature") {
  // N_t = 3, special states {5} and {6}; α = 0.6, γ = 0: δ = 1 − 0 = 1, Θ(5,a) = 0.6·1/3 = 0.2 (not 0.6).
  SarsaLambda<2, 3, ScriptedPolicy> learner(7, TraceKind::replacing_with_clearing, ScriptedPolicy{{1, 0}, 0, {}});
  learner.set_rates({0.6, 0.0, 0.3});
  Rng rng(3);
  learner.begin_step(true, features<3>({5}), 0.0, rng);
  learner.end_step(1.0, features<3>({6}), 0.0, rng);
  CHECK(learner.theta(5, 1) == Approx(0.2).margin(kExact));
  CHECK(learner.theta(5, 0) == 0.0);
  CHECK(learner.weights().cwiseAbs().sum() == Approx(0.2).margin(kExact));
}

TEST_CASE("StepDivisor::active_features divides line 23's step by |I_s| of line 15's state") {
  // N_t = 3. Step 1 from the special state {5} (one feature): α = 0.6, γ = 0, r = 1: δ = 1 and Θ(5,1) = 0.6·1/1.
  // Step 2 from the continuous state {0, 1, 2}: r = 1, δ = 1 − 0 = 1 (γ = 0), the trace of (5,1) decayed to
  // γλ·1 = 0, so only rows 0-2 of action 0 move, by 0.6·1/3 = 0.2 each.
  SarsaLambda<2, 3, ScriptedPolicy> learner(7, TraceKind::replacing_with_clearing, ScriptedPolicy{{1, 0, 1}, 0, {}});
  learner.set_rates({0.6, 0.0, 0.3});
  learner.set_step_divisor(embevo::StepDivisor::active_features);
  CHECK(learner.step_divisor() == embevo::StepDivisor::active_features);
  Rng rng(3);
  learner.begin_step(true, features<3>({5}), 0.0, rng);
  learner.end_step(1.0, features<3>({0, 1, 2}), 0.0, rng);
  CHECK(learner.theta(5, 1) == Approx(0.6).margin(kExact));
  learner.begin_step(false, {}, 0.0, rng);
  learner.end_step(1.0, features<3>({6}), 0.0, rng);
  for (int i = 0; i < 3; ++i) CHECK(learner.theta(i, 0) == Approx(0.2).margin(kExact));
  CHECK(learner.theta(5, 1) == Approx(0.6).margin(kExact));
  CHECK(learner.weights().cwiseAbs().sum() == Approx(1.2).margin(kExact));
  REQUIRE_THROWS_AS(learner.set_step_divisor(static_cast<embevo::StepDivisor>(9)), std::invalid_argument);
}

TEST_CASE("set_allowed_actions restricts lines 7 and 19 to the allowed actions") {
  // Θ = 0 and a greedy policy: every action ties, so the choice is uniform over the allowed ones.
  SarsaLambda<4, 1, embevo::GreedyPolicy> learner(3);
  learner.set_rates({0.1, 0.9, 0.5});
  learner.set_allowed_actions(0b1010);  // actions 1 and 3
  CHECK(learner.allowed_actions() == 0b1010);
  Rng rng(12);
  std::array<int, 4> counts{};
  for (int i = 0; i < 400; ++i) {
    ++counts[static_cast<std::size_t>(learner.begin_step(true, features<1>({i % 3}), 0.0, rng))];
    learner.end_step(0.0, features<1>({(i + 1) % 3}), 0.0, rng);
    ++counts[static_cast<std::size_t>(learner.action())];
  }
  CHECK(counts[0] == 0);
  CHECK(counts[2] == 0);
  CHECK(counts[1] > 300);
  CHECK(counts[3] > 300);
  learner.set_allowed_actions(embevo::all_actions);
  REQUIRE_THROWS_AS(learner.set_allowed_actions(0b10000), std::invalid_argument);  // no existing action allowed
  // A policy that cannot restrict rejects a restriction but accepts "all".
  SarsaLambda<2, 3, ScriptedPolicy> scripted(7, TraceKind::replacing_with_clearing, ScriptedPolicy{{0}, 0, {}});
  REQUIRE_THROWS_AS(scripted.set_allowed_actions(0b01), std::invalid_argument);
  REQUIRE_NOTHROW(scripted.set_allowed_actions(0b11));
}

TEST_CASE("module switch: begin_step(true) clears all traces and re-selects a; begin_step(false) keeps them") {
  // 6 features, N_t = 2, 3 actions; α = 0.5, γ = 0.8, λ = 0.5 (γλ = 0.4). Scripted actions 0, 1, 2, 1, 0.
  SarsaLambda<3, 2, ScriptedPolicy> learner(6, TraceKind::replacing_with_clearing,
                                            ScriptedPolicy{{0, 1, 2, 1, 0}, 0, {}});
  learner.set_rates({0.5, 0.8, 0.5});
  Rng rng(4);
  const auto sa = features<2>({0, 1});
  const auto sb = features<2>({2, 3});
  const auto sc = features<2>({4, 5});

  // Step 1: a = 0, δ = 1 − 0 + 0.8·0 = 1, Θ(0,0) = Θ(1,0) = 0.5·1/2 = 0.25; next a = 1 in sb.
  CHECK(learner.begin_step(true, sa, 0.0, rng) == 0);
  learner.end_step(1.0, sb, 0.0, rng);
  CHECK(learner.theta(0, 0) == 0.25);

  // Step 2 continues (same module): the traces of sa decay to 0.4 and are kept; sb's rows get 1 for a = 1.
  // The features passed here are ignored.
  CHECK(learner.begin_step(false, sc, 123.0, rng) == 1);
  CHECK(learner.trace(0, 0) == Approx(0.4).margin(kExact));
  CHECK(learner.trace(1, 0) == Approx(0.4).margin(kExact));
  CHECK(learner.trace(2, 1) == 1.0);
  CHECK(learner.trace(3, 1) == 1.0);
  CHECK(learner.active_trace_rows() == 4);
  // δ = 0 − Q(sb,1) − 0 + 0.8·(Q(sc,2) + 0) = 0: no change; the pending action is a = 2 in sc.
  learner.end_step(0.0, sc, 0.0, rng);
  CHECK(learner.action() == 2);

  // The module is switched away and back (m ≠ m_old): line 3 clears every trace, lines 4-7 observe sa with
  // Φ = 0.7 and select a from Q_sa = Θ(0,·)+Θ(1,·) = (0.5, 0, 0); the script says 1 (not the pending 2).
  CHECK(learner.begin_step(true, sa, 0.7, rng) == 1);
  CHECK(learner.action() == 1);
  REQUIRE(learner.policy().last_q.size() == 3);
  CHECK(learner.policy().last_q[0] == 0.5);
  CHECK(learner.active_trace_rows() == 2);
  for (int i = 0; i < 6; ++i) {
    for (int b = 0; b < 3; ++b) {
      const double expected = (i <= 1 && b == 1) ? 1.0 : 0.0;
      CHECK(learner.trace(i, b) == expected);
    }
  }
  // δ = 0 − Q(sa,1) − Φ(sa) + 0.8·(Q(sb,0) + 0.1) = −0.7 + 0.08 = −0.62; c = 0.5·(−0.62)/2 = −0.155.
  // Θ(0,1) = Θ(1,1) = −0.155. sb's old traces were cleared, so Θ(2,1) = Θ(3,1) stay 0 (without the reset they
  // would have been 0.4 and received −0.155·0.4).
  learner.end_step(0.0, sb, 0.1, rng);
  CHECK(learner.theta(0, 1) == Approx(-0.155).margin(kExact));
  CHECK(learner.theta(1, 1) == Approx(-0.155).margin(kExact));
  CHECK(learner.theta(0, 0) == 0.25);
  CHECK(learner.theta(2, 1) == 0.0);
  CHECK(learner.theta(3, 1) == 0.0);
}

TEST_CASE("reset_weights sets Theta = 0 and clears the traces") {
  SarsaLambda<3, 2> learner(8);
  learner.set_rates({0.3, 0.9, 0.9});
  Rng rng(5);
  learner.begin_step(true, features<2>({0, 4}), 0.0, rng);
  learner.end_step(1.0, features<2>({1, 5}), 0.5, rng);
  learner.begin_step(false, features<2>({1, 5}), 0.5, rng);
  learner.end_step(1.0, features<2>({2, 6}), 0.0, rng);
  REQUIRE(learner.weights().cwiseAbs().sum() > 0.0);
  REQUIRE(learner.traces().cwiseAbs().sum() > 0.0);

  learner.reset_weights();
  CHECK(learner.weights().cwiseAbs().sum() == 0.0);
  CHECK(learner.traces().cwiseAbs().sum() == 0.0);
  CHECK(learner.active_trace_rows() == 0);
  CHECK(learner.q_values(features<2>({0, 4})).isZero(0.0));
  // A new generation starts with a re-initializing step.
  learner.begin_step(true, features<2>({3, 7}), 0.0, rng);
  CHECK(learner.active_trace_rows() == 2);
}

TEST_CASE("invalid configuration is rejected with a message naming the parameter") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using Learner = SarsaLambda<3, 2>;
  CHECK_THROWS_AS(Learner(0), std::invalid_argument);
  CHECK_THROWS_WITH(Learner(-5), Catch::Contains("num_features"));
  CHECK_THROWS_WITH(Learner(4, static_cast<TraceKind>(7)), Catch::Contains("kind"));
  Learner learner(4);
  CHECK_THROWS_WITH(learner.set_rates({-0.1, 0.5, 0.5}), Catch::Contains("alpha"));
  CHECK_THROWS_WITH(learner.set_rates({std::numeric_limits<double>::infinity(), 0.5, 0.5}), Catch::Contains("alpha"));
  CHECK_THROWS_WITH(learner.set_rates({nan, 0.5, 0.5}), Catch::Contains("alpha"));
  // alpha > 1 is a valid step size (the step is alpha delta e / N_t); the paper's bound belongs to the genotype.
  learner.set_rates({1.5, 0.5, 0.5});
  CHECK(learner.rates().alpha == 1.5);
  CHECK_THROWS_WITH(learner.set_trace_cutoff(-1e-3), Catch::Contains("cutoff"));
  CHECK_THROWS_WITH(learner.set_trace_cutoff(nan), Catch::Contains("cutoff"));
  CHECK(learner.trace_cutoff() == 0.0);  // off by default
  CHECK_THROWS_WITH(learner.set_rates({0.1, nan, 0.5}), Catch::Contains("gamma"));
  CHECK_THROWS_WITH(learner.set_rates({0.1, 1.01, 0.5}), Catch::Contains("gamma"));
  CHECK_THROWS_WITH(learner.set_rates({0.1, 0.5, -0.5}), Catch::Contains("lambda"));
  CHECK_THROWS_AS(learner.set_rates({0.1, 0.5, nan}), std::invalid_argument);
  learner.set_rates({0.0, 1.0, 1.0});  // the closed interval's ends are valid
  CHECK(learner.rates().gamma == 1.0);
  CHECK(learner.num_features() == 4);
  CHECK(learner.kind() == TraceKind::replacing_with_clearing);
}

TEST_CASE("sparse traces equal a dense implementation of Algorithm 3 (random sequences, all trace kinds)") {
  // Tile-coder-like features: 3 tilings of 4 tiles each (features 0-11, one per tiling) and 3 special states
  // (features 12-14, one feature alone). Random rewards, potentials, module switches and episode ends.
  constexpr int kActions = 3;
  constexpr std::size_t kTilings = 3;
  constexpr int kFeatures = 15;
  using F = embevo::ActiveFeatures<kTilings>;
  const std::array<LearningRates, 7> rate_sets{{
      {0.3, 0.9, 0.7},
      {0.2, 0.999, 0.995},  // γλ just below 1
      {0.25, 0.94, 0.3},  // about the evolved averages (Section 4.4)
      {0.1, 1.0, 1.0},    // γλ = 1: traces never decay
      {0.2, 0.0, 0.5},    // γ = 0: γλ = 0, every row leaves the list
      {0.4, 0.95, 0.0},   // λ = 0
      {0.0, 0.9, 0.9},    // α = 0: no learning
  }};
  const std::array<TraceKind, 3> kinds{TraceKind::replacing_with_clearing, TraceKind::replacing,
                                       TraceKind::accumulating};

  const auto random_state = [](Rng& rng) { return random_tile_state(rng); };

  auto run = [&](auto policy, TraceKind kind, const LearningRates& rates, std::uint64_t seed, double cutoff = 0.0) {
    using Policy = decltype(policy);
    SarsaLambda<kActions, kTilings, Policy> sparse(kFeatures, kind, policy);
    sparse.set_rates(rates);
    sparse.set_trace_cutoff(cutoff);
    DenseSarsa<kActions, kTilings, Policy> dense(kFeatures, kind, policy, rates, cutoff);
    Rng env(seed);
    Rng rng_sparse(seed + 1);
    Rng rng_dense(seed + 1);
    double worst = 0.0;
    bool need_reinit = true;
    F current = random_state(env);
    for (int step = 0; step < 3000; ++step) {
      const bool reinit = need_reinit || embevo::bernoulli(env, 0.05);
      if (reinit) current = random_state(env);
      const double phi = embevo::uniform_real(env, -1.0, 1.0);
      const int a_sparse = reinit ? sparse.restart(current, phi, rng_sparse) : sparse.continue_step();
      const int a_dense = dense.begin_step(reinit, current, phi, rng_dense);
      REQUIRE(a_sparse == a_dense);
      worst = std::max(worst, max_abs_difference(sparse, dense));

      const double reward = embevo::bernoulli(env, 0.3) ? embevo::normal(env, 0.0, 1.0) : 0.0;
      if (embevo::bernoulli(env, 0.02)) {
        sparse.end_episode(reward);
        dense.end_episode(reward);
        need_reinit = true;
      } else {
        current = random_state(env);
        const double phi_next = embevo::uniform_real(env, -1.0, 1.0);
        sparse.end_step(reward, current, phi_next, rng_sparse);
        dense.end_step(reward, current, phi_next, rng_dense);
        REQUIRE(sparse.action() == dense.action());
        need_reinit = false;
      }
      worst = std::max(worst, max_abs_difference(sparse, dense));
      if (rates.gamma * rates.lambda == 0.0) REQUIRE(sparse.active_trace_rows() <= static_cast<int>(kTilings));
    }
    REQUIRE(sparse.weights().allFinite());
    return worst;
  };

  std::uint64_t seed = 1000;
  for (const TraceKind kind : kinds) {
    for (const LearningRates& rates : rate_sets) {
      CAPTURE(static_cast<int>(kind), rates.alpha, rates.gamma, rates.lambda);
      CHECK(run(embevo::BoltzmannPolicy(0.2), kind, rates, seed++) <= 1e-12);
      CHECK(run(embevo::GreedyPolicy{}, kind, rates, seed++) <= 1e-12);
      // The opt-in cutoff, against the dense reference that applies it after line 8.
      CHECK(run(embevo::BoltzmannPolicy(0.2), kind, rates, seed++, 0.05) <= 1e-12);
      CHECK(run(embevo::GreedyPolicy{}, kind, rates, seed++, 0.3) <= 1e-12);
    }
  }
}

TEST_CASE("a row leaves the trace list only when its traces underflow to exactly zero") {
  // N_t = 1, 3 features, 2 actions, γ = λ = 0.5 (γλ = 0.25). Feature 0 is visited once, then the agent
  // alternates between features 2 and 1. 0.25^k = 2^-2k is the smallest subnormal 2^-1074 at k = 537 and
  // rounds to 0 at k = 538: until then row 0 stays listed (3 rows), afterwards it is dropped (2 rows). The
  // dense reference shows the same zero.
  using Learner = SarsaLambda<2, 1, embevo::GreedyPolicy>;
  Learner sparse(3, TraceKind::replacing_with_clearing);
  sparse.set_rates({0.1, 0.5, 0.5});
  DenseSarsa<2, 1, embevo::GreedyPolicy> dense(3, TraceKind::replacing_with_clearing, {}, {0.1, 0.5, 0.5});
  Rng rng_a(9);
  Rng rng_b(9);
  const auto f0 = features<1>({0});
  const int a0 = sparse.begin_step(true, f0, 0.0, rng_a);
  REQUIRE(dense.begin_step(true, f0, 0.0, rng_b) == a0);
  int last_nonzero_decay = 0;
  for (int decay = 1; decay <= 700; ++decay) {
    const auto next = features<1>({1 + decay % 2});  // 2, 1, 2, 1, ...
    sparse.end_step(0.01, next, 0.0, rng_a);
    dense.end_step(0.01, next, 0.0, rng_b);
    sparse.begin_step(false, next, 0.0, rng_a);
    dense.begin_step(false, next, 0.0, rng_b);
    REQUIRE(max_abs_difference(sparse, dense) <= 1e-12);
    // After begin_step number `decay`, row 0 holds 0.25^decay = 2^(-2·decay).
    if (decay == 537) REQUIRE(sparse.trace(0, a0) == 0x1.0p-1074);  // the smallest subnormal
    if (sparse.trace(0, a0) != 0.0) last_nonzero_decay = decay;
    // Rows 1 and 2 are both listed from the second step on; row 0 only while its trace is non-zero.
    if (decay >= 2) REQUIRE(sparse.active_trace_rows() == (sparse.trace(0, a0) != 0.0 ? 3 : 2));
  }
  CHECK(last_nonzero_decay == 537);  // 2^-1076 rounds to 0
  CHECK(sparse.active_trace_rows() == 2);
  CHECK(sparse.trace(0, 0) == 0.0);
  CHECK(sparse.trace(0, 1) == 0.0);
  CHECK(dense.e(0, a0) == 0.0);
}

TEST_CASE("lambda = 0 is one-step Sarsa (Eq. 3 / Eq. 8 with alpha/N_t per feature)") {
  // The reference applies Eq. 8 to the features of s only: Θ(i,a) += (α/N_t)[r + γ(Q(s',a') + Φ(s')) − Q(s,a) − Φ(s)],
  // following the learner's actions.
  constexpr std::size_t kTilings = 2;
  using F = embevo::ActiveFeatures<kTilings>;
  const LearningRates rates{0.3, 0.9, 0.0};
  for (const TraceKind kind : {TraceKind::replacing_with_clearing, TraceKind::replacing, TraceKind::accumulating}) {
    CAPTURE(static_cast<int>(kind));
    SarsaLambda<3, kTilings> learner(10, kind, embevo::BoltzmannPolicy(0.3));
    learner.set_rates(rates);
    Eigen::Matrix<double, Eigen::Dynamic, 3> theta = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(10, 3);
    auto q = [&](const F& s, int a) { return theta(s[0], a) + theta(s[1], a); };
    Rng env(77);
    Rng rng(78);
    auto random_state = [&] {
      F f;
      f.index[0] = static_cast<int>(embevo::uniform_below(env, 5));
      f.index[1] = 5 + static_cast<int>(embevo::uniform_below(env, 5));
      f.count = 2;
      return f;
    };
    F s = random_state();
    double phi_s = embevo::uniform_real(env, -0.5, 0.5);
    bool first = true;
    double worst = 0.0;
    for (int step = 0; step < 2000; ++step) {
      const bool reinit = first || embevo::bernoulli(env, 0.05);
      if (reinit && !first) {
        s = random_state();
        phi_s = embevo::uniform_real(env, -0.5, 0.5);
      }
      first = false;
      const int a = learner.begin_step(reinit, s, phi_s, rng);
      const double r = embevo::bernoulli(env, 0.2) ? 1.0 : 0.0;
      const F next = random_state();
      const double phi_next = embevo::uniform_real(env, -0.5, 0.5);
      learner.end_step(r, next, phi_next, rng);
      const int a_next = learner.action();
      const double delta = r + rates.gamma * (q(next, a_next) + phi_next) - q(s, a) - phi_s;
      for (const int i : s) theta(i, a) += rates.alpha / static_cast<double>(kTilings) * delta;
      s = next;
      phi_s = phi_next;
      for (int i = 0; i < 10; ++i)
        for (int b = 0; b < 3; ++b) worst = std::max(worst, std::abs(theta(i, b) - learner.theta(i, b)));
    }
    CHECK(worst <= 1e-12);
    CHECK(learner.weights().cwiseAbs().sum() > 1.0);  // it did learn something
  }
}

// ---------------------------------------------------------------------------------------------------------
// A deterministic chain MDP. States 0..6; 0 and 6 are terminal. Actions 0 = left, 1 = right. Entering 0 pays
// 0.5, entering 6 pays 1, every other transition 0; γ = 0.8. Optimal values by hand:
//   V*(5) = 1, V*(4) = 0.8, V*(3) = 0.64, V*(2) = max(γV*(1), γV*(3)) = max(0.4, 0.512) = 0.512,
//   V*(1) = max(0.5, γV*(2)) = max(0.5, 0.4096) = 0.5.
// So the optimal policy is left in state 1 (0.5 > 0.4096) and right in states 2-5 (e.g. 0.512 > 0.4 in 2).
// Features: two tilings that both resolve single states: s − 1 (0-4) and 5 + s − 1 (5-9).
// ---------------------------------------------------------------------------------------------------------

namespace {

constexpr std::array<int, 5> kOptimalChainAction{0, 1, 1, 1, 1};  // states 1..5

using ChainLearner = SarsaLambda<2, 2, embevo::EpsilonGreedyPolicy>;

embevo::ActiveFeatures<2> chain_features(int state) { return features<2>({state - 1, 5 + state - 1}); }

// Trains `learner` on the chain with potentials phi[1..5] (Φ(terminal) = 0 through end_episode).
void train_chain(ChainLearner& learner, const std::array<double, 7>& phi, std::uint64_t seed) {
  Rng env(seed);
  Rng rng(seed + 1);
  for (int episode = 0; episode < 3000; ++episode) {
    int state = 1 + static_cast<int>(embevo::uniform_below(env, 5));
    int action = learner.begin_step(true, chain_features(state), phi[static_cast<std::size_t>(state)], rng);
    for (int t = 0; t < 200; ++t) {
      const int next = state + (action == 1 ? 1 : -1);
      if (next == 0 || next == 6) {
        learner.end_episode(next == 0 ? 0.5 : 1.0);
        break;
      }
      learner.end_step(0.0, chain_features(next), phi[static_cast<std::size_t>(next)], rng);
      state = next;
      action = learner.begin_step(false, chain_features(state), phi[static_cast<std::size_t>(state)], rng);
      if (t == 199) learner.end_episode(0.0);  // cut off (not reached in practice)
    }
  }
}

void check_optimal_greedy_policy(const ChainLearner& learner) {
  for (int state = 1; state <= 5; ++state) {
    CAPTURE(state);
    const auto q = learner.q_values(chain_features(state));
    CAPTURE(q[0], q[1]);
    CHECK((q[1] > q[0] ? 1 : 0) == kOptimalChainAction[static_cast<std::size_t>(state - 1)]);
  }
}

}  // namespace

TEST_CASE("on a chain MDP the learned greedy policy is the optimal one") {
  for (const TraceKind kind : {TraceKind::replacing_with_clearing, TraceKind::replacing, TraceKind::accumulating}) {
    CAPTURE(static_cast<int>(kind));
    ChainLearner learner(10, kind, embevo::EpsilonGreedyPolicy(0.1));
    learner.set_rates({0.2, 0.8, 0.6});
    train_chain(learner, {}, 31);
    check_optimal_greedy_policy(learner);
    // Q(1, left) has the deterministic target 0.5 (a terminal transition), so it converges to it.
    CHECK(learner.q_values(chain_features(1))[0] == Approx(0.5).margin(1e-3));
  }
}

TEST_CASE("policy invariance under potential-based shaping (Ng et al. 1999): same optimal greedy policy") {
  // Random potentials in [-1, 1] on the non-terminal states (fixed seeds), Φ(terminal) = 0. By Wiewiora (2003)
  // the shaped values are Q(s,a) − Φ(s), so Q(1, left) → 0.5 − Φ(1).
  for (const std::uint64_t potential_seed : {11u, 12u, 13u}) {
    CAPTURE(potential_seed);
    Rng potential_rng(potential_seed);
    std::array<double, 7> phi{};
    for (int s = 1; s <= 5; ++s) phi[static_cast<std::size_t>(s)] = embevo::uniform_real(potential_rng, -1.0, 1.0);
    ChainLearner learner(10, TraceKind::replacing_with_clearing, embevo::EpsilonGreedyPolicy(0.1));
    learner.set_rates({0.2, 0.8, 0.6});
    train_chain(learner, phi, 41 + potential_seed);
    check_optimal_greedy_policy(learner);
    CHECK(learner.q_values(chain_features(1))[0] + phi[1] == Approx(0.5).margin(1e-3));
  }
}

TEST_CASE("the allocation probe sees operator new and Eigen heap allocations") {
  rl_allocation_probe::begin();
  std::vector<int> v(10);
  Eigen::VectorXd x(10);
  const auto counts = rl_allocation_probe::end();
  CHECK(counts.operator_new_calls == 1);
  CHECK(counts.eigen_allocations == 1);
  CHECK(v.size() + static_cast<std::size_t>(x.size()) == 20);
}

TEST_CASE("begin_step, end_step and end_episode allocate nothing") {
  // 183 features × 5 actions, N_t = 3 (the foraging module's size); random tile-coder-like states.
  constexpr std::size_t kTilings = 3;
  using F = embevo::ActiveFeatures<kTilings>;
  for (const TraceKind kind : {TraceKind::replacing_with_clearing, TraceKind::replacing, TraceKind::accumulating}) {
    CAPTURE(static_cast<int>(kind));
    SarsaLambda<5, kTilings> learner(183, kind, embevo::BoltzmannPolicy(0.2));
    learner.set_rates({0.24, 0.94, 0.3});
    std::array<F, 64> states{};
    Rng env(123);
    for (F& f : states) {
      for (std::size_t k = 0; k < kTilings; ++k)
        f.index[k] = 60 * static_cast<int>(k) + static_cast<int>(embevo::uniform_below(env, 60));
      f.count = 3;
    }
    states[0].index[0] = 181;  // a special state
    states[0].count = 1;
    Rng rng(124);
    double sink = 0.0;
    rl_allocation_probe::begin();
    bool reinit = true;
    for (int t = 0; t < 5000; ++t) {
      const F& s = states[embevo::uniform_below(env, states.size())];
      sink += learner.begin_step(reinit || t % 400 == 0, s, 0.1, rng);
      const F& next = states[embevo::uniform_below(env, states.size())];
      if (t % 97 == 96) {
        learner.end_episode(1.0);
        reinit = true;
      } else {
        learner.end_step(t % 13 == 0 ? 1.0 : 0.0, next, -0.2, rng);
        reinit = false;
      }
      sink += learner.q_values(next)[0];
    }
    const auto counts = rl_allocation_probe::end();
    CHECK(counts.operator_new_calls == 0);
    CHECK(counts.eigen_allocations == 0);
    CHECK(std::isfinite(sink));
    CHECK(learner.active_trace_rows() > 0);
  }
}

TEST_CASE("no Eigen assertion failed in this executable (eigen_assert counts instead of aborting here)") {
  // Declared last: Catch2 runs test cases in declaration order by default. The probe test above contributes
  // exactly one (the deliberate allocation).
  CHECK(rl_allocation_probe::eigen_assert_failures == 1);
}

TEST_CASE("restart and continue_step are Algorithm 3's two branches of line 2; begin_step wraps them") {
  // Two learners fed the same random sequence, one through restart/continue_step, one through begin_step: the same
  // actions, Θ and e after every call (bit for bit), for every trace kind.
  using F = embevo::ActiveFeatures<2>;
  for (const TraceKind kind : {TraceKind::replacing_with_clearing, TraceKind::replacing, TraceKind::accumulating}) {
    SarsaLambda<3, 2> split(8, kind, embevo::BoltzmannPolicy(0.3));
    SarsaLambda<3, 2> wrapped(8, kind, embevo::BoltzmannPolicy(0.3));
    split.set_rates({0.3, 0.9, 0.8});
    wrapped.set_rates({0.3, 0.9, 0.8});
    Rng env(77);
    Rng rng_a(78);
    Rng rng_b(78);
    auto state = [&] { return features<2>({static_cast<int>(embevo::uniform_below(env, 4)),
                                           4 + static_cast<int>(embevo::uniform_below(env, 4))}); };
    for (int t = 0; t < 500; ++t) {
      const bool reinit = t == 0 || embevo::bernoulli(env, 0.1);
      const F s = state();
      const double phi = embevo::uniform_real(env, -1.0, 1.0);
      const int a = reinit ? split.restart(s, phi, rng_a) : split.continue_step();
      REQUIRE(wrapped.begin_step(reinit, s, phi, rng_b) == a);
      REQUIRE(split.traces() == wrapped.traces());
      const F next = state();
      const double reward = embevo::uniform01(env);
      split.end_step(reward, next, 0.0, rng_a);
      wrapped.end_step(reward, next, 0.0, rng_b);
      REQUIRE(split.action() == wrapped.action());
      REQUIRE(split.weights() == wrapped.weights());
      REQUIRE(split.traces() == wrapped.traces());
    }
  }
}

TEST_CASE("fused update and decay: trace() is e of Algorithm 3 after end_step and after continue_step") {
  // 2 features, N_t = 1, 2 actions; alpha = 0.5, gamma = 0.8, lambda = 0.5 (gamma lambda = 0.4). Scripted actions.
  // restart({0}): a = 0, e(0,0) = 1. end_step(r = 1, s' = {1}, a' = 1): delta = 1 - 0 + 0.8 * 0 = 1,
  //   Θ(0,0) = 0.5; e is still e(0,0) = 1 (line 8 of the next step has not run) although the fused pass has
  //   computed 0.4 for it.
  // continue_step: e(0,0) = 0.4 (line 8), e(1,1) = 1 (line 10).
  // end_step(r = 0, s' = {0}, a' = 0): delta = 0 - Θ(1,1) + 0.8 Θ(0,0) = 0.4; Θ(0,0) += 0.5 * 0.4 * 0.4 = 0.58,
  //   Θ(1,1) += 0.5 * 0.4 * 1 = 0.2. e unchanged: 0.4 and 1.
  // restart({1}) instead of continuing: e = 0 except the new e(1, a) = 1; the pending decayed values are gone.
  SarsaLambda<2, 1, ScriptedPolicy> learner(2, TraceKind::replacing_with_clearing, ScriptedPolicy{{0, 1, 0, 1}, 0, {}});
  learner.set_rates({0.5, 0.8, 0.5});
  Rng rng(1);
  CHECK(learner.restart(features<1>({0}), 0.0, rng) == 0);
  learner.end_step(1.0, features<1>({1}), 0.0, rng);
  CHECK(learner.theta(0, 0) == 0.5);
  CHECK(learner.trace(0, 0) == 1.0);
  CHECK(learner.traces()(0, 0) == 1.0);
  CHECK(learner.continue_step() == 1);
  CHECK(learner.trace(0, 0) == Approx(0.4).margin(kExact));
  CHECK(learner.trace(1, 1) == 1.0);
  CHECK(learner.trace(1, 0) == 0.0);
  learner.end_step(0.0, features<1>({0}), 0.0, rng);
  CHECK(learner.theta(0, 0) == Approx(0.58).margin(kExact));
  CHECK(learner.theta(1, 1) == Approx(0.2).margin(kExact));
  CHECK(learner.trace(0, 0) == Approx(0.4).margin(kExact));
  CHECK(learner.trace(1, 1) == 1.0);
  CHECK(learner.restart(features<1>({1}), 0.0, rng) == 1);
  CHECK(learner.trace(0, 0) == 0.0);
  CHECK(learner.trace(1, 1) == 1.0);
  CHECK(learner.active_trace_rows() == 1);
}

TEST_CASE("trace cutoff: a trace below the threshold after line 8 is dropped, with its row") {
  // N_t = 1, gamma = 1, lambda = 0.5, cutoff 0.2. Feature 0 visited once, then features 1 and 2 alternate. Row 0
  // holds 1, then 0.5, 0.25 after two decays, and 0.125 < 0.2 after the third, which drops it: from then on the
  // list holds rows 1 and 2 only. Θ(0, a0) stops changing at the same step (its e is 0).
  using Learner = SarsaLambda<2, 1, embevo::GreedyPolicy>;
  Learner learner(3);
  learner.set_rates({0.1, 1.0, 0.5});
  learner.set_trace_cutoff(0.2);
  Rng rng(5);
  const int a0 = learner.restart(features<1>({0}), 0.0, rng);
  const double expected[] = {0.5, 0.25, 0.0, 0.0};
  double theta_before = 0.0;
  for (int decay = 1; decay <= 4; ++decay) {
    learner.end_step(1.0, features<1>({1 + decay % 2}), 0.0, rng);
    if (decay == 4) theta_before = learner.theta(0, a0);
    learner.continue_step();
    CHECK(learner.trace(0, a0) == expected[decay - 1]);
    CHECK(learner.active_trace_rows() == (decay < 3 ? 1 + std::min(decay, 2) : 2));
  }
  learner.end_step(1.0, features<1>({1}), 0.0, rng);
  CHECK(learner.theta(0, a0) == theta_before);
  // cutoff 0 (the default) is Algorithm 3: the same sequence keeps row 0 (0.5^4 = 0.0625 > 0).
  Learner exact(3);
  exact.set_rates({0.1, 1.0, 0.5});
  Rng rng2(5);
  exact.restart(features<1>({0}), 0.0, rng2);
  for (int decay = 1; decay <= 4; ++decay) {
    exact.end_step(1.0, features<1>({1 + decay % 2}), 0.0, rng2);
    exact.continue_step();
  }
  CHECK(exact.trace(0, a0) == 0.0625);
  CHECK(exact.active_trace_rows() == 3);
}

TEST_CASE("rates or cutoff changed between end_step and continue_step: the next line 8 uses the new ones") {
  // gamma lambda = 0.5 at end_step, then 0.25 before continue_step: e(0, a) = 1 becomes 0.25 (as the dense
  // algorithm, which decays in line 8 with the rates of that moment); a cutoff set then drops it.
  using Learner = SarsaLambda<2, 1, embevo::GreedyPolicy>;
  Learner learner(3);
  learner.set_rates({0.1, 1.0, 0.5});
  Rng rng(3);
  const int a0 = learner.restart(features<1>({0}), 0.0, rng);
  learner.end_step(0.0, features<1>({1}), 0.0, rng);
  learner.set_rates({0.1, 0.5, 0.5});
  learner.continue_step();
  CHECK(learner.trace(0, a0) == 0.25);
  learner.end_step(0.0, features<1>({2}), 0.0, rng);
  learner.set_trace_cutoff(0.1);  // 0.25 * 0.25 = 0.0625 < 0.1: dropped at the next line 8
  learner.continue_step();
  CHECK(learner.trace(0, a0) == 0.0);
  CHECK(learner.active_trace_rows() == 2);
}

TEST_CASE("save_state / load_state: a restored learner continues bit for bit (all trace kinds, with a cutoff)") {
  // Random states, rewards, potentials, module switches and episode ends, as the dense comparison above. Learner
  // A runs the first `split` steps; its state is then loaded into a fresh learner B (built with other rates and
  // τ: they come from the state), which runs the rest. The split falls once between end_step and the next
  // continue_step (the fused pass's decayed values pending) and once between restart and end_step. A reference
  // learner runs the whole sequence uninterrupted: Θ, e, the action, the list and the saved states agree exactly.
  constexpr int kActions = 3;
  constexpr std::size_t kTilings = 3;
  constexpr int kFeatures = 15;
  constexpr int kSteps = 1200;
  constexpr int kSplit = 400;
  using F = embevo::ActiveFeatures<kTilings>;
  using Learner = SarsaLambda<kActions, kTilings>;
  const auto random_state = [](Rng& rng) { return random_tile_state(rng); };
  auto make = [&](TraceKind kind, double cutoff) {
    Learner l(kFeatures, kind, embevo::BoltzmannPolicy(0.3));
    l.set_rates({0.3, 0.9, 0.8});
    l.set_trace_cutoff(cutoff);
    return l;
  };
  // Runs the sequence of seed 77 on `first` for its first `split` half-steps (restart / continue_step, then
  // end_step / end_episode: 2 per step), then moves the state to `second`, which runs the rest; returns the learner
  // that ran last.
  auto run = [&](Learner& first, Learner& second, int split) -> Learner& {
    Rng env(77);
    Rng rng(78);
    F current = random_state(env);
    bool need_reinit = true;
    Learner* active = &first;
    int half = 0;
    auto maybe_move = [&] {
      if (half++ != split || active == &second) return;
      embevo::StateWriter out;
      first.save_state(out);
      embevo::StateReader in(out.bytes());
      second.load_state(in);
      in.expect_end("learner");
      active = &second;
    };
    for (int step = 0; step < kSteps; ++step) {
      const bool reinit = need_reinit || embevo::bernoulli(env, 0.05);
      if (reinit) current = random_state(env);
      const double phi = embevo::uniform_real(env, -1.0, 1.0);
      if (reinit) {
        (void)active->restart(current, phi, rng);
      } else {
        (void)active->continue_step();
      }
      maybe_move();
      const double reward = embevo::bernoulli(env, 0.3) ? embevo::normal(env, 0.0, 1.0) : 0.0;
      const bool episode_ends = embevo::bernoulli(env, 0.02);
      const F next = random_state(env);
      const double phi_next = embevo::uniform_real(env, -1.0, 1.0);
      if (episode_ends) {
        active->end_episode(reward);
        need_reinit = true;
      } else {
        current = next;
        active->end_step(reward, current, phi_next, rng);
        need_reinit = false;
      }
      maybe_move();
    }
    return *active;
  };
  for (const TraceKind kind : {TraceKind::replacing_with_clearing, TraceKind::replacing, TraceKind::accumulating}) {
    for (const double cutoff : {0.0, 0.05}) {
      Learner reference = make(kind, cutoff);
      Learner unused(kFeatures, kind);
      (void)run(reference, unused, -1);
      for (const int split : {2 * kSplit, 2 * kSplit + 1}) {  // after an end_step; after a restart/continue_step
        CAPTURE(static_cast<int>(kind), cutoff, split);
        Learner a = make(kind, cutoff);
        Learner b(kFeatures, kind, embevo::BoltzmannPolicy(5.0));
        b.set_rates({0.01, 0.5, 0.5});
        const Learner& last = run(a, b, split);
        REQUIRE(&last == &b);
        CHECK(b.weights() == reference.weights());
        CHECK(b.traces() == reference.traces());
        CHECK(b.action() == reference.action());
        CHECK(b.active_trace_rows() == reference.active_trace_rows());
        CHECK(b.weights().cwiseAbs().maxCoeff() > 0.0);
        embevo::StateWriter from_b;
        embevo::StateWriter from_reference;
        b.save_state(from_b);
        reference.save_state(from_reference);
        CHECK(from_b.bytes() == from_reference.bytes());
      }
    }
  }
}

TEST_CASE("load_state refuses a state of another size or kind, and a short one") {
  using Learner = SarsaLambda<3, 3>;
  Learner a(15, TraceKind::replacing_with_clearing);
  a.set_rates({0.3, 0.9, 0.8});
  embevo::StateWriter out;
  a.save_state(out);
  Learner other_size(16, TraceKind::replacing_with_clearing);
  embevo::StateReader in1(out.bytes());
  CHECK_THROWS_WITH(other_size.load_state(in1), Catch::Contains("SarsaLambda num_features"));
  Learner other_kind(15, TraceKind::replacing);
  embevo::StateReader in2(out.bytes());
  CHECK_THROWS_WITH(other_kind.load_state(in2), Catch::Contains("SarsaLambda trace kind"));
  Learner same(15, TraceKind::replacing_with_clearing);
  const std::string cut = out.bytes().substr(0, out.bytes().size() - 1);
  embevo::StateReader in3(cut);
  CHECK_THROWS_AS(same.load_state(in3), embevo::StateError);
}
