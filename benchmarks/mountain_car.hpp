// Mountain Car as in Sutton & Barto (2018), Example 10.1 (and Sutton 1996): position x in [-1.2, 0.5], velocity
// v in [-0.07, 0.07], three actions (full throttle reverse, zero, forward: a - 1), reward -1 per step until x
// reaches 0.5;
//     v <- clip(v + 0.001 (a - 1) - 0.0025 cos(3x), -0.07, 0.07),   x <- clip(x + v, -1.2, 0.5),
// v <- 0 when x hits -1.2; each episode starts at x uniform in [-0.6, -0.4), v = 0. The learner: Sarsa(lambda) with
// 10 tilings of 10 x 10 tiles (asymmetric offsets), replacing traces with clearing, lambda = 0.9, gamma = 1,
// alpha = 0.5 (Θ moves by alpha/N_t per tile, so Q(s, a) by alpha of the TD error), greedy with Θ = 0 (optimistic,
// since every reward is -1: exploration comes from there, ties at random). TileCoder takes inputs in [0, 1], so
// x and v are normalized by their boxes. Shared by bench_mountain_car and mountain_car_curve.
#pragma once

#include <embevo/features/feature_state.hpp>
#include <embevo/features/tile_coder.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>
#include <embevo/rl/action_selection.hpp>
#include <embevo/rl/sarsa_lambda.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mountain_car {

inline constexpr std::size_t kTilings = 10;
inline constexpr int kActions = 3;
inline constexpr double kLambda = 0.9;
inline constexpr double kAlpha = 0.5;
inline constexpr int kMaxEpisodeSteps = 10000;

using Coder = embevo::TileCoder<2, kTilings>;
using Learner = embevo::SarsaLambda<kActions, kTilings, embevo::GreedyPolicy>;

struct Car {
  double x = -0.5;
  double v = 0.0;

  // One step under action a (0, 1, 2 = throttle -1, 0, +1); returns true when the goal is reached.
  bool step(int a) noexcept {
    v = std::clamp(v + 0.001 * (a - 1) - 0.0025 * std::cos(3.0 * x), -0.07, 0.07);
    x = std::clamp(x + v, -1.2, 0.5);
    if (x == -1.2) v = 0.0;
    return x >= 0.5;
  }
};

inline Coder make_coder() {
  return Coder({.tiles = {10, 10}, .offsets = embevo::TilingOffsets::asymmetric});
}

inline Coder::Features features(const Coder& coder, const Car& car) noexcept {
  return coder.active(embevo::FeatureState<2>::continuous({(car.x + 1.2) / 1.7, (car.v + 0.07) / 0.14}));
}

inline Learner make_learner(const Coder& coder, double cutoff) {
  Learner learner(coder.num_features(), embevo::TraceKind::replacing_with_clearing);
  learner.set_rates({.alpha = kAlpha, .gamma = 1.0, .lambda = kLambda});
  learner.set_trace_cutoff(cutoff);
  return learner;
}

// One episode (at most kMaxEpisodeSteps steps); returns its number of steps. `rows` accumulates the listed trace
// rows after each step, if not null.
inline int run_episode(Learner& learner, const Coder& coder, embevo::Rng& rng, double* rows = nullptr) {
  Car car{embevo::uniform_real(rng, -0.6, -0.4), 0.0};
  int a = learner.restart(features(coder, car), 0.0, rng);
  for (int t = 1;; ++t) {
    const bool goal = car.step(a);
    if (goal || t == kMaxEpisodeSteps) {
      learner.end_episode(-1.0);  // a terminal transition (the cap, too: the next episode restarts)
      if (rows != nullptr) *rows += learner.active_trace_rows();
      return t;
    }
    learner.end_step(-1.0, features(coder, car), 0.0, rng);
    if (rows != nullptr) *rows += learner.active_trace_rows();
    a = learner.continue_step();
  }
}

}  // namespace mountain_car
