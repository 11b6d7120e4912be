// rl_demo: the RL core alone, no robots. A point moves in the unit square (4 actions: +-0.05 in x or y, with a
// little noise) and must reach the goal corner (x > 0.9, y > 0.9). Sarsa(lambda) with tile coding
// (Algorithm 3) learns it with and without a potential-based shaping reward (Eq. 7-8) whose potential is a
// normalized Gaussian RBF network (Eq. 9-10) with hand-set parameters rising towards the goal. Prints the
// mean episode length per block of episodes: shaping speeds learning, and both reach the same policy.
#include <embevo/embevo.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <vector>

namespace {

constexpr int kActions = 4;
constexpr std::size_t kTilings = 3;
constexpr int kEpisodes = 300;
constexpr int kBlock = 50;
constexpr int kMaxSteps = 1000;

struct Result {
  std::array<double, kEpisodes / kBlock> mean_length{};
};

Result learn(bool shaping, std::uint64_t seed) {
  embevo::Rng rng(seed);
  embevo::TileCoder<2, kTilings> coder({.tiles = {10, 10}});
  embevo::RbfPotential<2> potential({.centres = {4, 4}});
  // Potential parameters: higher towards the goal corner (a view of this array is passed, never copied).
  std::vector<double> v(static_cast<std::size_t>(potential.num_parameters()));
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) v[static_cast<std::size_t>(j * 4 + i)] = shaping ? 0.3 * (i + j) / 6.0 : 0.0;
  }
  embevo::SarsaLambda<kActions, kTilings> learner(coder.num_features());
  learner.set_rates({.alpha = 0.5, .gamma = 0.98, .lambda = 0.5});
  learner.policy().set_tau(0.0);  // greedy with random tie-breaking: exploration comes from Theta = 0
  Result result;
  for (int episode = 0; episode < kEpisodes; ++episode) {
    std::array<double, 2> p{embevo::uniform_real(rng, 0.0, 0.3), embevo::uniform_real(rng, 0.0, 0.3)};
    auto state = embevo::FeatureState<2>::continuous(p);
    int steps = 0;
    int a = learner.restart(coder.active(state), potential.value(state, v), rng);  // an episode's first step
    for (; steps < kMaxSteps; ++steps) {
      if (steps > 0) a = learner.continue_step();
      const double dx = a == 0 ? 0.05 : a == 1 ? -0.05 : 0.0;
      const double dy = a == 2 ? 0.05 : a == 3 ? -0.05 : 0.0;
      p[0] = std::clamp(p[0] + dx + embevo::normal(rng, 0.0, 0.01), 0.0, 1.0);
      p[1] = std::clamp(p[1] + dy + embevo::normal(rng, 0.0, 0.01), 0.0, 1.0);
      if (p[0] > 0.9 && p[1] > 0.9) {
        learner.end_episode(1.0);  // terminal: Q = 0, Phi = 0
        ++steps;
        break;
      }
      state = embevo::FeatureState<2>::continuous(p);
      learner.end_step(0.0, coder.active(state), potential.value(state, v), rng);
    }
    result.mean_length[static_cast<std::size_t>(episode / kBlock)] += static_cast<double>(steps) / kBlock;
  }
  return result;
}

}  // namespace

int main() {
  std::printf("rl_demo: Sarsa(lambda) with tile coding, mean episode length per block of %d episodes\n", kBlock);
  std::printf("%-18s", "episodes");
  for (int b = 0; b < kEpisodes / kBlock; ++b) std::printf("%4d-%-5d", b * kBlock + 1, (b + 1) * kBlock);
  std::printf("\n");
  for (const bool shaping : {false, true}) {
    std::array<double, kEpisodes / kBlock> mean{};
    const int seeds = 10;
    for (int s = 0; s < seeds; ++s) {
      const Result r = learn(shaping, embevo::derive_seed(2011, static_cast<std::uint64_t>(s)));
      for (std::size_t b = 0; b < mean.size(); ++b) mean[b] += r.mean_length[b] / seeds;
    }
    std::printf("%-18s", shaping ? "with shaping" : "without shaping");
    for (const double m : mean) std::printf("%9.1f ", m);
    std::printf("\n");
  }
  return 0;
}
