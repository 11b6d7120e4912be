// A downstream program: the README's minimal learner, through the umbrella header. Exits non-zero if
// anything is off.
#include <embevo/embevo.hpp>

#ifdef NLOHMANN_JSON_VERSION_MAJOR
#error "an embevo header includes nlohmann/json.hpp: the library must need Eigen alone"
#endif

#include <algorithm>
#include <cstdio>

int main() {
  // The README's loop: a point on [0, 1] steps left or right by 0.05 and is rewarded on reaching 1.
  embevo::TileCoder<1, 4> coder({.tiles = {20}});               // 4 tilings of 20 tiles over [0, 1]
  embevo::SarsaLambda<2, 4> learner(coder.num_features());       // 2 actions: left, right
  learner.set_rates({.alpha = 0.5, .gamma = 0.95, .lambda = 0.8});
  learner.policy().set_tau(0.0);                                  // greedy, random ties (Section 4.4)
  embevo::Rng rng(42);

  int first_lengths = 0;  // steps of the first 5 episodes
  int last_length = 0;
  for (int episode = 0; episode < 50; ++episode) {
    double x = 0.0;
    auto s = coder.active(embevo::FeatureState<1>::continuous({x}));  // I_s of the start state
    int t = 0;
    for (; t < 1000; ++t) {
      // Algorithm 3 lines 2-13: an episode's first step restarts (e <- 0, observe s), the others continue from s'.
      const int a = t == 0 ? learner.restart(s, /*phi(s)*/ 0.0, rng) : learner.continue_step();
      x = std::clamp(x + (a == 1 ? 0.05 : -0.05), 0.0, 1.0);           // line 14: execute a
      if (x >= 1.0 - 1e-9) {
        learner.end_episode(/*r*/ 1.0);                               // terminal: Q(s', .) = 0
        break;
      }
      s = coder.active(embevo::FeatureState<1>::continuous({x}));
      learner.end_step(/*r*/ 0.0, s, /*phi(s')*/ 0.0, rng);           // lines 15-23
    }
    if (episode < 5) first_lengths += t + 1;
    last_length = t + 1;
  }
  std::printf("consumer: the first 5 episodes %.1f steps on average, the last %d (20 at best)\n",
              first_lengths / 5.0, last_length);
  // The last episode goes (nearly) straight right, and learning shortened the episodes.
  return (last_length >= 20 && last_length <= 30 && 5 * last_length < first_lengths) ? 0 : 1;
}
