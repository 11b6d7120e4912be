#include <embevo/control/module_selector.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include "support/section35_layout.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

using embevo::LinearModuleSelector;
using embevo::ThresholdModuleSelector;

TEST_CASE("LinearModuleSelector: argmax over hand-computed w x (row-major weights)") {
  // w = [ 1  2  3 ]   module 0
  //     [-1  0  4 ]   module 1
  //     [ 2 -1  0 ]   module 2
  const std::array<double, 9> w{1, 2, 3, -1, 0, 4, 2, -1, 0};
  const LinearModuleSelector<3, 3> selector(w);
  using X = Eigen::Vector3d;
  // x = (1, 1, 1): w x = (6, 3, 1) -> 0.
  CHECK(selector.outputs(X(1, 1, 1)) == Eigen::Vector3d(6, 3, 1));
  CHECK(selector.select(X(1, 1, 1)) == 0);
  // x = (0, 0, 1): w x = (3, 4, 0) -> 1.
  CHECK(selector.select(X(0, 0, 1)) == 1);
  // x = (1, -1, 0): w x = (-1, -1, 3) -> 2.
  CHECK(selector.outputs(X(1, -1, 0)) == Eigen::Vector3d(-1, -1, 3));
  CHECK(selector.select(X(1, -1, 0)) == 2);
  // x = (0.5, 0, -0.25): w x = (0.5 - 0.75, -0.5 - 1, 1) = (-0.25, -1.5, 1) -> 2.
  CHECK(selector.select(X(0.5, 0, -0.25)) == 2);
}

TEST_CASE("LinearModuleSelector: ties go to the lowest module index") {
  // w = [1 0; 1 1; 0 2]. x = (1, 1): outputs (1, 2, 2) -> modules 1 and 2 tie -> 1;
  // x = (1, 0): (1, 1, 0) -> modules 0 and 1 tie -> 0.
  const std::array<double, 6> w{1, 0, 1, 1, 0, 2};
  const LinearModuleSelector<2, 3> selector(w);
  CHECK(selector.select(Eigen::Vector2d(1, 1)) == 1);
  CHECK(selector.select(Eigen::Vector2d(1, 0)) == 0);
  CHECK(selector.select(Eigen::Vector2d(0, 0)) == 0);  // all outputs 0
}

TEST_CASE("LinearModuleSelector holds a view of the weights") {
  std::vector<double> w{1, 0, 0, 1};  // identity: picks the larger input
  const LinearModuleSelector<2, 2> selector(w);
  CHECK(selector.weights().data() == w.data());
  CHECK(selector.select(Eigen::Vector2d(0.2, 0.7)) == 1);
  w[0] = 10.0;  // module 0's output is now 10 * 0.2 = 2 > 0.7
  CHECK(selector.select(Eigen::Vector2d(0.2, 0.7)) == 0);
}

TEST_CASE("LinearModuleSelector with one input or one module") {
  const std::array<double, 3> w{1, -2, 3};
  const LinearModuleSelector<1, 3> one_input(w);
  using X1 = Eigen::Matrix<double, 1, 1>;
  CHECK(one_input.select(X1(2.0)) == 2);   // (2, -4, 6)
  CHECK(one_input.select(X1(-1.0)) == 1);  // (-1, 2, -3)
  const LinearModuleSelector<3, 1> one_module(w);
  CHECK(one_module.select(Eigen::Vector3d(5, 6, 7)) == 0);
  CHECK(one_module.outputs(Eigen::Vector3d(1, 1, 1))(0) == 2.0);  // 1 - 2 + 3
}

TEST_CASE("ThresholdModuleSelector: w x <= 0 -> module 0 (the paper's foraging), w x > 0 -> module 1 (mating)") {
  // Section 3.4's inputs x = (1, E / E_max, d_battery, d_tail, d_face); w = (0.5, -1, 0.25, 0, 0).
  const std::array<double, 5> w{0.5, -1.0, 0.25, 0.0, 0.0};
  const ThresholdModuleSelector<5> selector(w);
  using X = Eigen::Matrix<double, 5, 1>;
  // 0.5 - 0.5 + 0.25 * 0 = 0 exactly -> foraging (line 7a's "<=").
  const X at_zero = (X() << 1.0, 0.5, 0.0, -1.0, -1.0).finished();
  CHECK(selector.output(at_zero) == 0.0);
  CHECK(selector.select(at_zero) == 0);
  // energy 0.5 - 2^-20: output 2^-20 > 0 -> mating.
  const X slightly_above = (X() << 1.0, 0.5 - 0x1.0p-20, 0.0, -1.0, -1.0).finished();
  CHECK(selector.output(slightly_above) == 0x1.0p-20);
  CHECK(selector.select(slightly_above) == 1);
  // energy 0.5 + 2^-20: output -2^-20 -> foraging.
  const X slightly_below = (X() << 1.0, 0.5 + 0x1.0p-20, 0.0, -1.0, -1.0).finished();
  CHECK(selector.select(slightly_below) == 0);
  // 0.5 - 0.9 + 0.25 * 0.8 = -0.2 -> foraging; 0.5 - 0.1 + 0.25 * 0.8 = 0.6 -> mating.
  CHECK(selector.output((X() << 1.0, 0.9, 0.8, -1.0, -1.0).finished()) == Approx(-0.2));
  CHECK(selector.select((X() << 1.0, 0.9, 0.8, -1.0, -1.0).finished()) == 0);
  CHECK(selector.select((X() << 1.0, 0.1, 0.8, -1.0, -1.0).finished()) == 1);
}

TEST_CASE("ThresholdModuleSelector with a non-zero threshold") {
  const std::array<double, 2> w{1.0, 0.0};
  const ThresholdModuleSelector<2> selector(w, 0.25);
  CHECK(selector.threshold() == 0.25);
  CHECK(selector.select(Eigen::Vector2d(0.25, 9.0)) == 0);                // == threshold -> foraging
  CHECK(selector.select(Eigen::Vector2d(0.25 + 0x1.0p-30, 9.0)) == 1);    // just above -> mating
}

TEST_CASE("selectors read the genotype's w segment in place") {
  const embevo::GenotypeLayout layout = support::section35_layout();
  embevo::Rng rng(3);
  embevo::Genotype g = layout.random(rng);
  const ThresholdModuleSelector<5> selector(layout.view(g, "w"));
  CHECK(selector.weights().data() == g.data());
  for (int i = 0; i < 5; ++i) g[static_cast<std::size_t>(i)] = 0.0;
  g[0] = -1.0;  // w x = -1 for the bias input 1 -> foraging
  const Eigen::Matrix<double, 5, 1> x = (Eigen::Matrix<double, 5, 1>() << 1.0, 0.8, -1.0, -1.0, -1.0).finished();
  CHECK(selector.select(x) == 0);
  g[0] = 1.0;
  CHECK(selector.select(x) == 1);
}

TEST_CASE("selectors reject weight spans of the wrong size") {
  const std::array<double, 5> five{};
  CHECK_THROWS_WITH((LinearModuleSelector<3, 2>(five)), Catch::Contains("2 * 3 = 6") && Catch::Contains("got 5"));
  CHECK_THROWS_WITH(ThresholdModuleSelector<4>(five), Catch::Contains("N_x = 4") && Catch::Contains("got 5"));
  CHECK_THROWS_WITH(ThresholdModuleSelector<5>(five, std::nan("")), Catch::Contains("threshold"));
}
