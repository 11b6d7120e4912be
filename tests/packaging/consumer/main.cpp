// A downstream program: the README's minimal learner, through the umbrella header. Exits non-zero if
// anything is off.
#include <embevo/embevo.hpp>

#ifdef NLOHMANN_JSON_VERSION_MAJOR
#error "an embevo header includes nlohmann/json.hpp: the library must need Eigen alone"
#endif

int main() {
  embevo::TileCoder<2, 3> coder({.tiles = {11, 4}, .specials = 3});
  embevo::SarsaLambda<5, 3> learner(coder.num_features());
  learner.set_rates({.alpha = 0.2, .gamma = 0.95, .lambda = 0.3});
  learner.policy().set_tau(0.0);  // greedy, random ties (Section 4.4)
  embevo::Rng rng(42);

  const auto s = coder.active(embevo::FeatureState<2>::continuous({0.5, 0.2}));
  const int a = learner.begin_step(/*module changed*/ true, s, /*phi(s)*/ 0.0, rng);
  const double r = 1.0;
  const auto s2 = coder.active(embevo::FeatureState<2>::continuous({0.55, 0.25}));
  learner.end_step(r, s2, /*phi(s2)*/ 0.0, rng);
  // With Theta = 0, delta = r = 1 and every trace of (s, a) is 1: Theta(i, a) = alpha * 1 / N_t for i in I_s.
  return (a >= 0 && a < 5 && learner.theta(s[0], a) > 0.066 && learner.theta(s[0], a) < 0.067) ? 0 : 1;
}
