// A downstream client: textbook Mountain Car (Sutton & Barto 2018, Example 10.1 in Section 10.1) learned by
// embevo's Sarsa(lambda) with replacing traces over embevo's tile coder, written from README.md,
// docs/tile_coder.md, docs/sarsa_lambda.md and docs/action_selection.md alone.
//
// The task (the book's equations):
//   v' = bound[v + 0.001 A - 0.0025 cos(3 x)],  v' in [-0.07, 0.07]
//   x' = bound[x + v'],                         x' in [-1.2, 0.5]; at the left bound v' <- 0
//   A in {-1, 0, +1}, reward -1 on every step, the episode ends when x' reaches 0.5.
//   Start: x uniform in [-0.6, -0.4), v = 0.
// The learner (the book's Chapter 10/12 set-up): 8 tilings of 8 x 8 tiles over the raw state box, with Sutton's
// asymmetric offsets; greedy action selection, ties broken at random (Theta = 0 is optimistic when every reward
// is -1, so exploration comes from the values themselves); alpha = 0.5 / 8 per tile, which is embevo's
// alpha = 0.5 (its step is alpha delta e / N_t, docs/sarsa_lambda.md "Rates"); lambda = 0.9, gamma = 1.
//
// Checks (exit code 1 with one line if any fails), on the mean over 20 independent runs with fixed seeds:
//  - learning: the mean episode length over episodes 1-10 is at least 3 times that over episodes 91-100;
//  - the late episodes are in a plausible textbook band: mean length over episodes 91-100 within [80, 200]
//    steps. Why this band: the energy-pumping policy (full throttle in the direction of motion) takes 113-125
//    steps from the start states (computed apart) and a learned policy does a little better, not a third
//    better, so below 80 the task would be broken (e.g. the velocity bound not applied); above 200 after 90
//    episodes the learner would not have learned what the book's does by then (docs/sarsa_lambda.md measures
//    116 steps over episodes 81-100 with 10 tilings of 10 x 10).
//  - every episode terminates within the step cap (100,000 steps).
#include <embevo/embevo.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

constexpr double kMinPosition = -1.2;
constexpr double kMaxPosition = 0.5;
constexpr double kMaxSpeed = 0.07;
constexpr int kTilings = 8;
constexpr int kActions = 3;  // A = action - 1: reverse, zero, forward throttle
constexpr int kEpisodes = 100;
constexpr int kRuns = 20;
constexpr int kStepCap = 100000;

struct CarState {
  double position = 0.0;
  double velocity = 0.0;
};

// One step of the book's dynamics; returns true when the goal is reached.
bool step_car(CarState& s, int action) {
  const double throttle = static_cast<double>(action - 1);
  double v = s.velocity + 0.001 * throttle - 0.0025 * std::cos(3.0 * s.position);
  v = std::fmin(std::fmax(v, -kMaxSpeed), kMaxSpeed);
  double x = s.position + v;
  if (x < kMinPosition) {
    x = kMinPosition;
    v = 0.0;  // the inelastic left wall
  }
  s.position = std::fmin(x, kMaxPosition);
  s.velocity = v;
  return x >= kMaxPosition;
}

using Coder = embevo::TileCoder<2, kTilings>;
using Learner = embevo::SarsaLambda<kActions, kTilings, embevo::GreedyPolicy>;

Coder make_coder() {
  Coder::Config c;
  c.tiles = {8, 8};
  c.lower = {kMinPosition, -kMaxSpeed};
  c.upper = {kMaxPosition, kMaxSpeed};
  c.offsets = embevo::TilingOffsets::asymmetric;  // Sutton's displacement (1, 3): the book's tile coder
  return Coder(c);
}

// Episode lengths of one run of kEpisodes episodes.
std::vector<int> run(const Coder& coder, std::uint64_t seed) {
  Learner learner(coder.num_features(), embevo::TraceKind::replacing);
  learner.set_rates({.alpha = 0.5, .gamma = 1.0, .lambda = 0.9});
  embevo::Rng rng(seed);
  std::vector<int> lengths;
  for (int episode = 0; episode < kEpisodes; ++episode) {
    CarState car{embevo::uniform_real(rng, -0.6, -0.4), 0.0};
    auto features = coder.active(embevo::FeatureState<2>::continuous({car.position, car.velocity}));
    int t = 0;
    bool done = false;
    while (!done && t < kStepCap) {
      const int a = t == 0 ? learner.restart(features, 0.0, rng) : learner.continue_step();
      ++t;
      if (step_car(car, a)) {
        learner.end_episode(-1.0);
        done = true;
      } else {
        features = coder.active(embevo::FeatureState<2>::continuous({car.position, car.velocity}));
        learner.end_step(-1.0, features, 0.0, rng);
      }
    }
    if (!done) {
      std::printf("mountain_car: FAIL: run seed %llu episode %d did not reach the goal in %d steps\n",
                  static_cast<unsigned long long>(seed), episode + 1, kStepCap);
      std::exit(1);
    }
    lengths.push_back(t);
  }
  return lengths;
}

}  // namespace

int main() {
  const Coder coder = make_coder();
  std::array<double, kEpisodes> mean_length{};
  for (int k = 0; k < kRuns; ++k) {
    const std::vector<int> lengths = run(coder, embevo::derive_seed(20181001, static_cast<std::uint64_t>(k)));
    for (int e = 0; e < kEpisodes; ++e) mean_length[e] += lengths[e] / static_cast<double>(kRuns);
  }
  double early = 0.0;
  double late = 0.0;
  for (int e = 0; e < 10; ++e) early += mean_length[e] / 10.0;
  for (int e = 90; e < 100; ++e) late += mean_length[e] / 10.0;
  std::printf("mountain_car: %d runs, mean steps per episode: episodes 1-10 %.1f, 91-100 %.1f (episode 1 %.1f)\n",
              kRuns, early, late, mean_length[0]);
  if (!(early >= 3.0 * late)) {
    std::printf("mountain_car: FAIL: episodes 1-10 (%.1f steps) are not 3 times longer than 91-100 (%.1f)\n", early,
                late);
    return 1;
  }
  if (!(late >= 80.0 && late <= 200.0)) {
    std::printf("mountain_car: FAIL: episodes 91-100 take %.1f steps on average, expected within [80, 200]\n", late);
    return 1;
  }
  return 0;
}
