// Sarsa(lambda) steps per second on Mountain Car (benchmarks/mountain_car.hpp: Sutton & Barto's Example 10.1,
// 10 tilings of 10 x 10, lambda = 0.9, replacing traces with clearing). One item = one step of the car and of
// Algorithm 3 (tile coding, action selection, the updates). The agent learns from Θ = 0 over runs of 50 episodes,
// Θ reset between runs, so the timed steps follow a whole learning curve (long early episodes with long trace
// lists, short late ones). Argument: the trace cutoff as 10^-arg (0: exact, Algorithm 3 as printed).
#include "mountain_car.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

constexpr int kEpisodesPerRun = 50;

void mountain_car_sarsa(benchmark::State& state) {
  const double cutoff = state.range(0) == 0 ? 0.0 : std::pow(10.0, -static_cast<double>(state.range(0)));
  const auto coder = mountain_car::make_coder();
  auto learner = mountain_car::make_learner(coder, cutoff);
  embevo::Rng rng(2011);
  mountain_car::Car car{embevo::uniform_real(rng, -0.6, -0.4), 0.0};
  int a = learner.restart(mountain_car::features(coder, car), 0.0, rng);
  int episodes = 0;
  int t = 0;
  double rows = 0.0;
  for (auto _ : state) {
    ++t;
    if (car.step(a) || t == mountain_car::kMaxEpisodeSteps) {
      learner.end_episode(-1.0);
      if (++episodes == kEpisodesPerRun) {
        learner.reset_weights();
        episodes = 0;
      }
      car = {embevo::uniform_real(rng, -0.6, -0.4), 0.0};
      a = learner.restart(mountain_car::features(coder, car), 0.0, rng);
      t = 0;
    } else {
      learner.end_step(-1.0, mountain_car::features(coder, car), 0.0, rng);
      a = learner.continue_step();
    }
    rows += learner.active_trace_rows();
  }
  benchmark::DoNotOptimize(learner.weights().data());
  state.SetItemsProcessed(state.iterations());
  state.counters["mean_trace_rows"] = rows / static_cast<double>(state.iterations());
  state.counters["cutoff"] = cutoff;
}

BENCHMARK(mountain_car_sarsa)->ArgName("cutoff_exp")->Arg(0)->Arg(4)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
