// Micro-benchmarks of the per-step components of embevo at the sizes of the paper's survival task
// (Elfwing et al. 2011, Section 3.3):
//   - TileCoder<2, 3>::active: 11 x 4 tiles per tiling, three tilings; the foraging module has one tile set and
//     three not-visible (special) states, 3 * 12 * 5 + 3 = 183 features; the mating module two tile sets (face /
//     tail LED, the selector s1), 2 * 180 + 3 = 363 features.
//   - RbfPotential<2>::value (Eqs. 9-10): 4 x 3 centres, sigma = sqrt(2)/4; 15 parameters (foraging) and 27
//     (mating).
//   - one Sarsa(lambda) step of Algorithm 3 (Appendix C): restart or continue_step (lines 2-13) + end_step (lines
//     15-23),
//     SarsaLambda<5, 3> over 183 features (foraging) and SarsaLambda<7, 3> over 363 features (mating), with the
//     metaparameters the evolved agents settle at (Section 4.4: alpha 0.24, gamma 0.94, lambda 0.3), greedy
//     (tau = 0, Section 3.5) and softmax with tau = 0.5 (Eq. 6).
//
// Every input comes from a precomputed array (4096 states, or a 4800-step trajectory for Sarsa) drawn with a
// fixed seed, so the timed loop does no random-number generation of its own (except the policy's draws, which
// are part of a step) and the branch predictor cannot learn a single repeated input. Results go through
// benchmark::DoNotOptimize. Throughput is reported as items/s = states encoded, potentials evaluated, or learner
// steps per second.
#include <embevo/features/feature_state.hpp>
#include <embevo/features/rbf_potential.hpp>
#include <embevo/features/tile_coder.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>
#include <embevo/math/backend.hpp>
#include <embevo/rl/action_selection.hpp>
#include <embevo/rl/sarsa_lambda.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace {

using State = embevo::FeatureState<2>;
using Coder = embevo::TileCoder<2, 3>;
using Potential = embevo::RbfPotential<2>;

constexpr std::size_t kStates = 4096;  // a power of two: the index wraps with a mask
constexpr std::uint64_t kSeed = 20110101;

// The two modules' feature spaces (Section 3.3).
struct ModuleShape {
  int selectors;  // tile sets / potential grids: 1 foraging, 2 mating (face / only the tail LED visible)
  int specials;   // not-visible states: 3 for both modules
};
constexpr ModuleShape kForaging{1, 3};
constexpr ModuleShape kMating{2, 3};

Coder make_coder(const ModuleShape& m) {
  Coder::Config c;
  c.tiles = {11, 4};
  c.selectors = m.selectors;
  c.specials = m.specials;
  return Coder(c);
}

Potential make_potential(const ModuleShape& m) {
  Potential::Config c;
  c.centres = {4, 3};
  c.selectors = m.selectors;
  c.specials = m.specials;
  return Potential(c);
}

// States uniform over [0, 1]^2 and the selector values; a fraction `special_fraction` of them special.
std::vector<State> random_states(const ModuleShape& m, double special_fraction, std::uint64_t seed) {
  embevo::Rng rng(seed);
  std::vector<State> states(kStates);
  for (State& s : states) {
    if (embevo::bernoulli(rng, special_fraction)) {
      s = State::special_state(embevo::uniform_int(rng, 0, m.specials - 1));
    } else {
      s = State::continuous({embevo::uniform01(rng), embevo::uniform01(rng)},
                            embevo::uniform_int(rng, 0, m.selectors - 1));
    }
  }
  return states;
}

// Shaping parameters v drawn like the initial genotypes (Section 3.5: N(0, 0.1)).
std::vector<double> random_potentials(int count, std::uint64_t seed) {
  embevo::Rng rng(seed);
  std::vector<double> v(static_cast<std::size_t>(count));
  for (double& x : v) x = embevo::normal(rng, 0.0, 0.1);
  return v;
}

// ---------------------------------------------------------------------------------------------------------------
// 1. Tile coding of one state. Argument: the percentage of special (not-visible) states in the input.

void tile_coding(benchmark::State& state, ModuleShape shape) {
  const Coder coder = make_coder(shape);
  const auto states = random_states(shape, static_cast<double>(state.range(0)) / 100.0, kSeed);
  std::size_t i = 0;
  for (auto _ : state) {
    auto features = coder.active(states[i]);
    benchmark::DoNotOptimize(features);
    i = (i + 1) & (kStates - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["features"] = coder.num_features();
}

BENCHMARK_CAPTURE(tile_coding, foraging_183, kForaging)->ArgName("special_pct")->Arg(0)->Arg(20);
BENCHMARK_CAPTURE(tile_coding, mating_363, kMating)->ArgName("special_pct")->Arg(0)->Arg(20);

// ---------------------------------------------------------------------------------------------------------------
// 2. The RBF potential Phi(s, v) of one state (Eq. 9). Argument: the percentage of special states.

void rbf_potential(benchmark::State& state, ModuleShape shape) {
  const Potential potential = make_potential(shape);
  const auto states = random_states(shape, static_cast<double>(state.range(0)) / 100.0, kSeed);
  const auto v = random_potentials(potential.num_parameters(), kSeed + 1);
  const std::span<const double> view(v);
  std::size_t i = 0;
  for (auto _ : state) {
    double phi = potential.value(states[i], view);
    benchmark::DoNotOptimize(phi);
    i = (i + 1) & (kStates - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["parameters"] = potential.num_parameters();
}

BENCHMARK_CAPTURE(rbf_potential, foraging_15, kForaging)->ArgName("special_pct")->Arg(0)->Arg(20);
BENCHMARK_CAPTURE(rbf_potential, mating_27, kMating)->ArgName("special_pct")->Arg(0)->Arg(20);

// The same with embevo::math's portable exp (RbfPotential<2, PortableMath>).
void rbf_potential_portable(benchmark::State& state, ModuleShape shape) {
  const embevo::RbfPotential<2, embevo::PortableMath> potential(
      {.centres = {4, 3}, .selectors = shape.selectors, .specials = shape.specials});
  const auto states = random_states(shape, static_cast<double>(state.range(0)) / 100.0, kSeed);
  const auto v = random_potentials(potential.num_parameters(), kSeed + 1);
  const std::span<const double> view(v);
  std::size_t i = 0;
  for (auto _ : state) {
    double phi = potential.value(states[i], view);
    benchmark::DoNotOptimize(phi);
    i = (i + 1) & (kStates - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(rbf_potential_portable, mating_27, kMating)->ArgName("special_pct")->Arg(0);

// ---------------------------------------------------------------------------------------------------------------
// 2b. Softmax action selection over 7 actions (Eq. 6, tau = 0.5) with the C library's exp (BoltzmannPolicy) and
// the portable one (PortableBoltzmannPolicy), on 4096 precomputed Q vectors; and normal draws, Marsaglia's polar
// method (standard_normal) against the ziggurat (standard_normal_ziggurat).

template <class Policy>
void softmax_select(benchmark::State& state) {
  embevo::Rng setup(kSeed + 5);
  std::vector<embevo::ActionValues<7>> qs(kStates);
  for (auto& q : qs) {
    for (int a = 0; a < 7; ++a) q[a] = embevo::normal(setup, 0.0, 0.5);
  }
  const Policy policy(0.5);
  embevo::Rng rng(kSeed + 6);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(policy.select(qs[i], rng));
    i = (i + 1) & (kStates - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_TEMPLATE(softmax_select, embevo::BoltzmannPolicy);
BENCHMARK_TEMPLATE(softmax_select, embevo::PortableBoltzmannPolicy);

void normal_polar(benchmark::State& state) {
  embevo::Rng rng(kSeed + 7);
  for (auto _ : state) benchmark::DoNotOptimize(embevo::standard_normal(rng));
  state.SetItemsProcessed(state.iterations());
}
void normal_ziggurat(benchmark::State& state) {
  embevo::Rng rng(kSeed + 7);
  for (auto _ : state) benchmark::DoNotOptimize(embevo::standard_normal_ziggurat(rng));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(normal_polar);
BENCHMARK(normal_ziggurat);

// ---------------------------------------------------------------------------------------------------------------
// 3. One Sarsa(lambda) step on a realistic state sequence.
//
// The trajectory imitates what a module sees in the arena: the target drifts (a Gaussian random walk of 0.03
// per step in each normalized dimension, reflected at 0 and 1, so the active tiles change every few steps); it
// is lost with probability 0.02 per step, giving the "left"/"right" not-visible state (by the side it was last
// seen on) for three steps and then the "not visible for longer" state, until it reappears (probability 0.2 per
// step) at a random place; the mating module's selector (face / tail LED) flips with probability 0.05. A module
// switch (reinitialize = true, Algorithm 3 line 2) happens with probability 1/50 per step, and the state then
// jumps to a fresh random one (the module was not watching in between). The reward is +1 with probability 1/30
// (Section 4.2: a battery every 30th step), else 0. Theta <- 0 once per 1200 steps (one lifetime, Algorithm 1
// line 3), which a reinitialization follows.

constexpr std::size_t kLifetime = 1200;            // N_ts * T_ts (Section 3.5)
constexpr std::size_t kTrajectory = 4 * kLifetime;

struct Transition {
  Coder::Features features;  // I_s of this step's state
  double phi = 0.0;          // Phi(s)
  double reward = 0.0;       // r observed after this step's action
  bool reinitialize = false;
  bool lifetime_start = false;
};

std::vector<Transition> trajectory(const ModuleShape& shape, const Coder& coder, const Potential& potential,
                                   std::uint64_t seed) {
  embevo::Rng rng(seed);
  const auto v = random_potentials(potential.num_parameters(), seed + 1);
  const std::span<const double> view(v);
  const auto reflect = [](double x) { return x < 0.0 ? -x : (x > 1.0 ? 2.0 - x : x); };

  std::vector<Transition> out(kTrajectory);
  double x0 = embevo::uniform01(rng);
  double x1 = embevo::uniform01(rng);
  int selector = 0;
  int lost_for = 0;  // steps since the target was lost; 0 = visible
  for (std::size_t t = 0; t < kTrajectory; ++t) {
    Transition& step = out[t];
    step.lifetime_start = t % kLifetime == 0;
    step.reinitialize = step.lifetime_start || embevo::bernoulli(rng, 1.0 / 50.0);
    const bool jump = step.reinitialize || (lost_for > 0 && embevo::bernoulli(rng, 0.2));
    if (jump) {
      x0 = embevo::uniform01(rng);
      x1 = embevo::uniform01(rng);
      lost_for = 0;
    } else if (lost_for > 0) {
      ++lost_for;
    } else if (embevo::bernoulli(rng, 0.02)) {
      lost_for = 1;
    } else {
      x0 = std::clamp(reflect(x0 + embevo::normal(rng, 0.0, 0.03)), 0.0, 1.0);
      x1 = std::clamp(reflect(x1 + embevo::normal(rng, 0.0, 0.03)), 0.0, 1.0);
    }
    if (shape.selectors > 1 && embevo::bernoulli(rng, 0.05)) selector = 1 - selector;
    // Not-visible states (Section 3.3): 0 = last seen at an angle < 0 (x0 < 0.5), 1 = at an angle > 0, both
    // within the last three steps; 2 = not visible for more than three steps.
    const State s = lost_for == 0   ? State::continuous({x0, x1}, selector)
                    : lost_for <= 3 ? State::special_state(x0 < 0.5 ? 0 : 1)
                                    : State::special_state(2);
    step.features = coder.active(s);
    step.phi = potential.value(s, view);
    step.reward = embevo::bernoulli(rng, 1.0 / 30.0) ? 1.0 : 0.0;
  }
  return out;
}

template <int Actions>
using Learner = embevo::SarsaLambda<Actions, 3>;

template <int Actions>
Learner<Actions> make_learner(const Coder& coder, double tau) {
  Learner<Actions> learner(coder.num_features());
  learner.set_rates({0.24, 0.94, 0.3});  // Section 4.4: the evolved alpha, gamma and lambda
  learner.policy().set_tau(tau);
  return learner;
}

// Step t of the trajectory: Algorithm 3 lines 2-23 with the next state from step t + 1 (wrapping around).
template <int Actions>
std::size_t run_step(Learner<Actions>& learner, const std::vector<Transition>& steps, std::size_t t,
                     embevo::Rng& rng) {
  const Transition& now = steps[t];
  if (now.lifetime_start) learner.reset_weights();
  const int action = now.reinitialize ? learner.restart(now.features, now.phi, rng) : learner.continue_step();
  benchmark::DoNotOptimize(action);
  const std::size_t next = t + 1 == kTrajectory ? 0 : t + 1;
  learner.end_step(now.reward, steps[next].features, steps[next].phi, rng);
  return next;
}

template <int Actions>
void sarsa_step(benchmark::State& state, ModuleShape shape, double tau) {
  const Coder coder = make_coder(shape);
  const Potential potential = make_potential(shape);
  const auto steps = trajectory(shape, coder, potential, kSeed + 2);
  Learner<Actions> learner = make_learner<Actions>(coder, tau);
  embevo::Rng rng(kSeed + 3);
  std::size_t t = 0;
  for (auto _ : state) t = run_step(learner, steps, t, rng);
  benchmark::DoNotOptimize(learner.weights().data());
  benchmark::ClobberMemory();
  state.SetItemsProcessed(state.iterations());
  state.counters["features"] = coder.num_features();

  // Untimed: the mean number of listed trace rows over one pass of the trajectory. A step's update (lines
  // 21-23) and decay (line 8) touch exactly these rows, so the cost of a step grows with it.
  Learner<Actions> probe = make_learner<Actions>(coder, tau);
  embevo::Rng probe_rng(kSeed + 3);
  double rows = 0.0;
  t = 0;
  do {
    t = run_step(probe, steps, t, probe_rng);
    rows += probe.active_trace_rows();
  } while (t != 0);
  state.counters["mean_trace_rows"] = rows / static_cast<double>(kTrajectory);
}

// The macro cannot take a template-id, so one plain function per module.
void sarsa_step_foraging(benchmark::State& state, double tau) { sarsa_step<5>(state, kForaging, tau); }
void sarsa_step_mating(benchmark::State& state, double tau) { sarsa_step<7>(state, kMating, tau); }

BENCHMARK_CAPTURE(sarsa_step_foraging, 5x183_greedy_tau0, 0.0);
BENCHMARK_CAPTURE(sarsa_step_foraging, 5x183_softmax_tau0.5, 0.5);
BENCHMARK_CAPTURE(sarsa_step_mating, 7x363_greedy_tau0, 0.0);
BENCHMARK_CAPTURE(sarsa_step_mating, 7x363_softmax_tau0.5, 0.5);

}  // namespace

BENCHMARK_MAIN();
